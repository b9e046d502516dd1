#include "physics/single_scattering_sphere.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/phase.h"
#include "physics/quadrature.h"

namespace nebula {

namespace {

constexpr int kOrder = 16;              // Gauss-Legendre points per panel
constexpr double kRelativeTol = 1e-13;  // per piece, per band
constexpr int kMaxDepth = 40;           // bisections; reached only for non-smooth input

struct GaussLegendreRule {
    std::array<double, kOrder> x{}, w{};
};

// Nodes and weights on [-1, 1], Newton's iteration run to rounding.
GaussLegendreRule makeRule()
{
    GaussLegendreRule r;
    gaussLegendre(kOrder, 1e-16, r.x.data(), r.w.data());
    return r;
}

const GaussLegendreRule& rule()
{
    static const GaussLegendreRule r = makeRule();  // immutable once built
    return r;
}

using Integrand = std::function<glm::dvec3(double)>;

glm::dvec3 panel(const Integrand& f, double a, double b)
{
    const GaussLegendreRule& r = rule();
    const double h = 0.5 * (b - a), m = 0.5 * (a + b);
    glm::dvec3 sum(0.0);
    for (int i = 0; i < kOrder; ++i) sum += r.w[i] * f(m + h * r.x[i]);
    return h * sum;
}

// Bisects until the two halves agree with the whole to kRelativeTol in every band.
glm::dvec3 adaptive(const Integrand& f, double a, double b, const glm::dvec3& whole, int depth)
{
    const double m = 0.5 * (a + b);
    const glm::dvec3 left = panel(f, a, m), right = panel(f, m, b), both = left + right;
    bool converged = true;
    for (int k = 0; k < 3; ++k)
        converged = converged && std::fabs(both[k] - whole[k]) <= kRelativeTol * std::fabs(both[k]);
    if (converged || depth >= kMaxDepth) return both;
    return adaptive(f, a, m, left, depth + 1) + adaptive(f, m, b, right, depth + 1);
}

glm::dvec3 integrate(const Integrand& f, double a, double b)
{
    if (!(b > a)) return glm::dvec3(0.0);
    return adaptive(f, a, b, panel(f, a, b), 0);
}

}  // namespace

glm::dvec3 singleScatteringSphereRadiance(const HomogeneousSphereScene& scene,
                                          const glm::dvec3& origin, const glm::dvec3& unitDir)
{
    const ReflectionEmissionOptics& op = scene.optics;
    const glm::dvec3 centre(0.5);
    const glm::dvec3 relExt = relativeExtinctionRgb(op.R_V);
    const double albedo = clampAlbedo(op.albedo);
    const glm::dvec3 sigmaSct = op.densityScale * scene.density * relExt;  // per cube edge
    const glm::dvec3 sigmaOpt = sigmaSct / albedo;

    // Ray geometry: closest approach s_c at impact parameter b; chord [sIn, sOut].
    const glm::dvec3 toCentre = centre - origin;
    const double sC = glm::dot(toCentre, unitDir);
    const double b = std::sqrt(std::max(0.0, glm::dot(toCentre, toCentre) - sC * sC));
    const double R = scene.radius;
    if (!(b < R)) return glm::dvec3(0.0);
    const double half = std::sqrt(R * R - b * b);
    const double s0 = std::max(0.0, sC - half), s1 = sC + half;
    if (!(s1 > s0)) return glm::dvec3(0.0);

    const double rMin = scene.rMinPc / scene.sizePc;  // cube edges
    if (b == 0.0 && rMin == 0.0 && sC >= s0 && sC <= s1)
        return glm::dvec3(std::numeric_limits<double>::infinity());

    const glm::dvec3 exposure(std::exp2(op.bandExposure[0]), std::exp2(op.bandExposure[1]),
                              std::exp2(op.bandExposure[2]));
    const glm::dvec3 phiOver4PiPc2 =
        scene.luminosityRgb / (4.0 * kPi * scene.sizePc * scene.sizePc) * exposure;

    // Everything but the 1/r^2: sigma_sct p_HG Phi/(4 pi) e^{-sigma_opt (r + s - s_0)} (eq. 2.6
    // times the phase function of eq. 2.7 times the view-side attenuation of eq. 2.9).
    auto smoothPart = [&](double u, double r) {
        const double cosTheta = r > 0.0 ? -u / r : (u < 0.0 ? 1.0 : -1.0);
        const double pathToEye = sC + u - s0;
        glm::dvec3 v;
        for (int k = 0; k < 3; ++k)
            v[k] = sigmaSct[k] * henyeyGreenstein(cosTheta, op.g[k]) * phiOver4PiPc2[k] *
                   std::exp(-sigmaOpt[k] * (r + pathToEye));
        return v;
    };
    // In s (u = s - s_c): with the clamp, 1/max(r, r_min)^2 is bounded and smooth on each piece.
    const Integrand inS = [&](double u) {
        const double r = std::sqrt(u * u + b * b);
        const double rEff = std::max(r, rMin);
        return smoothPart(u, r) / (rEff * rEff);
    };
    // In phi (u = b tan phi, only where r >= r_min): ds / r^2 = dphi / b, smooth in phi.
    const Integrand inPhi = [&](double phi) {
        const double u = b * std::tan(phi);
        return smoothPart(u, b / std::cos(phi)) / b;
    };

    // Pieces in u, split at closest approach and where r crosses r_min (kinks of the integrand).
    std::vector<double> cuts{s0 - sC, s1 - sC};
    const double w = rMin > b ? std::sqrt(rMin * rMin - b * b) : 0.0;
    for (double c : {0.0, -w, w})
        if (c > cuts[0] && c < cuts[1]) cuts.push_back(c);
    std::sort(cuts.begin(), cuts.end());

    glm::dvec3 total(0.0);
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double ua = cuts[i], ub = cuts[i + 1];
        const bool clamped = std::fabs(0.5 * (ua + ub)) < w;  // r < r_min throughout
        if (!clamped && b >= rMin && b > 0.0)
            total += integrate(inPhi, std::atan(ua / b), std::atan(ub / b));
        else
            total += integrate(inS, ua, ub);
    }
    return total;
}

}  // namespace nebula
