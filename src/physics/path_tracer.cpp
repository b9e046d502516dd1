#include "physics/path_tracer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>
#include <thread>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/parallel.h"
#include "physics/phase.h"
#include "physics/ray_box.h"
#include "physics/scattering_table.h"

// The estimator. For one band, the radiance reaching the camera along -w from the entry point
// x_0 is (thesis eqs. 2.6-2.9 without the cell, i.e. the transfer equation itself)
//
//   L(x_0, w) = integral_0^s_exit T(0, s) sigma_s(x_s) L_in(x_s, w) ds,
//   L_in(x, w) = sum_stars p_HG(cos theta_s) Phi / (4 pi max(r, r_min)^2) T(x <-> star)
//              + integral_4pi p_HG(w . w') L(x, w') dw',
//
// T the transmittance exp(-integral sigma_t), cos theta_s = dot(normalize(x - star), -w) the
// deflection from the star's light into the direction toward the eye (as reflection_optics.h).
// Delta tracking (Woodcock) with a constant majorant sigma_bar >= sigma_t draws tentative
// collisions at rate sigma_bar and accepts one as real with probability sigma_t / sigma_bar;
// the accepted distance s then has density T(0, s) sigma_t(x_s), exactly, and with probability
// T(0, s_exit) no collision happens (the path leaves the cube; nothing lies outside it). Dividing
// the integrand by that density leaves
//
//   estimate = sigma_s / sigma_t * L_in(x_s, w) = a * L_in(x_s, w):
//
// the 1/sigma_t of the collision density cancels the sigma_s of the integrand up to the albedo.
// L_in is estimated by next-event estimation to every star (the point sources are only
// reachable that way) plus one sample of the integral over w', drawing w' from p_HG itself so
// that p_HG / pdf = 1: the new direction continues the recursion with throughput multiplied by
// a. Hence at the k-th real collision, with w the throughput before it (a^(k-1), or what Russian
// roulette made of it),
//
//   contribution_k = w * a * p_HG(cos theta_s) * Phi / (4 pi max(r, r_min)^2) * T(x <-> star),
//
// T(x <-> star) = exp(-sigma_t scale * densityLineIntegral(x, star)), exact for the medium.
// maxOrder = k stops after the k-th NEE. Roulette (survival probability w / w_min below w_min,
// weight set to w_min) is unbiased. Emission is not estimated (documented in the header).

namespace nebula {

namespace {

constexpr double kRouletteWeight = 0.1;  // below this throughput a path plays roulette

// One generator per path, seeded from (seed, stream, band, path): path i of a pixel draws the
// same numbers whatever maxOrder is, so renders with maxOrder = 1 and 0 share their first
// scattering exactly and differ only by the higher orders (a noise-free comparison).
Xoshiro256 pathGenerator(uint64_t seed, uint64_t stream, int band, uint64_t path)
{
    uint64_t state = seed;
    state = splitMix64(state) ^ ((stream << 2) | uint64_t(band));
    state = splitMix64(state) ^ path;
    return Xoshiro256(splitMix64(state));
}

struct BandMedium {
    double sigmaPerRho;  // sigma_t per unit density, per cube edge
    double albedo;
    double g;
};

// One path's contribution (the sum of its NEE terms) for one band.
double tracePath(const PathTracerVolume& v, const BandMedium& m, int band, glm::dvec3 x,
                 glm::dvec3 w, int maxOrder, Xoshiro256& rng)
{
    const PathTracerMedium& med = v.medium;
    const double majorant = m.sigmaPerRho * med.maxDensity;
    if (!(majorant > 0.0)) return 0.0;
    double throughput = 1.0, contribution = 0.0;
    for (int order = 1;; ++order) {
        // Free flight to the next real collision inside the cube, or out of it.
        const RaySpan span = intersectRayBox(x, w, glm::dvec3(0.0), glm::dvec3(1.0));
        if (!span.hit) break;
        double t = span.tEnter;
        bool collided = false;
        for (;;) {
            t -= std::log(1.0 - rng.uniform()) / majorant;  // 1 - u in (0, 1]
            if (t >= span.tExit) break;
            const glm::dvec3 p = x + t * w;
            if (rng.uniform() * majorant < m.sigmaPerRho * med.density(p)) {
                x = p;
                collided = true;
                break;
            }
        }
        if (!collided) break;

        for (const IlluminatingStar& star : v.stars) {
            const double phi = star.luminosityRgb[band];
            if (!(phi > 0.0)) continue;
            const glm::dvec3 fromStar = x - star.positionTex;
            const double r = glm::length(fromStar);
            const double cosTheta = r > 0.0 ? glm::dot(fromStar / r, -w) : 0.0;
            const double rPc = std::max(r, med.rMinTex) * v.sizePc;
            const double tau = m.sigmaPerRho * med.densityLineIntegral(x, star.positionTex);
            contribution += throughput * m.albedo * henyeyGreenstein(cosTheta, m.g) * phi /
                            (4.0 * kPi * rPc * rPc) * std::exp(-tau);
        }
        if (maxOrder > 0 && order >= maxOrder) break;

        throughput *= m.albedo;  // survival weight of the scattering
        if (throughput < kRouletteWeight) {
            const double survive = throughput / kRouletteWeight;
            if (rng.uniform() >= survive) break;
            throughput = kRouletteWeight;
        }
        // The photon arrives along -w_new and leaves along -w: deflection cos = w . w_new.
        w = deflect(w, sampleHenyeyGreenstein(rng.uniform(), m.g), 2.0 * kPi * rng.uniform());
    }
    return contribution;
}

}  // namespace

PathTracerMedium gridMedium(const DensityGridView& grid)
{
    PathTracerMedium m;
    m.density = [grid](const glm::dvec3& uvw) { return sampleDensity(grid, uvw); };
    m.densityLineIntegral = [grid](const glm::dvec3& a, const glm::dvec3& b) {
        return densityLineIntegral(grid, a, b);
    };
    // Trilinear interpolation is a convex combination of grid values.
    m.maxDensity = 0.0;
    for (size_t i = 0; i < grid.size(); ++i)
        m.maxDensity = std::max(m.maxDensity, double(grid.values[i]));
    m.rMinTex = minimumStarDistance(grid);
    return m;
}

RadianceEstimate pathTraceRay(const PathTracerVolume& volume, const glm::dvec3& origin,
                              const glm::dvec3& unitDir, int samples, uint64_t seed,
                              uint64_t stream, int maxOrder)
{
    RadianceEstimate est;
    const glm::dmat4 textureFromWorld = glm::inverse(volume.worldFromTexture);
    const glm::dvec4 o4 = textureFromWorld * glm::dvec4(origin, 1.0);
    const glm::dvec3 o = glm::dvec3(o4) / o4.w;
    const glm::dvec3 dir = glm::normalize(glm::dvec3(textureFromWorld * glm::dvec4(unitDir, 0.0)));
    const RaySpan span = intersectRayBox(o, dir, glm::dvec3(0.0), glm::dvec3(1.0));
    if (!span.hit || samples <= 0) return est;

    const ReflectionEmissionOptics& op = volume.optics;
    const glm::dvec3 relExt = relativeExtinctionRgb(op.R_V);
    const double albedo = clampAlbedo(op.albedo);
    const glm::dvec3 entry = o + span.tEnter * dir, exit = o + span.tExit * dir;
    const double column = volume.medium.densityLineIntegral(entry, exit);
    for (int b = 0; b < 3; ++b) {
        const BandMedium m{op.densityScale * relExt[b] / albedo, albedo, op.g[b]};
        est.transmittance[b] = std::exp(-m.sigmaPerRho * column);
        double sum = 0.0, sumSq = 0.0;
        for (int i = 0; i < samples; ++i) {
            Xoshiro256 rng = pathGenerator(seed, stream, b, uint64_t(i));
            const double c = tracePath(volume, m, b, entry, dir, maxOrder, rng);
            sum += c;
            sumSq += c * c;
        }
        const double exposure = std::exp2(op.bandExposure[b]);
        const double mean = sum / samples;
        const double variance =
            samples > 1 ? std::max(0.0, (sumSq - samples * mean * mean) / (samples - 1)) : 0.0;
        est.mean[b] = exposure * mean;
        est.standardError[b] = exposure * std::sqrt(variance / samples);
    }
    return est;
}

HdrImage renderPathTraced(const PathTracerVolume& volume, const PinholeCamera& camera,
                          const PathTracerOptions& options, std::vector<float>* standardErrorRgb)
{
    HdrImage image;
    image.width = camera.width;
    image.height = camera.height;
    const size_t pixels = size_t(camera.width) * camera.height;
    image.rgba.assign(4 * pixels, 0.0f);
    if (standardErrorRgb) standardErrorRgb->assign(3 * pixels, 0.0f);

    auto renderRow = [&](int row) {
        const int yGL = camera.height - 1 - row;  // GL images start bottom-left
        for (int x = 0; x < camera.width; ++x) {
            const glm::dvec3 dir = pixelRayDirection(camera, x + 0.5, yGL + 0.5);
            const size_t pixel = size_t(row) * camera.width + x;
            const RadianceEstimate e =
                pathTraceRay(volume, camera.eye, dir, options.samplesPerPixel, options.seed, pixel,
                             options.maxOrder);
            float* p = &image.rgba[4 * pixel];
            for (int b = 0; b < 3; ++b) p[b] = float(e.mean[b]);
            p[3] = float(1.0 - (e.transmittance.r + e.transmittance.g + e.transmittance.b) / 3.0);
            if (standardErrorRgb)
                for (int b = 0; b < 3; ++b)
                    (*standardErrorRgb)[3 * pixel + b] = float(e.standardError[b]);
        }
    };

    // Rows handed out one at a time; each pixel's streams depend on the pixel only, so the order
    // in which threads take rows never shows in the image.
    ParallelOptions parallel;
    parallel.threads = options.threads;
    parallelFor(
        camera.height, [&](int64_t row) { renderRow(int(row)); }, parallel);
    return image;
}

}  // namespace nebula
