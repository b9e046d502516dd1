#include "physics/diffuse_light.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <stdexcept>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/parallel.h"
#include "physics/phase.h"

namespace nebula {

namespace {

constexpr float kInv4Pi = float(0.25 / kPi);
// Directions are swept in this many fixed groups, each into its own moment buffer: the sum is
// the same for any thread count.
constexpr int kDirectionChunks = 8;

float hgFloat(float cosTheta, float g)
{
    const float d = std::max(1e-12f, 1.0f + g * g - 2.0f * g * cosTheta);
    return kInv4Pi * (1.0f - g * g) / (d * std::sqrt(d));
}

// The angular moments of the scattered radiance in every voxel (diffuse_light.h).
struct Moments {
    std::vector<glm::vec3> fluence, flux, diagonal, offDiagonal;
    void resize(size_t voxels)
    {
        for (auto* m : {&fluence, &flux, &diagonal, &offDiagonal})
            m->assign(voxels, glm::vec3(0.0f));
    }
    void add(const Moments& o)
    {
        for (size_t v = 0; v < fluence.size(); ++v) {
            fluence[v] += o.fluence[v];
            flux[v] += o.flux[v];
            diagonal[v] += o.diagonal[v];
            offDiagonal[v] += o.offDiagonal[v];
        }
    }
};

// The in-scattering source of one order, per voxel: sigma_s phi_b, and the shape's flow axis,
// mean cosine and second moment (diffusePhase).
struct LobeSource {
    std::vector<glm::vec3> scale, axis;
    std::vector<glm::vec2> shape;  // |f|, k2
};

LobeSource lobesOf(const DiffuseLightMedium& medium, const Moments& m)
{
    const size_t voxels = m.fluence.size();
    LobeSource s;
    s.scale.assign(voxels, glm::vec3(0.0f));
    s.axis.assign(voxels, glm::vec3(0.0f, 0.0f, 1.0f));
    s.shape.assign(voxels, glm::vec2(0.0f));
    for (size_t v = 0; v < voxels; ++v) {
        const DiffuseLobe l = diffuseLobe(m.fluence[v], m.flux[v], m.diagonal[v], m.offDiagonal[v]);
        const float a = glm::length(l.flow);
        if (a > 0.0f) s.axis[v] = l.flow / a;
        s.shape[v] = glm::vec2(a, l.k2);
        s.scale[v] = medium.sigmaS[v] * glm::max(l.fluence, glm::vec3(0.0f));
    }
    return s;
}

struct SweepContext {
    int n = 0;
    float h = 0.0f;
    const DiffuseLightMedium* medium = nullptr;
    std::vector<glm::vec3> sigmaT;
    const LobeSource* lobes = nullptr;  // null: order 1, from the stars
    bool greyPhase = false;             // one g for all bands: one phase evaluation a voxel
    std::vector<std::vector<glm::vec3>> starDirections;  // per star, per voxel (0: inside it)
};

// diffusePhase in float, for the sweep's inner loop.
float diffusePhaseFloat(float mu, float a, float k2, float g)
{
    const float p2 = 0.5f * (3.0f * mu * mu - 1.0f);
    return std::max(0.0f, hgFloat(mu, g * a) + float(1.25 / kPi) * g * g * (k2 - a * a) * p2);
}

glm::vec3 sourceAt(const SweepContext& ctx, size_t v, const glm::vec3& omega)
{
    glm::vec3 s(0.0f);
    const DiffuseLightMedium& m = *ctx.medium;
    if (!ctx.lobes) {
        for (size_t k = 0; k < m.stars.size(); ++k) {
            const glm::vec3& e = m.stars[k].firstScattering[v];
            if (e.x <= 0.0f && e.y <= 0.0f && e.z <= 0.0f) continue;
            const glm::vec3& d = ctx.starDirections[k][v];
            const float mu = glm::dot(d, omega);
            const bool inside = d.x == 0.0f && d.y == 0.0f && d.z == 0.0f;
            for (int band = 0; band < 3; ++band)
                s[band] += e[band] * (inside ? kInv4Pi : hgFloat(mu, float(m.g[band])));
        }
        return s;
    }
    const LobeSource& l = *ctx.lobes;
    if (l.scale[v].y <= 0.0f && l.scale[v].x <= 0.0f && l.scale[v].z <= 0.0f) return s;
    const float mu = glm::dot(l.axis[v], omega);
    if (ctx.greyPhase) {
        const float phase = diffusePhaseFloat(mu, l.shape[v].x, l.shape[v].y, float(m.g.x));
        return l.scale[v] * phase;
    }
    for (int band = 0; band < 3; ++band)
        s[band] =
            l.scale[v][band] * diffusePhaseFloat(mu, l.shape[v].x, l.shape[v].y, float(m.g[band]));
    return s;
}

// Integral over a step of length s through extinction sigma (mean of its ends) of a source
// linear from sourceNear (at the end reached) to sourceFar, plus the radiance entering at the
// far end attenuated: per band.
glm::vec3 stepRadiance(const glm::vec3& inFar, const glm::vec3& sourceFar,
                       const glm::vec3& sourceNear, const glm::vec3& sigma, float s)
{
    glm::vec3 out;
    for (int b = 0; b < 3; ++b) {
        const float tau = sigma[b] * s;
        float e0, e1;  // integral of e^-sigma t over [0, s], and of (t / s) e^-sigma t
        const float t = std::exp(-tau);
        if (tau < 1e-3f) {
            e0 = s * (1.0f - tau * (0.5f - tau / 6.0f));
            e1 = s * (0.5f - tau * (1.0f / 3.0f - tau / 8.0f));
        } else {
            e0 = s * (1.0f - t) / tau;
            e1 = s * (1.0f - t * (1.0f + tau)) / (tau * tau);
        }
        out[b] = inFar[b] * t + sourceNear[b] * (e0 - e1) + sourceFar[b] * e1;
    }
    return out;
}

// One direction's sweep over the grid; the radiance of every voxel goes into `out` times the
// direction's weight.
void sweepDirection(const SweepContext& ctx, const glm::vec3& omega, float weight, Moments& out)
{
    const int n = ctx.n;
    const float ax[3] = {std::fabs(omega.x), std::fabs(omega.y), std::fabs(omega.z)};
    const int a = ax[0] >= ax[1] && ax[0] >= ax[2] ? 0 : (ax[1] >= ax[2] ? 1 : 2);
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const int stepA = omega[a] > 0.0f ? 1 : -1;
    // The upwind point of every voxel centre lies in the previous layer at these offsets (voxel
    // units), the same for all voxels: one set of bilinear weights a direction.
    const float db = -omega[b] / ax[a], dc = -omega[c] / ax[a];
    const int ob = int(std::floor(db)), oc = int(std::floor(dc));
    const float wb = db - float(ob), wc = dc - float(oc);
    const float w00 = (1 - wb) * (1 - wc), w10 = wb * (1 - wc), w01 = (1 - wb) * wc, w11 = wb * wc;
    const float s = ctx.h / ax[a];
    // Layers padded by one zero voxel on every side (vacuum outside the cube), so the bilinear
    // reads need no bounds checks: index (ib + 1) + (ic + 1) * (n + 2).
    const int row = n + 2;
    const size_t padded = size_t(row) * row;
    std::vector<glm::vec3> prevI(padded, glm::vec3(0.0f)), prevS(padded, glm::vec3(0.0f)),
        prevSigma(padded, glm::vec3(0.0f));
    std::vector<glm::vec3> curI(padded, glm::vec3(0.0f)), curS(padded, glm::vec3(0.0f)),
        curSigma(padded, glm::vec3(0.0f));
    int stride[3];
    stride[0] = 1;
    stride[1] = n;
    stride[2] = n * n;
    // Bilinear weights against the padded neighbours; ob, oc in [-2, 1] stay inside the padding
    // because |db|, |dc| <= 1.
    const int o00 = ob + oc * row, o10 = o00 + 1, o01 = o00 + row, o11 = o01 + 1;
    for (int step = 0; step < n; ++step) {
        const int ia = stepA > 0 ? step : n - 1 - step;
        for (int ic = 0; ic < n; ++ic) {
            size_t v = size_t(ia) * stride[a] + size_t(ic) * stride[c];
            int l = (ic + 1) * row + 1;
            for (int ib = 0; ib < n; ++ib, v += stride[b], ++l) {
                const glm::vec3 sigmaHere = ctx.sigmaT[v];
                const glm::vec3 sourceHere = sourceAt(ctx, v, omega);
                const glm::vec3 inFar = w00 * prevI[l + o00] + w10 * prevI[l + o10] +
                                        w01 * prevI[l + o01] + w11 * prevI[l + o11];
                const glm::vec3 sourceFar = w00 * prevS[l + o00] + w10 * prevS[l + o10] +
                                            w01 * prevS[l + o01] + w11 * prevS[l + o11];
                const glm::vec3 sigmaFar = w00 * prevSigma[l + o00] + w10 * prevSigma[l + o10] +
                                           w01 * prevSigma[l + o01] + w11 * prevSigma[l + o11];
                const glm::vec3 I =
                    stepRadiance(inFar, sourceFar, sourceHere, 0.5f * (sigmaHere + sigmaFar), s);
                curI[l] = I;
                curS[l] = sourceHere;
                curSigma[l] = sigmaHere;
                const glm::vec3 wI = weight * I;
                out.fluence[v] += wI;
                out.flux[v] += wI.y * omega;
                out.diagonal[v] += wI.y * omega * omega;
                out.offDiagonal[v] +=
                    wI.y * glm::vec3(omega.x * omega.y, omega.x * omega.z, omega.y * omega.z);
            }
        }
        std::swap(prevI, curI);
        std::swap(prevS, curS);
        std::swap(prevSigma, curSigma);
    }
}

// All directions of one order, in fixed chunks summed in order.
Moments sweepOrder(const SweepContext& ctx, const std::vector<glm::dvec3>& directions, int threads)
{
    const size_t voxels = size_t(ctx.n) * ctx.n * ctx.n;
    const int chunks = std::min<int>(kDirectionChunks, int(directions.size()));
    std::vector<Moments> partial(chunks);
    const float weight = float(4.0 * kPi / double(directions.size()));
    ParallelOptions parallel;
    parallel.threads = threads;
    parallelFor(
        chunks,
        [&](int64_t chunk) {
            partial[chunk].resize(voxels);
            for (size_t k = size_t(chunk); k < directions.size(); k += size_t(chunks))
                sweepDirection(ctx, glm::vec3(directions[k]), weight, partial[chunk]);
        },
        parallel);
    Moments sum = std::move(partial[0]);
    for (int chunk = 1; chunk < chunks; ++chunk) sum.add(partial[chunk]);
    return sum;
}

}  // namespace

DiffuseLobe diffuseLobe(const glm::vec3& fluence, const glm::vec3& flux, const glm::vec3& diagonal,
                        const glm::vec3& offDiagonal)
{
    DiffuseLobe lobe;
    lobe.fluence = fluence;
    const float phi = fluence.y;
    if (!(phi > 0.0f)) return lobe;
    const float len = glm::length(flux);
    if (!(len > 1e-6f * phi)) return lobe;  // isotropic as far as the moments tell
    const glm::vec3 u = flux / len;
    lobe.flow = u * std::min(1.0f, len / phi);
    const float q =
        u.x * u.x * diagonal.x + u.y * u.y * diagonal.y + u.z * u.z * diagonal.z +
        2.0f * (u.x * u.y * offDiagonal.x + u.x * u.z * offDiagonal.y + u.y * u.z * offDiagonal.z);
    // P_2 averages lie in [-1/2, 1].
    lobe.k2 = std::clamp(0.5f * (3.0f * q / phi - 1.0f), -0.5f, 1.0f);
    return lobe;
}

std::vector<DiffuseLobe> diffuseLobes(const DiffuseLightField& field)
{
    std::vector<DiffuseLobe> lobes(field.fluence.size());
    for (size_t v = 0; v < lobes.size(); ++v)
        lobes[v] = diffuseLobe(field.fluence[v], field.flux[v], field.momentDiagonal[v],
                               field.momentOffDiagonal[v]);
    return lobes;
}

DiffuseLobe sampleDiffuseLobes(const std::vector<DiffuseLobe>& lobes, int n, const glm::dvec3& uvw)
{
    DiffuseLobe out;
    if (n <= 0 || lobes.size() != size_t(n) * n * n) return out;
    const glm::dvec3 f = glm::clamp(uvw * double(n) - 0.5, glm::dvec3(0.0), glm::dvec3(n - 1));
    const glm::ivec3 i0 = glm::min(glm::ivec3(f), glm::ivec3(n - 1));
    const glm::ivec3 i1 = glm::min(i0 + 1, glm::ivec3(n - 1));
    const glm::dvec3 w = f - glm::dvec3(i0);
    glm::dvec3 fluence(0.0), flow(0.0);
    double k2 = 0.0;
    for (int c = 0; c < 8; ++c) {
        const int x = c & 1 ? i1.x : i0.x, y = c & 2 ? i1.y : i0.y, z = c & 4 ? i1.z : i0.z;
        const double wt =
            (c & 1 ? w.x : 1 - w.x) * (c & 2 ? w.y : 1 - w.y) * (c & 4 ? w.z : 1 - w.z);
        const DiffuseLobe& l = lobes[(size_t(z) * n + y) * n + x];
        fluence += wt * glm::dvec3(l.fluence);
        flow += wt * glm::dvec3(l.flow);
        k2 += wt * l.k2;
    }
    out.fluence = glm::vec3(fluence);
    out.flow = glm::vec3(flow);
    out.k2 = float(k2);
    return out;
}

double diffusePhase(double mu, double meanCosine, double k2, double g)
{
    const double a = std::min(1.0, meanCosine);
    const double p2 = 0.5 * (3.0 * mu * mu - 1.0);
    return std::max(0.0, henyeyGreenstein(mu, g * a) + 1.25 / kPi * g * g * (k2 - a * a) * p2);
}

glm::dvec3 diffuseInScattering(const glm::dvec3& sigmaS, const DiffuseLobe& lobe,
                               const glm::dvec3& g, const glm::dvec3& direction)
{
    const glm::dvec3 flow(lobe.flow);
    const double a = glm::length(flow);
    const double mu = a > 0.0 ? glm::dot(flow, direction) / a : 0.0;
    glm::dvec3 j;
    for (int b = 0; b < 3; ++b)
        j[b] =
            sigmaS[b] * std::max(0.0, double(lobe.fluence[b])) * diffusePhase(mu, a, lobe.k2, g[b]);
    return j;
}

DiffuseLightMedium makeDiffuseLightMedium(const DensityGridView& density,
                                          const std::vector<StarTransmittanceField>& transmittance,
                                          const std::vector<IlluminatingStar>& stars,
                                          const ReflectionEmissionOptics& optics, double sizePc,
                                          int resolution)
{
    const int fine = density.nx;
    if (density.ny != fine || density.nz != fine || resolution < 1 || fine % resolution != 0)
        throw std::invalid_argument(
            "makeDiffuseLightMedium: a cube whose edge is a multiple of the resolution");
    if (transmittance.size() != stars.size())
        throw std::invalid_argument("makeDiffuseLightMedium: one transmittance field per star");
    for (const StarTransmittanceField& t : transmittance)
        if (t.nx != fine || t.ny != fine || t.nz != fine)
            throw std::invalid_argument("makeDiffuseLightMedium: transmittance of another grid");
    const int n = resolution, f = fine / n;
    const size_t voxels = size_t(n) * n * n;
    const glm::dvec3 extinction = relativeExtinctionRgb(optics.R_V);
    const double perFine = 1.0 / (double(f) * f * f);
    const double rMinPc = 0.5 / fine * sizePc;
    DiffuseLightMedium m;
    m.n = n;
    m.albedo = optics.albedo;
    m.g = optics.g;
    m.sigmaS.assign(voxels, glm::vec3(0.0f));
    for (size_t s = 0; s < stars.size(); ++s)
        m.stars.push_back({stars[s].positionTex, std::vector<glm::vec3>(voxels, glm::vec3(0.0f))});
    for (int z = 0; z < fine; ++z)
        for (int y = 0; y < fine; ++y)
            for (int x = 0; x < fine; ++x) {
                const size_t i = (size_t(z) * fine + y) * fine + x;
                const double rho = std::max(0.0f, density.values[i]);
                if (!(rho > 0.0)) continue;
                const size_t v = (size_t(z / f) * n + y / f) * n + x / f;
                const glm::dvec3 sigmaS = optics.densityScale * rho * extinction;
                m.sigmaS[v] += glm::vec3(sigmaS * perFine);
                const glm::dvec3 centre((x + 0.5) / fine, (y + 0.5) / fine, (z + 0.5) / fine);
                for (size_t s = 0; s < stars.size(); ++s) {
                    const double rPc = glm::length(centre - stars[s].positionTex) * sizePc;
                    const glm::dvec3 e = illuminationFromTransmittance(
                        stars[s].luminosityRgb, rPc, rMinPc, transmittance[s].at(x, y, z));
                    m.stars[s].firstScattering[v] += glm::vec3(sigmaS * e * perFine);
                }
            }
    return m;
}

std::vector<glm::dvec3> fibonacciDirections(int count)
{
    std::vector<glm::dvec3> dirs;
    dirs.reserve(count);
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / count;
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const double phi = golden * k;
        dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
    return dirs;
}

DiffuseLightField solveDiffuseLight(const DiffuseLightMedium& medium,
                                    const DiffuseLightOptions& options)
{
    const int n = medium.n;
    const size_t voxels = size_t(n) * n * n;
    if (n < 1 || medium.sigmaS.size() != voxels)
        throw std::invalid_argument("solveDiffuseLight: sigmaS must hold n^3 voxels");
    for (const auto& star : medium.stars)
        if (star.firstScattering.size() != voxels)
            throw std::invalid_argument("solveDiffuseLight: a star's source must hold n^3 voxels");
    if (options.directions < 6 || options.firstOrderDirections < 6)
        throw std::invalid_argument("solveDiffuseLight: at least 6 directions");
    const double albedo = std::clamp(medium.albedo, 1e-3, 1.0);
    const int threads = options.threads;  // <= 0: the process's thread count (parallel.h)

    SweepContext ctx;
    ctx.n = n;
    ctx.h = 1.0f / float(n);
    ctx.medium = &medium;
    ctx.greyPhase = medium.g.x == medium.g.y && medium.g.y == medium.g.z;
    ctx.sigmaT.resize(voxels);
    for (size_t v = 0; v < voxels; ++v) ctx.sigmaT[v] = medium.sigmaS[v] / float(albedo);
    for (const auto& star : medium.stars) {
        std::vector<glm::vec3> dirs(voxels, glm::vec3(0.0f));
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::dvec3 centre((x + 0.5) / n, (y + 0.5) / n, (z + 0.5) / n);
                    const glm::dvec3 d = centre - star.positionTex;
                    // Within the star's own voxel its light leaves in every direction.
                    const double half = 0.5 / n;
                    if (std::fabs(d.x) < half && std::fabs(d.y) < half && std::fabs(d.z) < half)
                        continue;
                    dirs[(size_t(z) * n + y) * n + x] = glm::vec3(glm::normalize(d));
                }
        ctx.starDirections.push_back(std::move(dirs));
    }

    DiffuseLightField field;
    field.n = n;
    Moments total;
    total.resize(voxels);
    const std::vector<glm::dvec3> first = fibonacciDirections(options.firstOrderDirections);
    const std::vector<glm::dvec3> later = fibonacciDirections(options.directions);
    Moments order = sweepOrder(ctx, first, threads);
    double sum = 0.0;
    for (int k = 1;; ++k) {
        double orderFluence = 0.0;
        total.add(order);
        for (size_t v = 0; v < voxels; ++v) orderFluence += order.fluence[v].y;
        sum += orderFluence;
        field.fluenceByOrder.push_back(orderFluence);
        field.orders = k;
        if (k >= options.maxOrders || !(orderFluence > options.tolerance * sum)) break;
        const LobeSource lobes = lobesOf(medium, order);
        ctx.lobes = &lobes;
        order = sweepOrder(ctx, later, threads);
    }

    field.fluence = std::move(total.fluence);
    field.flux = std::move(total.flux);
    field.momentDiagonal = std::move(total.diagonal);
    field.momentOffDiagonal = std::move(total.offDiagonal);
    return field;
}

}  // namespace nebula
