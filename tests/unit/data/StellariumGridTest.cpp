// Stellarium's geodesic grid: the zones tile the sphere, come in index order, have orthonormal
// frames at their centres, and nest; and the position scale has a closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "data/StellariumGrid.h"
#include "physics/constants.h"

namespace nebula {
namespace {

// Solid angle of the spherical triangle (Van Oosterom & Strackee 1983).
double solidAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c)
{
    const double numerator = glm::dot(a, glm::cross(b, c));
    const double denominator = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
    return 2.0 * std::atan2(numerator, denominator);
}

bool inside(const StellariumZone& z, const glm::dvec3& p)
{
    for (int e = 0; e < 3; ++e) {
        if (glm::dot(glm::cross(z.corner[e], z.corner[(e + 1) % 3]), p) < 0.0) return false;
    }
    return true;
}

std::vector<StellariumZone> zones(int level)
{
    std::vector<StellariumZone> out;
    StellariumGrid::visitZones(level, [&](std::uint64_t index, const StellariumZone& z) {
        EXPECT_EQ(index, out.size());  // increasing index order, none skipped
        out.push_back(z);
    });
    return out;
}

TEST(StellariumGrid, ZonesTileTheSphereInIndexOrder)
{
    for (int level = 0; level <= 3; ++level) {
        const std::vector<StellariumZone> all = zones(level);
        ASSERT_EQ(all.size(), StellariumGrid::zoneCount(level));
        double total = 0.0;
        for (const StellariumZone& z : all) {
            const double omega = solidAngle(z.corner[0], z.corner[1], z.corner[2]);
            EXPECT_GT(omega, 0.0);  // corners counter-clockwise seen from outside
            total += omega;
        }
        EXPECT_NEAR(total, 4.0 * kPi, 1e-12) << level;
    }
    EXPECT_EQ(StellariumGrid::zoneCount(0), 20u);
    EXPECT_EQ(StellariumGrid::zoneCount(8), 1310720u);
    int visits = 0;
    StellariumGrid::visitZones(StellariumGrid::kMaxLevel + 1,
                               [&](std::uint64_t, const StellariumZone&) { ++visits; });
    EXPECT_EQ(visits, 0);  // refused, not attempted
}

TEST(StellariumGrid, FramesAreOrthonormalAtTheCentres)
{
    for (const StellariumZone& z : zones(2)) {
        EXPECT_NEAR(glm::length(z.centre), 1.0, 1e-15);
        EXPECT_NEAR(glm::length(z.axis0), 1.0, 1e-15);
        EXPECT_NEAR(glm::length(z.axis1), 1.0, 1e-15);
        EXPECT_NEAR(glm::dot(z.centre, z.axis0), 0.0, 1e-15);
        EXPECT_NEAR(glm::dot(z.centre, z.axis1), 0.0, 1e-15);
        EXPECT_NEAR(glm::dot(z.axis0, z.axis1), 0.0, 1e-15);
        EXPECT_EQ(z.axis0.z, 0.0);  // east: along the parallel
        EXPECT_GT(z.axis1.z, 0.0);  // north
        EXPECT_TRUE(inside(z, z.centre));
    }
}

TEST(StellariumGrid, ChildrenNestInTheirParents)
{
    const std::vector<StellariumZone> parents = zones(1), children = zones(2);
    for (std::size_t i = 0; i < children.size(); ++i) {
        EXPECT_TRUE(inside(parents[i / 4], children[i].centre)) << i;
    }
    // Child 3 is the middle one: its corners are the parent's edge midpoints.
    const StellariumZone& p = parents[5];
    const StellariumZone& middle = children[4 * 5 + 3];
    EXPECT_LT(glm::length(middle.corner[0] - glm::normalize(p.corner[1] + p.corner[2])), 1e-15);
    EXPECT_LT(glm::length(middle.corner[1] - glm::normalize(p.corner[2] + p.corner[0])), 1e-15);
    EXPECT_LT(glm::length(middle.corner[2] - glm::normalize(p.corner[0] + p.corner[1])), 1e-15);
}

TEST(StellariumGrid, PositionScaleHalvesWithEachLevel)
{
    // Measured, then found to be (3 - sqrt 5) / 2^L to within a few ulp (the rounding of the
    // two computations) for every level tried: 0.76393 at level 0.
    for (int level = 0; level <= 6; ++level) {
        const double expected = (3.0 - std::sqrt(5.0)) / std::ldexp(1.0, level);
        EXPECT_NEAR(StellariumGrid::positionScale(level), expected, 4e-15 * expected) << level;
    }
}

}  // namespace
}  // namespace nebula
