// The EXR camera attributes (app/ExrCamera.h) against OpenEXR's definitions, point by point: the
// eye maps to the camera origin, the view direction to +z, the image's right and up to +x and +y;
// in NDC the look-at point is the image centre (0.5, 0.5), the top edge of the field of view y = 0,
// the right edge x = 1. The matrices are applied as OpenEXR does (row vector times matrix, Imath
// layout x[i][j] = glm m[i][j]), so a transposition or sign mistake moves a point by O(1).
// Tolerance 1e-12: double arithmetic on values of order 1-100.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "app/ExrCamera.h"

namespace nebula::test {
namespace {

// p (row vector, w = 1) * M as Imath multiplies, with M in Imath's layout x[i][j] = m[i][j].
glm::dvec4 rowTimes(const glm::dvec3& p, const glm::dmat4& m)
{
    glm::dvec4 out(0.0);
    const double v[4] = {p.x, p.y, p.z, 1.0};
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) out[j] += v[i] * m[i][j];
    return out;
}

glm::dvec2 toNdc(const glm::dvec3& p, const glm::dmat4& m)
{
    const glm::dvec4 h = rowTimes(p, m);
    return {h.x / h.w, h.y / h.w};
}

const CameraPose kPose{glm::dvec3(10.0, -40.0, 5.0), glm::dvec3(12.0, 0.0, 3.0),
                       glm::dvec3(0.0, 0.0, 1.0)};
constexpr double kTolerance = 1e-12;

TEST(ExrCamera, WorldToCameraIsLeftHandedWithZAlongTheView)
{
    const glm::dmat4 m = exrWorldToCamera(kPose);
    const glm::dvec4 eye = rowTimes(kPose.eye, m);
    EXPECT_NEAR(glm::length(glm::dvec3(eye)), 0.0, kTolerance);
    const double distance = glm::length(kPose.lookAt - kPose.eye);
    const glm::dvec4 ahead = rowTimes(kPose.lookAt, m);
    EXPECT_NEAR(ahead.x, 0.0, kTolerance);
    EXPECT_NEAR(ahead.y, 0.0, kTolerance);
    EXPECT_NEAR(ahead.z, distance, kTolerance * distance);
    const glm::dvec3 right = glm::normalize(glm::cross(kPose.forward(), kPose.trueUp()));
    EXPECT_NEAR(rowTimes(kPose.eye + right, m).x, 1.0, kTolerance);
    EXPECT_NEAR(rowTimes(kPose.eye + kPose.trueUp(), m).y, 1.0, kTolerance);
}

TEST(ExrCamera, WorldToNdcPutsTheViewCentreAtHalfAndTheTopEdgeAtZero)
{
    const double fov = 40.0, aspect = 1.5;
    const glm::dmat4 m = exrWorldToNdc(kPose, fov, aspect, 0.0);
    const glm::dvec2 centre = toNdc(kPose.lookAt, m);
    EXPECT_NEAR(centre.x, 0.5, kTolerance);
    EXPECT_NEAR(centre.y, 0.5, kTolerance);
    const double t = std::tan(glm::radians(fov) / 2.0);
    const glm::dvec3 f = kPose.forward(), up = kPose.trueUp();
    const glm::dvec3 right = glm::normalize(glm::cross(f, up));
    const glm::dvec2 top = toNdc(kPose.eye + 7.0 * (f + t * up), m);  // y down: the top is 0
    EXPECT_NEAR(top.x, 0.5, kTolerance);
    EXPECT_NEAR(top.y, 0.0, kTolerance);
    const glm::dvec2 rightEdge = toNdc(kPose.eye + 3.0 * (f + t * aspect * right), m);
    EXPECT_NEAR(rightEdge.x, 1.0, kTolerance);
    EXPECT_NEAR(rightEdge.y, 0.5, kTolerance);
}

TEST(ExrCamera, OrthographicNdcIsTheViewRectangle)
{
    const double height = 4.0, aspect = 2.0;
    const glm::dmat4 m = exrWorldToNdc(kPose, 45.0, aspect, height);
    const glm::dvec3 f = kPose.forward(), up = kPose.trueUp();
    const glm::dvec3 right = glm::normalize(glm::cross(f, up));
    const glm::dvec2 corner =
        toNdc(kPose.eye + 50.0 * f - 0.5 * height * up - 0.5 * height * aspect * right, m);
    EXPECT_NEAR(corner.x, 0.0, kTolerance);  // bottom-left of the view: x 0, y 1 (y down)
    EXPECT_NEAR(corner.y, 1.0, kTolerance);
}

}  // namespace
}  // namespace nebula::test
