// `nebula prep`'s processing (VolumePrep): each step against what it must do exactly, then the
// whole chain on a small synthetic cloud.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "data/NebulaGenerator.h"
#include "data/VolumePrep.h"

namespace nebula {
namespace {

double sum(const GridF& g)
{
    double s = 0.0;
    for (float v : g.values()) s += v;
    return s;
}

float maxOf(const GridF& g) { return *std::max_element(g.values().begin(), g.values().end()); }

GridF randomGrid(int nx, int ny, int nz, uint32_t seed)
{
    std::mt19937 rng(seed);
    GridF g(nx, ny, nz);
    for (float& v : g.values()) v = float(rng() >> 8) / float(1u << 24);
    return g;
}

// A Gaussian blob of 1/e radius `radius` (fraction of the largest dim) at `centre` (fractions).
GridF blob(int nx, int ny, int nz, double cx, double cy, double cz, double radius)
{
    GridF g(nx, ny, nz);
    const double L = std::max({nx, ny, nz});
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x) {
                const double dx = (x + 0.5 - cx * nx) / L, dy = (y + 0.5 - cy * ny) / L,
                             dz = (z + 0.5 - cz * nz) / L;
                g.at(x, y, z) = float(std::exp(-(dx * dx + dy * dy + dz * dz) / (radius * radius)));
            }
    return g;
}

TEST(VolumePrep, DefaultResolutionIsTheNextPowerOfTwoFrom16To256)
{
    EXPECT_EQ(defaultPrepResolution(5, 3, 2), 16);
    EXPECT_EQ(defaultPrepResolution(16, 16, 16), 16);
    EXPECT_EQ(defaultPrepResolution(17, 3, 2), 32);
    EXPECT_EQ(defaultPrepResolution(100, 200, 129), 256);
    EXPECT_EQ(defaultPrepResolution(1024, 1024, 1024), 256);
}

TEST(VolumePrep, ChecksItsParameters)
{
    PrepParams p;
    EXPECT_NO_THROW(checkPrepParams(p));
    p.resolution = 100;
    EXPECT_THROW(checkPrepParams(p), std::invalid_argument);
    p = PrepParams();
    p.resolution = 1024;
    EXPECT_THROW(checkPrepParams(p), std::invalid_argument);
    p = PrepParams();
    p.edgeFade = 0.5;
    EXPECT_THROW(checkPrepParams(p), std::invalid_argument);
    p = PrepParams();
    p.lowpassSigma = std::nan("");
    EXPECT_THROW(checkPrepParams(p), std::invalid_argument);
    p = PrepParams();
    p.star[1] = 1.5;
    EXPECT_THROW(checkPrepParams(p), std::invalid_argument);
}

TEST(VolumePrep, LowpassPreservesMassAndSmooths)
{
    // Random values touching every face: the mirrored borders must not lose or gain mass.
    GridF g = randomGrid(20, 12, 9, 3);
    const double before = sum(g);
    GridF smoothed = g;
    gaussianLowpass(smoothed, 1.5);
    // Float sums of ~2000 values through three passes: 1e-5 relative covers the rounding.
    EXPECT_NEAR(sum(smoothed), before, 1e-5 * before);
    // Smoothing shrinks the spread of uniform noise (variance 1/12) several times over.
    double var0 = 0.0, var1 = 0.0;
    const double mean = before / double(g.voxelCount());
    for (size_t i = 0; i < g.voxelCount(); ++i) {
        var0 += std::pow(g.values()[i] - mean, 2.0);
        var1 += std::pow(smoothed.values()[i] - mean, 2.0);
    }
    EXPECT_LT(var1, 0.2 * var0);
    // A sigma far wider than the grid (mirrored many times over) still keeps the mass and
    // tends to the mean.
    GridF wide = g;
    gaussianLowpass(wide, 40.0);
    EXPECT_NEAR(sum(wide), before, 1e-4 * before);
    EXPECT_NEAR(wide.at(0, 0, 0), mean, 0.02);
    // Sigma 0 leaves the grid alone.
    GridF same = g;
    gaussianLowpass(same, 0.0);
    EXPECT_EQ(same.values(), g.values());
}

TEST(VolumePrep, EdgeFadeIsZeroOnEveryFaceAndOneInside)
{
    const int n = 32;
    GridF g(n, n, n, 1.0f);
    applyEdgeFade(g, placeInCube(n, n, n), 0.1);
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            for (const int f : {0, n - 1}) {
                ASSERT_EQ(g.at(f, a, b), 0.0f) << f << " " << a << " " << b;
                ASSERT_EQ(g.at(a, f, b), 0.0f);
                ASSERT_EQ(g.at(a, b, f), 0.0f);
            }
        }
    // 0.1 x 32 = 3.2 voxels of fade: from the fifth layer in, untouched; rising in between.
    EXPECT_EQ(g.at(4, 4, 4), 1.0f);
    EXPECT_EQ(g.at(n / 2, n / 2, n / 2), 1.0f);
    EXPECT_GT(g.at(2, 16, 16), g.at(1, 16, 16));
    EXPECT_GT(g.at(1, 16, 16), 0.0f);
    // Zero fade changes nothing.
    GridF h(n, n, n, 1.0f);
    applyEdgeFade(h, placeInCube(n, n, n), 0.0);
    EXPECT_EQ(h.at(0, 0, 0), 1.0f);
}

TEST(VolumePrep, ResampleReproducesALinearFieldExactly)
{
    // Trilinear interpolation is exact for a linear function, so 2x up-sampling of
    // f = x + 2y + 3z (in input voxel units) must give f at every output voxel centre away from
    // the clamped outermost half voxel.
    const int m = 8, n = 16;
    GridF in(m, m, m);
    for (int z = 0; z < m; ++z)
        for (int y = 0; y < m; ++y)
            for (int x = 0; x < m; ++x)
                in.at(x, y, z) = float((x + 0.5) + 2 * (y + 0.5) + 3 * (z + 0.5));
    const GridF out = resampleToCube(in, n);
    ASSERT_EQ(out.nx(), n);
    for (int z = 1; z < n - 1; ++z)
        for (int y = 1; y < n - 1; ++y)
            for (int x = 1; x < n - 1; ++x) {
                const double X = (x + 0.5) / 2, Y = (y + 0.5) / 2, Z = (z + 0.5) / 2;
                ASSERT_NEAR(out.at(x, y, z), X + 2 * Y + 3 * Z, 1e-4) << x << "," << y << "," << z;
            }
}

TEST(VolumePrep, ResampleKeepsTheAspectAndPadsWithZero)
{
    // 32 x 32 x 8 in a 32^3 cube: z layers 12..19 hold the data, the rest is padding.
    GridF in(32, 32, 8, 2.0f);
    const GridF out = resampleToCube(in, 32);
    for (int z = 0; z < 32; ++z) {
        const float expected = (z >= 12 && z < 20) ? 2.0f : 0.0f;
        EXPECT_EQ(out.at(16, 16, z), expected) << z;
    }
    const CubePlacement box = placeInCube(32, 32, 8);
    EXPECT_DOUBLE_EQ(box.lo[2], 0.375);
    EXPECT_DOUBLE_EQ(box.hi[2], 0.625);
    EXPECT_DOUBLE_EQ(box.lo[0], 0.0);
    // And the fade then follows the data's box, so its faces are zero too.
    GridF faded = out;
    applyEdgeFade(faded, box, 0.05);
    EXPECT_EQ(faded.at(16, 16, 12), 0.0f);
    EXPECT_EQ(faded.at(16, 16, 19), 0.0f);
    EXPECT_GT(faded.at(16, 16, 15), 0.0f);
}

TEST(VolumePrep, PercentileOfPositiveVoxels)
{
    GridF g(10, 10, 2, 0.0f);  // half zeros, which must not count
    for (int i = 0; i < 100; ++i) g.values()[size_t(i)] = float(i + 1);
    EXPECT_EQ(percentileOfPositive(g, 100.0), 100.0f);
    EXPECT_EQ(percentileOfPositive(g, 50.0), 50.0f);
    EXPECT_EQ(percentileOfPositive(g, 99.5), 100.0f);
    EXPECT_EQ(percentileOfPositive(g, 1.0), 1.0f);
    EXPECT_EQ(percentileOfPositive(GridF(2, 2, 2), 50.0), 0.0f);
}

TEST(VolumePrep, EmissionIsDensitySquaredAndOiiiFallsOffFromTheStar)
{
    const int n = 16;
    GridF rho(n, n, n, 0.5f);
    const std::array<double, 3> star{{0.5, 0.5, 0.5}};
    const GridF e = emissionFromDensity(rho, star, 0.0);
    EXPECT_EQ(e.at(0, 3, 7), 0.25f);
    // Within an ionised radius only: full inside 0.9 R, zero beyond R.
    const GridF inner = emissionFromDensity(rho, star, 0.25);
    EXPECT_EQ(inner.at(8, 8, 8), 0.25f);  // r = 0.03
    EXPECT_EQ(inner.at(0, 8, 8), 0.0f);   // r = 0.47
    const GridF o = oiiiFromEmission(e, star, 0.2);
    // r of voxel (8,8,8): sqrt(3) x 0.5/16.
    const double r = std::sqrt(3.0) * 0.5 / n;
    EXPECT_NEAR(o.at(8, 8, 8), 0.25 * std::exp(-(r / 0.2) * (r / 0.2)), 1e-6);
    EXPECT_LT(o.at(0, 8, 8), 0.1f * o.at(8, 8, 8));
    for (size_t i = 0; i < o.voxelCount(); ++i) ASSERT_LE(o.values()[i], e.values()[i]);
}

TEST(VolumePrep, PrepareVolumeMakesFadedNormalisedChannelsAndAPyramid)
{
    PrepInput input;
    input.density = blob(40, 40, 24, 0.5, 0.5, 0.5, 0.25);
    PrepParams params;
    PrepReport report;
    int calls = 0;
    const NebulaVolume volume = prepareVolume(
        input, params, [&](const std::string&, int, int) { ++calls; }, &report);
    EXPECT_EQ(report.resolution, 64);
    EXPECT_GT(calls, 5);
    EXPECT_TRUE(report.emissionDerived);
    ASSERT_EQ(volume.levels.size(), 3u);  // 64, 32, 16
    const VolumeLevel& fine = volume.finest();
    ASSERT_TRUE(fine.hasOiii());
    // Normalised: the 99.5th percentile of positive voxels is 1 (before the fade).
    EXPECT_GT(maxOf(fine.density), 1.0f);
    EXPECT_LT(maxOf(fine.density), 1.3f);
    // Every face of the cube is exactly 0 in every channel.
    for (const GridF* g : {&fine.density, &fine.emission, &fine.oiii})
        for (int a = 0; a < 64; ++a)
            for (int b = 0; b < 64; ++b)
                for (const int f : {0, 63}) {
                    ASSERT_EQ(g->at(f, a, b), 0.0f);
                    ASSERT_EQ(g->at(a, f, b), 0.0f);
                    ASSERT_EQ(g->at(a, b, f), 0.0f);
                }
    // e = rho^2, to float rounding.
    for (size_t i = 0; i < fine.density.voxelCount(); i += 97)
        ASSERT_NEAR(fine.emission.values()[i], fine.density.values()[i] * fine.density.values()[i],
                    1e-6);
    // Every level carries oiii, the box average of the finer one.
    for (const VolumeLevel& level : volume.levels)
        EXPECT_TRUE(level.hasOiii()) << level.resolution();
    EXPECT_EQ(volume.levels[1].oiii.values(), downsample2x(fine.oiii).values());
    EXPECT_NEAR(sum(volume.levels[2].oiii) * 64.0, sum(fine.oiii), 1e-4 * sum(fine.oiii));
}

TEST(VolumePrep, AntiAliasingSuppressesDetailTheCubeCannotHold)
{
    // Waves of 3 input voxels along x, in a cube 4x coarser (whose Nyquist limit is 8 input
    // voxels): without the anti-alias they come through as a false pattern of the cube's
    // voxels, with it the cube holds only the mean.
    const int m = 64;
    GridF checker(m, m, m);
    for (int z = 0; z < m; ++z)
        for (int y = 0; y < m; ++y)
            for (int x = 0; x < m; ++x)
                checker.at(x, y, z) = float(0.6 + 0.4 * std::cos(2.0 * M_PI * (x + 0.5) / 3.0));
    auto spread = [](const NebulaVolume& v) {
        const GridF& g = v.finest().density;
        float lo = 1e9f, hi = -1e9f;
        for (int z = 6; z < 10; ++z)
            for (int y = 6; y < 10; ++y)
                for (int x = 6; x < 10; ++x)
                    lo = std::min(lo, g.at(x, y, z)), hi = std::max(hi, g.at(x, y, z));
        return (hi - lo) / hi;
    };
    PrepParams params;
    params.resolution = 16;
    params.normalization = Normalization::None;
    params.oiii = false;
    const NebulaVolume filtered = prepareVolume({checker, GridF()}, params);
    params.antiAlias = false;
    const NebulaVolume aliased = prepareVolume({checker, GridF()}, params);
    EXPECT_LT(spread(filtered), 0.02);
    EXPECT_GT(spread(aliased), 0.3);
    EXPECT_FALSE(filtered.finest().hasOiii());
}

TEST(VolumePrep, GivenEmissionIsKeptNotDerivedAndZeroDensityIsRejected)
{
    PrepInput input;
    input.density = blob(16, 16, 16, 0.5, 0.5, 0.5, 0.3);
    input.emission = GridF(16, 16, 16, 3.0f);
    PrepParams params;
    params.edgeFade = 0.0;
    params.normalization = Normalization::None;
    PrepReport report;
    const NebulaVolume v = prepareVolume(input, params, {}, &report);
    EXPECT_FALSE(report.emissionDerived);
    EXPECT_EQ(v.finest().emission.at(8, 8, 8), 3.0f);
    EXPECT_THROW(prepareVolume({GridF(8, 8, 8), GridF()}, PrepParams()), std::invalid_argument);
    EXPECT_THROW(prepareVolume({GridF(8, 8, 8, 1.0f), GridF(4, 4, 4)}, PrepParams()),
                 std::invalid_argument);
}

TEST(NebulaGenerator, OiiiIsEmissionTimesTheFalloffFromTheCentralStar)
{
    GeneratorParams params;
    params.resolution = 16;
    const NebulaVolume v = generateNebula(params);
    for (const VolumeLevel& level : v.levels) ASSERT_TRUE(level.hasOiii());
    const VolumeLevel& fine = v.finest();
    double oiii = 0.0, emission = 0.0;
    for (int z = 0; z < 16; ++z)
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                const double dx = (x + 0.5) / 16 - 0.5, dy = (y + 0.5) / 16 - 0.5,
                             dz = (z + 0.5) / 16 - 0.5;
                const double w =
                    oiiiWeight(std::sqrt(dx * dx + dy * dy + dz * dz), kDefaultOiiiRadius);
                ASSERT_NEAR(fine.oiii.at(x, y, z), fine.emission.at(x, y, z) * w,
                            1e-6 * (1.0 + fine.emission.at(x, y, z)));
                oiii += fine.oiii.at(x, y, z), emission += fine.emission.at(x, y, z);
            }
    EXPECT_GT(emission, 0.0);
    EXPECT_GT(oiii, 0.05 * emission);
    EXPECT_LT(oiii, emission);
}

}  // namespace
}  // namespace nebula
