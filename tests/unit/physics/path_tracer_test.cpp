// The Monte-Carlo path tracer, statistically: single scattering against the semi-analytic sphere
// within its own standard errors, the limits multiple scattering must obey, and determinism.
#include "physics/path_tracer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>

#include "physics/single_scattering_sphere.h"

using namespace nebula;

namespace {

// A homogeneous sphere at the cube centre with exact point density and chord integrals, so the
// comparison with single_scattering_sphere sees the transport only, not a voxelised surface.
PathTracerMedium sphereMedium(double radius, double rho0, double rMinTex)
{
    const glm::dvec3 c(0.5);
    PathTracerMedium m;
    m.density = [=](const glm::dvec3& uvw) { return glm::length(uvw - c) < radius ? rho0 : 0.0; };
    m.densityLineIntegral = [=](const glm::dvec3& a, const glm::dvec3& b) {
        const double L = glm::length(b - a);
        if (!(L > 0.0)) return 0.0;
        const glm::dvec3 u = (b - a) / L;
        const double sC = glm::dot(c - a, u);
        const double b2 = glm::dot(c - a, c - a) - sC * sC;
        if (b2 >= radius * radius) return 0.0;
        const double half = std::sqrt(radius * radius - b2);
        return rho0 * std::max(0.0, std::min(L, sC + half) - std::max(0.0, sC - half));
    };
    m.maxDensity = rho0;
    m.rMinTex = rMinTex;
    return m;
}

// A smooth off-centre blob on a 24^3 grid with a second, fainter clump: something with real
// gradients for the grid medium (trilinear density, exact line integrals).
struct BlobGrid {
    static constexpr int kN = 24;
    std::vector<float> rho;
    BlobGrid() : rho(size_t(kN) * kN * kN)
    {
        for (int z = 0; z < kN; ++z)
            for (int y = 0; y < kN; ++y)
                for (int x = 0; x < kN; ++x) {
                    const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / double(kN);
                    const glm::dvec3 a = p - glm::dvec3(0.5, 0.45, 0.5);
                    const glm::dvec3 b = p - glm::dvec3(0.7, 0.65, 0.4);
                    rho[(size_t(z) * kN + y) * kN + x] =
                        float(std::exp(-glm::dot(a, a) / (2 * 0.18 * 0.18)) +
                              0.5 * std::exp(-glm::dot(b, b) / (2 * 0.08 * 0.08)));
                }
    }
    DensityGridView view() const { return {kN, kN, kN, rho.data()}; }
};

PathTracerVolume blobVolume(const BlobGrid& grid, double albedo, double extinctionPerEdge)
{
    PathTracerVolume v;
    v.medium = gridMedium(grid.view());
    v.worldFromTexture =
        glm::translate(glm::scale(glm::dmat4(1.0), glm::dvec3(2.0)), glm::dvec3(-0.5));
    v.sizePc = 2.0;
    v.optics.albedo = albedo;
    // Fixed extinction (tau_opt,V = extinctionPerEdge per cube edge at rho = 1) while a varies,
    // so changing a changes how much is scattered, not how far light gets.
    v.optics.densityScale = albedo * extinctionPerEdge;
    v.optics.g = glm::dvec3(0.6);
    v.stars = {IlluminatingStar{glm::dvec3(0.45, 0.55, 0.5), glm::dvec3(0.8, 1.0, 1.3)},
               IlluminatingStar{glm::dvec3(1.4, 0.5, 0.5), glm::dvec3(3.0, 2.0, 1.0)}};
    return v;
}

PinholeCamera frontCamera(int size)
{
    PinholeCamera c;
    c.eye = {0.4, -0.3, 6.0};
    c.forward = glm::normalize(-c.eye);
    const glm::dvec3 y(0.0, 1.0, 0.0);
    c.up = glm::normalize(y - glm::dot(y, c.forward) * c.forward);
    c.fovYDegrees = 20.0;
    c.width = c.height = size;
    return c;
}

double seconds(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(PathTracerTest, SingleScatteringMatchesTheSemiAnalyticSphere)
{
    const auto t0 = std::chrono::steady_clock::now();
    HomogeneousSphereScene scene;
    scene.radius = 0.4;
    scene.sizePc = 2.0;
    scene.luminosityRgb = {0.8, 1.0, 1.3};
    scene.optics.densityScale = 1.0;  // tau_opt,V = 0.67 along the radius: not thin
    scene.optics.albedo = 0.6;
    scene.optics.g = {0.4, 0.6, 0.75};  // distinct per band: a band mix-up would show
    const double rMinTex = 1.0 / 64.0;
    scene.rMinPc = rMinTex * scene.sizePc;

    PathTracerVolume v;
    v.medium = sphereMedium(scene.radius, scene.density, rMinTex);
    v.worldFromTexture =
        glm::translate(glm::scale(glm::dmat4(1.0), glm::dvec3(scene.sizePc)), glm::dvec3(-0.5));
    v.sizePc = scene.sizePc;
    v.optics = scene.optics;
    v.stars = {IlluminatingStar{glm::dvec3(0.5), scene.luminosityRgb}};

    const glm::dvec3 eye(0.3, 0.2, 6.0);  // world, pc
    const int samples = 64000;
    double chi2 = 0.0, worstZ = 0.0, worstRelSe = 0.0;
    int terms = 0;
    for (double bTex : {0.0, 0.01, 0.03, 0.08, 0.15, 0.22, 0.3, 0.37}) {
        const glm::dvec3 target(2.0 * bTex, 0.0, 0.0);
        const glm::dvec3 dir = glm::normalize(target - eye);
        const RadianceEstimate pt = pathTraceRay(v, eye, dir, samples, 5, uint64_t(bTex * 1000), 1);
        const glm::dvec3 exact =
            singleScatteringSphereRadiance(scene, eye / scene.sizePc + glm::dvec3(0.5), dir);
        for (int c = 0; c < 3; ++c) {
            ASSERT_GT(pt.standardError[c], 0.0);
            const double z = (pt.mean[c] - exact[c]) / pt.standardError[c];
            chi2 += z * z;
            worstZ = std::max(worstZ, std::fabs(z));
            worstRelSe = std::max(worstRelSe, pt.standardError[c] / exact[c]);
            ++terms;
            // 4.5 sigma: 24 terms, a false alarm has probability 1.6e-4 (and the seed is fixed).
            EXPECT_LT(std::fabs(z), 4.5)
                << "b " << bTex << " band " << c << ": path tracer " << pt.mean[c] << " +- "
                << pt.standardError[c] << ", exact " << exact[c];
        }
    }
    std::cout << "[PathTracerTest] single scattering vs sphere: " << terms << " ray-bands, "
              << samples << " paths each, chi2 " << chi2 << ", worst |z| " << worstZ
              << ", worst standard error " << 100.0 * worstRelSe << " % (" << seconds(t0)
              << " s)\n";
    // chi2 with 24 degrees of freedom: mean 24, sd 7; above 24 + 5 * 7 a systematic error (a
    // few %) is present even when no single ray shows it. Its power needs small errors: 3 %.
    EXPECT_LT(chi2, 24.0 + 5.0 * std::sqrt(2.0 * 24.0));
    EXPECT_LT(worstRelSe, 0.03);
}

TEST(PathTracerTest, MultipleScatteringVanishesWithTheAlbedo)
{
    const auto t0 = std::chrono::steady_clock::now();
    const BlobGrid grid;
    const PinholeCamera camera = frontCamera(16);
    PathTracerOptions options;
    options.samplesPerPixel = 24;
    options.seed = 3;
    auto excess = [&](double albedo) {
        // Same seed for both: identical paths up to the first collision's NEE, so the
        // difference is exactly what orders >= 2 add (no noise of order 1 in it).
        const PathTracerVolume v = blobVolume(grid, albedo, 3.0);
        options.maxOrder = 1;
        const HdrImage single = renderPathTraced(v, camera, options);
        options.maxOrder = 0;
        const HdrImage all = renderPathTraced(v, camera, options);
        double s = 0.0, a = 0.0;
        for (size_t i = 0; i < single.rgba.size(); ++i) {
            if (i % 4 == 3) continue;
            EXPECT_GE(all.rgba[i], single.rgba[i]);  // nothing is subtracted by later orders
            s += single.rgba[i];
            a += all.rgba[i];
        }
        return a / s - 1.0;
    };
    const double high = excess(0.6), low = excess(0.05);
    std::cout << "[PathTracerTest] multiple / single scattering, tau_opt,V = 3 per edge: " << high
              << " at a = 0.6, " << low << " at a = 0.05 (" << seconds(t0) << " s)\n";
    // Order k carries a^k: at fixed extinction the excess over single scattering falls like a
    // (0.05 / 0.6 = 0.083 from order 2 alone, less with the higher orders at 0.6).
    EXPECT_GT(high, 0.1);  // multiple scattering is really traced
    EXPECT_LT(low, 0.15 * high);
    EXPECT_LT(low, 0.05);
}

TEST(PathTracerTest, AllOrdersAreAtLeastSingleScatteringUpToNoise)
{
    const auto t0 = std::chrono::steady_clock::now();
    const BlobGrid grid;
    const PathTracerVolume v = blobVolume(grid, 0.6, 3.0);
    const PinholeCamera camera = frontCamera(16);
    PathTracerOptions options;
    options.samplesPerPixel = 64;
    std::vector<float> seSingle, seAll;
    options.maxOrder = 1;
    options.seed = 11;
    const HdrImage single = renderPathTraced(v, camera, options, &seSingle);
    options.maxOrder = 0;
    options.seed = 12;  // independent samples: the comparison is statistical
    const HdrImage all = renderPathTraced(v, camera, options, &seAll);
    double worstZ = 0.0, sumZ = 0.0;
    int lit = 0;
    for (int p = 0; p < camera.width * camera.height; ++p) {
        for (int c = 0; c < 3; ++c) {
            const double diff = all.rgba[4 * p + c] - single.rgba[4 * p + c];
            const double var = double(seSingle[3 * p + c]) * seSingle[3 * p + c] +
                               double(seAll[3 * p + c]) * seAll[3 * p + c];
            if (!(var > 0.0)) continue;
            ++lit;
            worstZ = std::min(worstZ, diff / std::sqrt(var));
            sumZ += diff / std::sqrt(var);
        }
    }
    // The mean of the per-pixel z over the image, itself in units of its own sigma
    // (1 / sqrt(n) for n independent z of unit variance): a pixel-sum would be dominated by
    // the few noisy pixels near the star.
    const double zTotal = sumZ / std::sqrt(double(lit));
    std::cout << "[PathTracerTest] all orders - single: " << lit << " pixel-bands, most negative z "
              << worstZ << ", image mean z in sigmas " << zTotal << " (" << seconds(t0) << " s)\n";
    ASSERT_GT(lit, 300);
    // ~700 independent comparisons of a non-negative expectation: z < -5 by chance has
    // probability 3e-7 each, 2e-4 over all; few-sample standard errors are themselves noisy,
    // which 5 rather than 4 sigma absorbs.
    EXPECT_GT(worstZ, -5.0);
    // And the excess of multiple scattering (~25 % of single here) is really there.
    EXPECT_GT(zTotal, 5.0);
}

TEST(PathTracerTest, ImageIsBitwiseIdenticalForAnyThreadCount)
{
    const BlobGrid grid;
    const PathTracerVolume v = blobVolume(grid, 0.6, 2.0);
    const PinholeCamera camera = frontCamera(12);
    PathTracerOptions options;
    options.samplesPerPixel = 8;
    options.threads = 1;
    std::vector<float> se1, se2;
    const HdrImage one = renderPathTraced(v, camera, options, &se1);
    options.threads = 2;
    const HdrImage two = renderPathTraced(v, camera, options, &se2);
    ASSERT_EQ(one.rgba.size(), two.rgba.size());
    EXPECT_EQ(0, std::memcmp(one.rgba.data(), two.rgba.data(), one.rgba.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(se1.data(), se2.data(), se1.size() * sizeof(float)));
    // And the pixel is the ray estimate of its stream (row * width + column).
    const int row = 5, x = 7;
    const RadianceEstimate e = pathTraceRay(
        v, camera.eye, pixelRayDirection(camera, x + 0.5, camera.height - 1 - row + 0.5),
        options.samplesPerPixel, options.seed, uint64_t(row * camera.width + x), 0);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(one.pixel(x, row)[c], double(float(e.mean[c])));
    // Something was rendered at all: a blank image would pass the comparisons above.
    double total = 0.0;
    for (size_t i = 0; i < one.rgba.size(); i += 4) total += one.rgba[i + 1];
    EXPECT_GT(total, 0.0);
}

TEST(PathTracerTest, GridMediumTakesTheGridMaximumAndHalfAVoxel)
{
    const BlobGrid grid;
    const PathTracerMedium m = gridMedium(grid.view());
    EXPECT_EQ(m.maxDensity, double(*std::max_element(grid.rho.begin(), grid.rho.end())));
    EXPECT_DOUBLE_EQ(m.rMinTex, 0.5 / BlobGrid::kN);
    // Trilinear never exceeds the largest value, so the majorant holds between centres too.
    for (double t = 0.0; t <= 1.0; t += 1.0 / 97.0)
        EXPECT_LE(m.density(glm::dvec3(t, 0.45 + 0.1 * t, 0.5)), m.maxDensity);
}
