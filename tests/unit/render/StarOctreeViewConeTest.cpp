// The view cone a frame's star-octree nodes are culled to (StarOctreeField.h): its half angle
// per projection against the geometry worked by hand, and the cases that must not cull.

#include <gtest/gtest.h>

#include <cmath>

#include "render/sky/StarOctreeField.h"

namespace nebula {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(StarOctreeViewCone, PerspectiveHalfDiagonalPlusSpriteAndSlack)
{
    StarOctreeFrameView view;
    view.fovYDeg = 60.0;
    view.aspect = 16.0 / 9.0;
    view.heightPx = 720;
    view.spriteRadiusPx = 12.0;
    view.forward = glm::dvec3(0.0, 1.0, 0.0);
    const StarOctreeViewCone cone = starOctreeViewCone(view);
    // tan 30 deg = 0.57735; the corner is at (0.57735 * 16/9, 0.57735): 1.17787 from the axis,
    // 49.67 deg; 12 px of a 720 px, 60 deg frame is 1 deg; and 2 deg of slack.
    const double corner =
        std::atan(std::tan(30.0 * kDeg) * std::sqrt(1.0 + (16.0 / 9.0) * (16.0 / 9.0)));
    EXPECT_NEAR(corner / kDeg, 49.67, 0.01);
    EXPECT_NEAR(cone.halfAngleRad / kDeg, corner / kDeg + 1.0 + 2.0, 1e-9);
    EXPECT_EQ(cone.direction, view.forward);
    // A stereo eye's off-axis shift widens it.
    view.ndcShiftX = 0.1;
    EXPECT_GT(starOctreeViewCone(view).halfAngleRad, cone.halfAngleRad);
}

TEST(StarOctreeViewCone, FisheyeHalfFieldAndTilt)
{
    StarOctreeFrameView view;
    view.projection = "fisheye";
    view.fisheyeFovDeg = 180.0;
    view.heightPx = 1024;
    view.spriteRadiusPx = 48.0;
    const double half = starOctreeViewCone(view).halfAngleRad / kDeg;
    EXPECT_NEAR(half, 90.0 + 48.0 * 180.0 / 1024.0 + 2.0, 1e-9);
    view.tiltDeg = -30.0;
    EXPECT_NEAR(starOctreeViewCone(view).halfAngleRad / kDeg, half + 30.0, 1e-9);
}

TEST(StarOctreeViewCone, ThreeSixtyAndOrthographicAreTheWholeSky)
{
    StarOctreeFrameView view;
    view.projection = "equirectangular";
    EXPECT_GE(starOctreeViewCone(view).halfAngleRad, M_PI);
    view.projection = "orthographic";
    EXPECT_GE(starOctreeViewCone(view).halfAngleRad, M_PI);
    // A frame as wide as the sky (a 360 deg fisheye) is the whole sky too.
    view.projection = "fisheye";
    view.fisheyeFovDeg = 360.0;
    EXPECT_GE(starOctreeViewCone(view).halfAngleRad, M_PI);
}

}  // namespace
}  // namespace nebula
