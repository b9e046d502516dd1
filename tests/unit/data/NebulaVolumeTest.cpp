// The mip pyramid of a NebulaVolume and the choice of level by resolution.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "data/NebulaVolume.h"

namespace nebula {
namespace {

GridF randomGrid(int n, uint32_t seed)
{
    std::mt19937 rng(seed);  // raw output only: the same on every standard library
    GridF g(n, n, n);
    for (float& v : g.values()) v = float(rng() >> 8) / float(1u << 24);
    return g;
}

NebulaVolume randomVolume(int n)
{
    NebulaVolume volume;
    volume.levels.push_back({randomGrid(n, 1), randomGrid(n, 2), GridF(), {}});
    return volume;
}

double mean(const GridF& g)
{
    double sum = 0.0;
    for (float v : g.values()) sum += v;
    return sum / double(g.voxelCount());
}

TEST(MipPyramid, HalvesDownToMinResolutionAndPreservesMeans)
{
    NebulaVolume volume = randomVolume(128);
    buildMipPyramid(volume);
    ASSERT_EQ(volume.levels.size(), 4u);
    const int expected[4] = {128, 64, 32, 16};
    for (size_t i = 0; i < 4; ++i) {
        const VolumeLevel& level = volume.levels[i];
        EXPECT_EQ(level.resolution(), expected[i]);
        EXPECT_EQ(level.density.ny(), expected[i]);
        EXPECT_EQ(level.emission.nz(), expected[i]);
        // Every level's mean is its parent's, up to one float rounding per voxel and level
        // (relative 6e-8 each, three levels deep): 1e-6 relative.
        EXPECT_NEAR(mean(level.density), mean(volume.levels[0].density), 1e-6) << i;
        EXPECT_NEAR(mean(level.emission), mean(volume.levels[0].emission), 1e-6) << i;
    }
    // The coarse levels are the box filter of the finer ones, not copies or zeros.
    EXPECT_EQ(volume.levels[1].density.values(), downsample2x(volume.levels[0].density).values());
}

TEST(MipPyramid, HonoursMinResolutionAndIsRebuiltNotAppended)
{
    NebulaVolume volume = randomVolume(32);
    buildMipPyramid(volume, 8);
    EXPECT_EQ(volume.levels.size(), 3u);  // 32, 16, 8
    buildMipPyramid(volume, 8);
    EXPECT_EQ(volume.levels.size(), 3u);
    buildMipPyramid(volume, 1);
    ASSERT_EQ(volume.levels.size(), 6u);  // 32 .. 1
    EXPECT_EQ(volume.levels.back().resolution(), 1);
    buildMipPyramid(volume, 64);
    EXPECT_EQ(volume.levels.size(), 1u);  // finer than the finest: the finest alone
}

TEST(MipPyramid, StopsAtAnOddSizeInsteadOfThrowing)
{
    NebulaVolume volume = randomVolume(24);
    buildMipPyramid(volume, 1);
    ASSERT_EQ(volume.levels.size(), 4u);  // 24, 12, 6, 3: 3 cannot be halved
    EXPECT_EQ(volume.levels.back().resolution(), 3);
}

TEST(MipPyramid, RejectsMissingFinestLevelAndBadMinimum)
{
    NebulaVolume empty;
    EXPECT_THROW(buildMipPyramid(empty), std::invalid_argument);
    NebulaVolume volume = randomVolume(16);
    EXPECT_THROW(buildMipPyramid(volume, 0), std::invalid_argument);
}

TEST(LevelAtMost, PicksTheFinestLevelThatFitsElseTheCoarsest)
{
    NebulaVolume volume = randomVolume(128);
    buildMipPyramid(volume);
    EXPECT_EQ(volume.levelAtMost(1000).resolution(), 128);
    EXPECT_EQ(volume.levelAtMost(128).resolution(), 128);
    EXPECT_EQ(volume.levelAtMost(127).resolution(), 64);
    EXPECT_EQ(volume.levelAtMost(64).resolution(), 64);
    EXPECT_EQ(volume.levelAtMost(40).resolution(), 32);
    EXPECT_EQ(volume.levelAtMost(16).resolution(), 16);
    EXPECT_EQ(volume.levelAtMost(5).resolution(), 16);
    EXPECT_EQ(volume.levelAtMost(0).resolution(), 16);
    EXPECT_EQ(&volume.finest(), &volume.levels.front());
}

TEST(LevelAtMost, ThrowsOnAVolumeWithoutLevels)
{
    EXPECT_THROW(NebulaVolume().levelAtMost(64), std::logic_error);
}

}  // namespace
}  // namespace nebula
