// Grid3 layout, GL_LINEAR/GL_CLAMP_TO_EDGE trilinear sampling and 2x box downsampling.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "data/Grid3.h"

namespace nebula {
namespace {

// Random values in [0, 1) from mt19937's raw output (fully specified by the standard, unlike
// the distributions), so the grids are the same with every standard library.
GridF randomGrid(int nx, int ny, int nz, uint32_t seed)
{
    std::mt19937 rng(seed);
    GridF g(nx, ny, nz);
    for (float& v : g.values()) v = float(rng() >> 8) / float(1u << 24);
    return g;
}

// GL_LINEAR + CLAMP_TO_EDGE written the other way round: a sum over every texel of the tent
// weight max(0, 1 - |t - i|), with the texel index clamped. Clamping t to [-0.5, n - 0.5]
// first reproduces the constant edge value outside the texture.
double bruteForceSample(const GridF& g, double u, double v, double w)
{
    const double tx = std::clamp(u * g.nx() - 0.5, -0.5, g.nx() - 0.5);
    const double ty = std::clamp(v * g.ny() - 0.5, -0.5, g.ny() - 0.5);
    const double tz = std::clamp(w * g.nz() - 0.5, -0.5, g.nz() - 0.5);
    double sum = 0.0;
    for (int k = -1; k <= g.nz(); ++k) {
        for (int j = -1; j <= g.ny(); ++j) {
            for (int i = -1; i <= g.nx(); ++i) {
                const double weight = std::max(0.0, 1.0 - std::fabs(tx - i)) *
                                      std::max(0.0, 1.0 - std::fabs(ty - j)) *
                                      std::max(0.0, 1.0 - std::fabs(tz - k));
                if (weight == 0.0) continue;
                sum += weight * g.at(std::clamp(i, 0, g.nx() - 1), std::clamp(j, 0, g.ny() - 1),
                                     std::clamp(k, 0, g.nz() - 1));
            }
        }
    }
    return sum;
}

TEST(Grid3, IndexIsXFastestThenYThenZ)
{
    GridF g(4, 3, 2);
    EXPECT_EQ(g.voxelCount(), 24u);
    EXPECT_EQ(g.index(0, 0, 0), 0u);
    EXPECT_EQ(g.index(1, 0, 0), 1u);
    EXPECT_EQ(g.index(0, 1, 0), 4u);
    EXPECT_EQ(g.index(0, 0, 1), 12u);
    EXPECT_EQ(g.index(3, 2, 1), 23u);
    g.at(2, 1, 1) = 7.0f;
    EXPECT_EQ(g.values()[2 + 4 * (1 + 3 * 1)], 7.0f);
}

TEST(Grid3, DefaultGridIsEmptyAndFilledGridHoldsTheValue)
{
    EXPECT_TRUE(GridF().empty());
    const GridF g(2, 2, 2, 0.25f);
    EXPECT_FALSE(g.empty());
    for (float v : g.values()) EXPECT_EQ(v, 0.25f);
}

TEST(SampleTrilinear, VoxelCentresReturnVoxelValues)
{
    const GridF g = randomGrid(5, 4, 3, 1);
    for (int z = 0; z < g.nz(); ++z) {
        for (int y = 0; y < g.ny(); ++y) {
            for (int x = 0; x < g.nx(); ++x) {
                const double u = (x + 0.5) / g.nx(), v = (y + 0.5) / g.ny(), w = (z + 0.5) / g.nz();
                // (i + 0.5) / n * n - 0.5 may land an ulp off i; the neighbour then gets a
                // weight of ~1e-16, far below float precision: 1e-6 is float rounding only.
                EXPECT_NEAR(sampleTrilinear(g, u, v, w), g.at(x, y, z), 1e-6)
                    << x << "," << y << "," << z;
            }
        }
    }
}

TEST(SampleTrilinear, MidwayBetweenCentresIsTheMeanOfTheEightNeighbours)
{
    const GridF g = randomGrid(4, 4, 4, 2);
    for (int z = 0; z + 1 < g.nz(); ++z) {
        for (int y = 0; y + 1 < g.ny(); ++y) {
            for (int x = 0; x + 1 < g.nx(); ++x) {
                double mean = 0.0;
                for (int k = 0; k < 8; ++k) {
                    mean += g.at(x + (k & 1), y + (k >> 1 & 1), z + (k >> 2));
                }
                mean /= 8.0;
                const double u = (x + 1.0) / g.nx(), v = (y + 1.0) / g.ny(), w = (z + 1.0) / g.nz();
                // Weights are exactly 0.5 here; the only error is the final float rounding.
                EXPECT_NEAR(sampleTrilinear(g, u, v, w), mean, 1e-6);
            }
        }
    }
}

TEST(SampleTrilinear, ClampsToTheEdgeVoxelsOutsideTheCentres)
{
    GridF g(3, 1, 1);
    g.at(0, 0, 0) = 1.0f;
    g.at(1, 0, 0) = 2.0f;
    g.at(2, 0, 0) = 4.0f;
    // Between the face and the first centre, and beyond the texture, GL_CLAMP_TO_EDGE gives the
    // edge texel exactly: both taps are that texel.
    for (double u : {-3.0, -0.01, 0.0, 0.1, 0.5 / 3}) {
        EXPECT_EQ(sampleTrilinear(g, u, 0.5, 0.5), 1.0f) << u;
    }
    for (double u : {2.5 / 3, 0.9, 1.0, 1.01, 7.0}) {
        EXPECT_EQ(sampleTrilinear(g, u, 0.5, 0.5), 4.0f) << u;
    }
    // Any v, w on a one-voxel axis reads that voxel.
    EXPECT_EQ(sampleTrilinear(g, 0.5, -1.0, 2.0), 2.0f);
}

TEST(SampleTrilinear, MatchesBruteForceTentSumOnRandomGrid)
{
    const GridF g = randomGrid(5, 3, 4, 3);
    std::mt19937 rng(4);
    auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
    double worst = 0.0;
    for (int s = 0; s < 2000; ++s) {
        // Beyond [0, 1] too, to cover the clamping.
        const double u = uniform(-0.2, 1.2), v = uniform(-0.2, 1.2), w = uniform(-0.2, 1.2);
        const double error = sampleTrilinear(g, u, v, w) - bruteForceSample(g, u, v, w);
        worst = std::max(worst, std::fabs(error));
    }
    // Values are in [0, 1): the two differ only in summation order and the final float
    // rounding (6e-8), so 1e-6 leaves margin but catches any wrong weight or index.
    EXPECT_LT(worst, 1e-6);
}

TEST(SampleTrilinear, EmptyGridReadsZero)
{
    EXPECT_EQ(sampleTrilinear(GridF(), 0.5, 0.5, 0.5), 0.0f);
}

TEST(Downsample2x, AveragesEachBlockAndPreservesTheMean)
{
    const GridF g = randomGrid(8, 6, 4, 5);
    const GridF h = downsample2x(g);
    ASSERT_EQ(h.nx(), 4);
    ASSERT_EQ(h.ny(), 3);
    ASSERT_EQ(h.nz(), 2);
    double block = 0.0;
    for (int k = 0; k < 8; ++k) block += g.at(2 + (k & 1), 4 + (k >> 1 & 1), 2 + (k >> 2));
    // One float rounding of a mean of values in [0, 1).
    EXPECT_NEAR(h.at(1, 2, 1), block / 8.0, 1e-7);

    double meanG = 0.0, meanH = 0.0;
    for (float v : g.values()) meanG += v;
    for (float v : h.values()) meanH += v;
    meanG /= double(g.voxelCount());
    meanH /= double(h.voxelCount());
    // Each output is its block mean rounded once to float (relative 6e-8).
    EXPECT_NEAR(meanH, meanG, 1e-7 * meanG);
}

TEST(Downsample2x, RejectsOddSizes)
{
    EXPECT_THROW(downsample2x(GridF(3, 2, 2)), std::invalid_argument);
    EXPECT_THROW(downsample2x(GridF(2, 5, 2)), std::invalid_argument);
    EXPECT_THROW(downsample2x(GridF(2, 2, 1)), std::invalid_argument);
    EXPECT_NO_THROW(downsample2x(GridF(2, 2, 2)));
}

}  // namespace
}  // namespace nebula
