// occupiedRadius must be conservative (the ray caster skips what lies outside it and must not
// lose a single non-zero sample) and tight enough to be worth having.

#include <gtest/gtest.h>

#include <cmath>

#include "data/NebulaGenerator.h"
#include "data/VolumeBounds.h"

namespace nebula {
namespace {

VolumeLevel emptyLevel(int n)
{
    return VolumeLevel{GridF(n, n, n, 0.0f), GridF(n, n, n, 0.0f), GridF(), {}};
}

TEST(OccupiedRadius, AllZeroVolumeHasRadiusZero) { EXPECT_EQ(occupiedRadius(emptyLevel(16)), 0.0); }

TEST(OccupiedRadius, SingleVoxelIsItsDistancePlusTheTrilinearFootprint)
{
    VolumeLevel level = emptyLevel(16);
    level.emission.at(15, 8, 8) = 1.0f;  // centre at (15.5/16, 8.5/16, 8.5/16)
    const double expected =
        std::sqrt(std::pow(15.5 / 16 - 0.5, 2) + 2 * std::pow(8.5 / 16 - 0.5, 2)) +
        std::sqrt(3.0) / 16;
    EXPECT_NEAR(occupiedRadius(level), expected, 1e-12);  // closed form, double rounding only
}

// Brute force: sample the generated nebula at many points just outside the radius; every sample
// must be exactly zero (not small: exactly, or skipping would change the image).
TEST(OccupiedRadius, EverySampleOutsideIsExactlyZero)
{
    GeneratorParams params;
    params.resolution = 32;
    const NebulaVolume volume = generateNebula(params);
    const VolumeLevel& level = volume.finest();
    const double radius = occupiedRadius(level);
    ASSERT_GT(radius, 0.1);
    int outsideSamples = 0;
    for (int i = 0; i < 200000; ++i) {
        // A deterministic low-discrepancy walk over the cube (golden-ratio offsets).
        const double u = std::fmod(0.5 + i * 0.6180339887, 1.0);
        const double v = std::fmod(0.5 + i * 0.7548776662, 1.0);
        const double w = std::fmod(0.5 + i * 0.5698402910, 1.0);
        const double r =
            std::sqrt((u - 0.5) * (u - 0.5) + (v - 0.5) * (v - 0.5) + (w - 0.5) * (w - 0.5));
        if (r <= radius) continue;
        ++outsideSamples;
        ASSERT_EQ(sampleTrilinear(level.density, u, v, w), 0.0f) << u << " " << v << " " << w;
        ASSERT_EQ(sampleTrilinear(level.emission, u, v, w), 0.0f) << u << " " << v << " " << w;
    }
    // Only meaningful if the radius leaves something outside (the cube's corners at least).
    if (radius < std::sqrt(3.0) / 2) {
        EXPECT_GT(outsideSamples, 0);
    }
}

}  // namespace
}  // namespace nebula
