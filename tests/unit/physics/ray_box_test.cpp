// Slab-method ray/box intersection: the cases the GL ray caster meets (outside, inside, miss,
// grazing, axis-parallel rays) with exact expected spans.
#include "physics/ray_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

using nebula::intersectRayBox;
using nebula::RaySpan;

namespace {

const glm::dvec3 kMin(0.0);
const glm::dvec3 kMax(1.0);
// The slab arithmetic is a subtraction and a multiplication by 1/d: a few ulps at t ~ 1.
constexpr double kEps = 1e-14;

}  // namespace

TEST(RayBox, HitFromOutsideAlongAxis)
{
    const RaySpan s = intersectRayBox({0.5, 0.5, -2.0}, {0.0, 0.0, 1.0}, kMin, kMax);
    ASSERT_TRUE(s.hit);
    EXPECT_NEAR(s.tEnter, 2.0, kEps);
    EXPECT_NEAR(s.tExit, 3.0, kEps);
}

TEST(RayBox, TIsInUnitsOfUnnormalisedDirection)
{
    // |dir| = 2, so the same geometry as above takes half the t.
    const RaySpan s = intersectRayBox({0.5, 0.5, -2.0}, {0.0, 0.0, 2.0}, kMin, kMax);
    ASSERT_TRUE(s.hit);
    EXPECT_NEAR(s.tEnter, 1.0, kEps);
    EXPECT_NEAR(s.tExit, 1.5, kEps);
}

TEST(RayBox, HitFromOutsideDiagonal)
{
    // Through opposite corners: enters at (0,0,0), leaves at (1,1,1), both at known t.
    const glm::dvec3 d = glm::dvec3(1.0) / std::sqrt(3.0);
    const RaySpan s = intersectRayBox(glm::dvec3(-1.0), d, kMin, kMax);
    ASSERT_TRUE(s.hit);
    EXPECT_NEAR(s.tEnter, std::sqrt(3.0), kEps);
    EXPECT_NEAR(s.tExit, 2.0 * std::sqrt(3.0), kEps);
}

TEST(RayBox, FromInsideEntersAtZero)
{
    const RaySpan s = intersectRayBox({0.5, 0.25, 0.3}, {0.0, 0.0, 1.0}, kMin, kMax);
    ASSERT_TRUE(s.hit);
    EXPECT_EQ(s.tEnter, 0.0);  // clamped, not negative: exact by construction
    EXPECT_NEAR(s.tExit, 0.7, kEps);
}

TEST(RayBox, Miss)
{
    const RaySpan s = intersectRayBox({2.0, 0.5, -2.0}, {0.0, 0.0, 1.0}, kMin, kMax);
    EXPECT_FALSE(s.hit);
    // Misses also offset sideways with a slanted direction.
    EXPECT_FALSE(intersectRayBox({-1.0, 3.0, 0.5}, {1.0, 0.2, 0.0}, kMin, kMax).hit);
}

TEST(RayBox, PointingAway)
{
    // Box entirely behind the origin: the t > 0 part of the line misses it.
    EXPECT_FALSE(intersectRayBox({0.5, 0.5, -2.0}, {0.0, 0.0, -1.0}, kMin, kMax).hit);
    EXPECT_FALSE(intersectRayBox({0.5, 0.5, 1.5}, {0.0, 0.0, 1.0}, kMin, kMax).hit);
}

TEST(RayBox, GrazingAlongFace)
{
    // The ray lies in the plane z = 1 (a face) with dir.z == 0: the box is closed, so this is
    // a hit spanning the face; it must not be a NaN-driven miss (0 * inf in a naive slab).
    const RaySpan top = intersectRayBox({-1.0, 0.5, 1.0}, {1.0, 0.0, 0.0}, kMin, kMax);
    ASSERT_TRUE(top.hit);
    EXPECT_NEAR(top.tEnter, 1.0, kEps);
    EXPECT_NEAR(top.tExit, 2.0, kEps);
    const RaySpan bottom = intersectRayBox({0.5, -1.0, 0.0}, {0.0, 1.0, 0.0}, kMin, kMax);
    ASSERT_TRUE(bottom.hit);
    EXPECT_NEAR(bottom.tEnter, 1.0, kEps);
    EXPECT_NEAR(bottom.tExit, 2.0, kEps);
    // dir.z == -0.0 on the z = 1 face: IEEE gives t = (0 - 1) * -inf = +inf and (1 - 1) * -inf
    // = NaN, and whether that NaN is ignored depends on min/max argument order; the GLSL
    // mirror must get this right too.
    const RaySpan negZero = intersectRayBox({-1.0, 0.5, 1.0}, {1.0, 0.0, -0.0}, kMin, kMax);
    ASSERT_TRUE(negZero.hit);
    EXPECT_NEAR(negZero.tExit, 2.0, kEps);
    // Just outside the face plane is a miss.
    EXPECT_FALSE(intersectRayBox({-1.0, 0.5, 1.0 + 1e-12}, {1.0, 0.0, 0.0}, kMin, kMax).hit);
}

TEST(RayBox, AxisParallelWithZeroComponents)
{
    // Each axis in both senses, two zero components each time.
    for (int axis = 0; axis < 3; ++axis) {
        for (double sense : {1.0, -1.0}) {
            glm::dvec3 o(0.4, 0.6, 0.7);
            glm::dvec3 d(0.0);
            d[axis] = sense;
            o[axis] = sense > 0 ? -0.5 : 1.5;
            const RaySpan s = intersectRayBox(o, d, kMin, kMax);
            ASSERT_TRUE(s.hit) << "axis " << axis << " sense " << sense;
            EXPECT_NEAR(s.tEnter, 0.5, kEps);
            EXPECT_NEAR(s.tExit, 1.5, kEps);
        }
    }
    // Signed zero must behave like zero.
    EXPECT_TRUE(intersectRayBox({0.5, 0.5, -1.0}, {-0.0, -0.0, 1.0}, kMin, kMax).hit);
}

TEST(RayBox, TouchingOnlyAnEdgeIsAMiss)
{
    // Zero-length span: nothing to integrate, and tExit > tEnter is promised for hits.
    const glm::dvec3 d = glm::normalize(glm::dvec3(1.0, -1.0, 0.0));
    EXPECT_FALSE(intersectRayBox({0.0, 2.0, 0.5}, d, {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}).hit);
}

TEST(RayBox, ZeroDirectionIsAMiss)
{
    EXPECT_FALSE(intersectRayBox({0.5, 0.5, 0.5}, glm::dvec3(0.0), kMin, kMax).hit);
}

TEST(RayBox, GeneralBox)
{
    const RaySpan s =
        intersectRayBox({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {2.0, -1.0, -1.0}, {5.0, 1.0, 1.0});
    ASSERT_TRUE(s.hit);
    EXPECT_NEAR(s.tEnter, 2.0, kEps);
    EXPECT_NEAR(s.tExit, 5.0, kEps);
}
