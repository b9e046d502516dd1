// Per-voxel, per-band illumination (thesis eq. 2.6): the O(N^3) sweep against the exact brute
// force on noisy densities (star inside, off-centre, outside), against the analytic answer in a
// homogeneous medium, and the exactness / additivity of the line integral it is built on.
#include "physics/illumination.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <iostream>
#include <vector>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/ray_box.h"

using namespace nebula;

namespace {

// Deterministic noise of our own: an integer hash of the lattice point.
double lattice(int x, int y, int z, uint32_t seed)
{
    uint32_t h = seed ^ (uint32_t(x) * 0x8da6b343u) ^ (uint32_t(y) * 0xd8163841u) ^
                 (uint32_t(z) * 0xcb1ab31fu);
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h * (1.0 / 4294967296.0);
}

double valueNoise(const glm::dvec3& p, uint32_t seed)
{
    const glm::dvec3 f = glm::floor(p);
    const glm::dvec3 t = p - f;
    const glm::dvec3 s = t * t * (3.0 - 2.0 * t);  // smoothstep between lattice values
    const int x = int(f.x), y = int(f.y), z = int(f.z);
    double v = 0.0;
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx)
                v += (dx ? s.x : 1 - s.x) * (dy ? s.y : 1 - s.y) * (dz ? s.z : 1 - s.z) *
                     lattice(x + dx, y + dy, z + dz, seed);
    return v;
}

// Clumpy dust: four octaves of value noise (3 to 24 per cube edge: the finest has a period of
// 1.7 voxels at 40^3), thresholded so there are empty holes and dense knots, plus 5 %
// voxel-to-voxel white noise. Mean density ~0.5, maximum ~2. Harsher than real data, which the
// pipeline low-pass filters (thesis 3.3.1).
std::vector<float> noisyDensity(int n, uint32_t seed)
{
    std::vector<float> d(size_t(n) * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const glm::dvec3 u((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n);
                double f = 0.0, amp = 1.0;
                for (int o = 0; o < 4; ++o, amp *= 0.5)
                    f += amp * (valueNoise(u * (3.0 * (1 << o)), seed + o) - 0.5);
                const double white = 0.05 * (lattice(i, j, k, seed ^ 0xabcdefu) - 0.5);
                d[(size_t(k) * n + j) * n + i] = float(std::max(0.0, 0.5 + 2.0 * f + white));
            }
    return d;
}

DensityGridView view(const std::vector<float>& d, int n) { return {n, n, n, d.data()}; }

struct Errors {
    double rms = 0.0, max = 0.0;
};

Errors relativeErrors(const IlluminationField& a, const IlluminationField& ref)
{
    Errors e;
    double sumSq = 0.0;
    for (size_t i = 0; i < ref.values.size(); ++i) {
        const double r = (double(a.values[i]) - ref.values[i]) / ref.values[i];
        sumSq += r * r;
        e.max = std::max(e.max, std::fabs(r));
    }
    e.rms = std::sqrt(sumSq / double(ref.values.size()));
    return e;
}

// V-band optical depth ~2.5 across the cube at the mean density, so tau_B ~ 3.3: a reflection
// nebula that is optically thick in its dense knots, as in Magnor et al. 2005.
IlluminationMedium testMedium()
{
    IlluminationMedium m;
    m.sigmaSctScale = 3.0;  // tau_opt per edge at density 1 = 3 / 0.6 = 5
    m.albedo = 0.6;
    const glm::dvec3 e = relativeExtinctionRgb(3.1);
    m.relativeExtinction = {e.r, e.g, e.b};
    return m;
}

void expectSweepMatchesBruteForce(int n, const glm::dvec3& star, const char* label)
{
    const std::vector<float> d = noisyDensity(n, 7);
    const std::vector<PointStar> stars{{star, {1.0, 1.0, 1.0}}};
    const IlluminationField sweep = illuminate(view(d, n), stars, testMedium());
    const IlluminationField exact = illuminateBruteForce(view(d, n), stars, testMedium());
    const Errors e = relativeErrors(sweep, exact);
    std::cout << "[IlluminationTest] " << label << " " << n << "^3: RMS relative error "
              << e.rms * 100 << " %, max " << e.max * 100 << " % (all bands)\n";
    // Issue 3: RMS relative error <= 1 % against brute-force ray marching.
    EXPECT_LE(e.rms, 0.01) << label;
}

}  // namespace

TEST(Illumination, LineIntegralIsExactForTrilinearDensity)
{
    const int n = 12;
    const std::vector<float> d = noisyDensity(n, 3);
    const DensityGridView g = view(d, n);
    const glm::dvec3 a(0.03, 0.91, 0.2), b(0.97, 0.12, 0.77);
    // A midpoint rule with 2e5 steps is good to ~1e-9 here (its error is O(h^2) at each of the
    // ~30 kinks of the trilinear density). 1e-7 leaves margin; a cell crossing missed by the
    // exact integrator would be off by ~1e-3.
    const int steps = 200000;
    double sum = 0.0;
    for (int i = 0; i < steps; ++i) sum += sampleDensity(g, a + (i + 0.5) / steps * (b - a));
    const double midpoint = sum / steps * glm::length(b - a);
    EXPECT_NEAR(densityLineIntegral(g, a, b), midpoint, 1e-7);
    // Reversing the segment changes nothing.
    EXPECT_NEAR(densityLineIntegral(g, b, a), densityLineIntegral(g, a, b), 1e-13);
}

TEST(Illumination, OpticalDepthIsAdditiveAndTransmittanceMultiplies)
{
    const int n = 16;
    const std::vector<float> d = noisyDensity(n, 5);
    const DensityGridView g = view(d, n);
    // Segments starting outside the cube, crossing it, and ending inside.
    const glm::dvec3 a(-0.4, 0.3, 1.2), c(0.8, 0.6, 0.1);
    for (double t : {0.1, 0.37, 0.5, 0.93}) {
        const glm::dvec3 b = a + t * (c - a);
        const double ab = densityLineIntegral(g, a, b), bc = densityLineIntegral(g, b, c);
        const double ac = densityLineIntegral(g, a, c);
        EXPECT_NEAR(ab + bc, ac, 1e-12 * ac) << t;  // exact integrals: rounding only
        EXPECT_NEAR(std::exp(-ab) * std::exp(-bc), std::exp(-ac), 1e-12) << t;  // T(a+b)=T(a)T(b)
    }
    // Outside the cube there is no dust.
    EXPECT_EQ(densityLineIntegral(g, {-1.0, 0.5, 0.5}, {-0.2, 0.5, 0.5}), 0.0);
    EXPECT_EQ(sampleDensity(g, {1.01, 0.5, 0.5}), 0.0);
}

TEST(Illumination, SweepMatchesBruteForceStarAtCentre)
{
    // Not on a voxel centre or plane: a generic position near the middle.
    expectSweepMatchesBruteForce(40, {0.5123, 0.4871, 0.5032}, "star at centre");
}

TEST(Illumination, SweepMatchesBruteForceStarOffCentre)
{
    expectSweepMatchesBruteForce(40, {0.23, 0.61, 0.4}, "star off centre");
}

TEST(Illumination, SweepMatchesBruteForceStarOutside)
{
    expectSweepMatchesBruteForce(40, {-0.4, 0.3, 1.3}, "star outside");
    expectSweepMatchesBruteForce(40, {0.5, 0.5, -0.5}, "star outside on axis");
}

TEST(Illumination, SweepMatchesBruteForceAt64)
{
    expectSweepMatchesBruteForce(64, {0.71, 0.33, 0.52}, "star off centre");
}

TEST(Illumination, HomogeneousMediumMatchesAnalyticAnswer)
{
    const int n = 32;
    const std::vector<float> d(size_t(n) * n * n, 1.0f);
    const double sigmaOpt = 4.0;
    for (const glm::dvec3& star : {glm::dvec3(0.52, 0.47, 0.55), glm::dvec3(1.6, 0.4, 0.7)}) {
        const std::vector<float> tau = opticalDepthSweep(view(d, n), star, sigmaOpt);
        double sumSq = 0.0, maxErr = 0.0;
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const glm::dvec3 x((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n);
                    // tau = sigma * (length of the segment star -> x inside the cube).
                    const RaySpan span =
                        intersectRayBox(star, x - star, glm::dvec3(0.0), glm::dvec3(1.0));
                    const double inside = span.hit ? std::min(span.tExit, 1.0) - span.tEnter : 0.0;
                    const double analytic = sigmaOpt * inside * glm::length(x - star);
                    const double err = tau[(size_t(k) * n + j) * n + i] - analytic;
                    sumSq += err * err;
                    maxErr = std::max(maxErr, std::fabs(err));
                }
        const double rms = std::sqrt(sumSq / (double(n) * n * n));
        std::cout << "[IlluminationTest] homogeneous, star (" << star.x << ", " << star.y << ", "
                  << star.z << "): tau RMS error " << rms << ", max " << maxErr << "\n";
        // Illumination error = tau error (d ln L_ill = -d tau). The sweep interpolates
        // rhoBar = tau / r, which is constant here for the star inside (exact) and smooth for
        // the star outside, where light enters through the faces without interpolation; what
        // is left is float storage, ~1e-7 of tau <= 5. Interpolating tau itself would miss by
        // ~0.07 (7 % of the illumination): 1e-5 catches that and any geometric slip.
        EXPECT_LT(rms, 1e-5);
        EXPECT_LT(maxErr, 1e-5);
    }
    // And the full eq. 2.6 at one voxel, the star inside: L / (4 pi r^2) exp(-sigma r).
    IlluminationMedium m;
    m.sigmaSctScale = 2.4;
    m.albedo = 0.6;  // sigma_opt = 4
    m.relativeExtinction = {1.0};
    const glm::dvec3 star(0.52, 0.47, 0.55);
    const IlluminationField f = illuminate(view(d, n), {{star, {3.0}}}, m);
    const glm::dvec3 x((20 + 0.5) / n, (5 + 0.5) / n, (9 + 0.5) / n);
    const double r = glm::length(x - star);
    // Float storage of L_ill and tau: 1e-6 relative.
    EXPECT_NEAR(f.at(20, 5, 9, 0) / (3.0 / (4 * kPi * r * r) * std::exp(-4.0 * r)), 1.0, 1e-5);
}

TEST(Illumination, BandsDifferOnlyByTheirExtinction)
{
    const int n = 16;
    const std::vector<float> d = noisyDensity(n, 11);
    const IlluminationMedium m = testMedium();
    const glm::dvec3 star(0.3, 0.6, 0.45);
    const IlluminationField f = illuminate(view(d, n), {{star, {2.0, 1.0, 0.5}}}, m);
    const std::vector<float> tau = opticalDepthSweep(view(d, n), star, m.sigmaSctScale / m.albedo);
    for (int v : {0, 100, 2000, 4095}) {
        const double t = tau[v];
        // L_b / L_V = (Phi_b / Phi_V) exp(-tau_V (A_b/A_V - 1)); float storage: 1e-6.
        EXPECT_NEAR(f.values[v * 3 + 0] / f.values[v * 3 + 1],
                    2.0 * std::exp(-t * (m.relativeExtinction[0] - m.relativeExtinction[1])),
                    1e-6 * f.values[v * 3 + 0] / f.values[v * 3 + 1]);
        EXPECT_NEAR(f.values[v * 3 + 2] / f.values[v * 3 + 1],
                    0.5 * std::exp(-t * (m.relativeExtinction[2] - m.relativeExtinction[1])),
                    1e-6 * f.values[v * 3 + 2] / f.values[v * 3 + 1]);
    }
}

TEST(Illumination, StarsAddUp)
{
    const int n = 16;
    const std::vector<float> d = noisyDensity(n, 13);
    const IlluminationMedium m = testMedium();
    const PointStar a{{0.2, 0.3, 0.4}, {1.0, 1.0, 1.0}}, b{{0.9, 1.4, 0.1}, {0.3, 0.5, 2.0}};
    const IlluminationField both = illuminate(view(d, n), {a, b}, m);
    const IlluminationField fa = illuminate(view(d, n), {a}, m);
    const IlluminationField fb = illuminate(view(d, n), {b}, m);
    for (size_t i = 0; i < both.values.size(); ++i)
        EXPECT_NEAR(both.values[i], fa.values[i] + fb.values[i], 1e-6 * both.values[i]);
}

TEST(Illumination, ResultIsIndependentOfThreadCount)
{
    const int n = 24;
    const std::vector<float> d = noisyDensity(n, 17);
    const glm::dvec3 star(0.41, 0.77, -0.2);
    IlluminationOptions one, two, three;
    one.threads = 1;
    two.threads = 2;
    three.threads = 3;
    const std::vector<float> t1 = opticalDepthSweep(view(d, n), star, 5.0, one);
    EXPECT_EQ(t1, opticalDepthSweep(view(d, n), star, 5.0, two));  // bitwise
    EXPECT_EQ(t1, opticalDepthSweep(view(d, n), star, 5.0, three));
}

TEST(Illumination, StarOnAVoxelCentreAndNonCubicGrids)
{
    // A star exactly on a voxel centre and on planes of centres exercises the ties between
    // axes (a voxel at equal distance along two axes belongs to one level only); a non-cubic
    // grid the per-axis voxel sizes and a face ghost layer that is not the same on every axis.
    const int nx = 20, ny = 12, nz = 7;
    std::vector<float> d(size_t(nx) * ny * nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                // Noise on the voxel lattice (features of 2.5 to 5 voxels on every axis, however
                // few voxels the axis has).
                const glm::dvec3 u(i, j, k);
                d[(size_t(k) * ny + j) * nx + i] =
                    float(0.2 + valueNoise(u / 5.0, 21) + 0.5 * valueNoise(u / 2.5, 22));
            }
    const DensityGridView g{nx, ny, nz, d.data()};
    for (const glm::dvec3& star :
         {glm::dvec3(10.5 / nx, 6.5 / ny, 3.5 / nz), glm::dvec3(0.5, 0.5, 0.5),
          glm::dvec3(2.0, 0.5, 0.5), glm::dvec3(0.5, 0.5 / ny, -1.0)}) {
        const std::vector<float> sweep = opticalDepthSweep(g, star, 2.0);
        const std::vector<float> exact = opticalDepthBruteForce(g, star, 2.0);
        double sumSq = 0.0;
        for (size_t i = 0; i < exact.size(); ++i) {
            ASSERT_TRUE(std::isfinite(sweep[i]));
            sumSq += (sweep[i] - exact[i]) * (sweep[i] - exact[i]);
        }
        const double rms = std::sqrt(sumSq / double(exact.size()));
        std::cout << "[IlluminationTest] " << nx << "x" << ny << "x" << nz << ", star (" << star.x
                  << ", " << star.y << ", " << star.z << "): tau RMS error " << rms << "\n";
        // tau up to ~3 here; 5e-3 RMS in tau is 0.5 % in illumination.
        EXPECT_LT(rms, 5e-3);
    }
}
