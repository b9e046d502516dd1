// Stereo pairs of the flat view (scene/Stereo.h): the parallel-axis asymmetric-frustum rig
// against a brute-force projection of points through each eye's camera, the disparity law, the
// separation as a fraction of the distance to the nearest object, and the [camera] keys.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "scene/Projection.h"
#include "scene/SceneLoader.h"
#include "scene/Stereo.h"

namespace nebula {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// NDC x of world point p seen from `pose` with a perspective of vertical fovY and aspect,
// shifted by ndcShiftX: the camera model OffscreenRenderer::setCamera builds, in double.
double ndcX(const CameraPose& pose, const glm::dvec3& p, double fovY, double aspect,
            double ndcShiftX)
{
    const glm::dvec3 f = pose.forward();
    const glm::dvec3 r = glm::normalize(glm::cross(f, pose.trueUp()));
    const glm::dvec3 d = p - pose.eye;
    return glm::dot(d, r) / (glm::dot(d, f) * aspect * std::tan(0.5 * fovY * kDeg)) + ndcShiftX;
}
double ndcY(const CameraPose& pose, const glm::dvec3& p, double fovY)
{
    const glm::dvec3 d = p - pose.eye;
    return glm::dot(d, pose.trueUp()) / (glm::dot(d, pose.forward()) * std::tan(0.5 * fovY * kDeg));
}

CameraPose eyePose(const CameraPose& centre, const StereoEye& eye)
{
    CameraPose pose = centre;
    pose.eye += eye.offsetPc;
    pose.lookAt += eye.offsetPc;
    return pose;
}

// A camera looking along an arbitrary (not axis-aligned) direction, so no sign can hide in a
// coincidence of axes.
CameraPose obliqueCamera()
{
    CameraPose pose;
    pose.eye = {3.0, -40.0, 2.0};
    pose.lookAt = {-1.0, 2.0, 5.0};
    pose.up = {0.2, 0.1, 1.0};
    return pose;
}

TEST(Stereo, EyesSitOnTheCameraRightAxisAndAgreeAtTheConvergencePlane)
{
    const CameraPose centre = obliqueCamera();
    const StereoRig rig{0.8, glm::length(centre.lookAt - centre.eye)};
    const double fov = 40.0, aspect = 16.0 / 9.0;
    const StereoEye left = stereoEye(rig, EyeSide::Left, centre, fov, aspect);
    const StereoEye right = stereoEye(rig, EyeSide::Right, centre, fov, aspect);
    const glm::dvec3 r = glm::normalize(glm::cross(centre.forward(), centre.trueUp()));
    EXPECT_NEAR(glm::length(right.offsetPc - left.offsetPc), 0.8, 1e-12);
    EXPECT_NEAR(glm::dot(right.offsetPc, r), 0.4, 1e-12);  // the right eye is to the right
    EXPECT_NEAR(glm::dot(left.offsetPc, r), -0.4, 1e-12);
    EXPECT_NEAR(glm::dot(left.offsetPc, centre.forward()), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(left.offsetPc, centre.trueUp()), 0.0, 1e-12);

    // Points on the zero-parallax plane land where the scene's camera sees them, in both eyes;
    // no eye sees any vertical parallax anywhere.
    const glm::dvec3 u = centre.trueUp(), f = centre.forward();
    for (const glm::dvec2 offset :
         {glm::dvec2(0.0, 0.0), glm::dvec2(5.0, -3.0), glm::dvec2(-7.0, 4.0)}) {
        const glm::dvec3 p = centre.eye + rig.convergencePc * f + offset.x * r + offset.y * u;
        const double x = ndcX(centre, p, fov, aspect, 0.0);
        EXPECT_NEAR(ndcX(eyePose(centre, left), p, fov, aspect, left.ndcShiftX), x, 1e-12);
        EXPECT_NEAR(ndcX(eyePose(centre, right), p, fov, aspect, right.ndcShiftX), x, 1e-12);
        for (const double depth : {0.3, 1.0, 7.0}) {
            const glm::dvec3 q = centre.eye + depth * (p - centre.eye);
            EXPECT_NEAR(ndcY(eyePose(centre, left), q, fov), ndcY(eyePose(centre, right), q, fov),
                        1e-12);
        }
    }
}

TEST(Stereo, DisparityFollowsTheLawAndIsUncrossedBehindTheScreen)
{
    const CameraPose centre = obliqueCamera();
    const StereoRig rig{0.05, 20.0};
    const double fov = 50.0, aspect = 2.0;
    const int height = 300, width = 600;
    const StereoEye left = stereoEye(rig, EyeSide::Left, centre, fov, aspect);
    const StereoEye right = stereoEye(rig, EyeSide::Right, centre, fov, aspect);
    const glm::dvec3 r = glm::normalize(glm::cross(centre.forward(), centre.trueUp()));
    for (const double z : {2.0, 10.0, 20.0, 80.0, 1e6}) {
        const glm::dvec3 p = centre.eye + z * centre.forward() + 0.1 * z * r;
        const double xl = ndcX(eyePose(centre, left), p, fov, aspect, left.ndcShiftX);
        const double xr = ndcX(eyePose(centre, right), p, fov, aspect, right.ndcShiftX);
        const double disparityPx = 0.5 * width * (xr - xl);
        EXPECT_NEAR(disparityPx, stereoDisparityPx(rig, z, fov, height), 1e-9) << "z " << z;
    }
    EXPECT_GT(stereoDisparityPx(rig, 1e6, fov, height), 0.0);  // behind the screen
    EXPECT_LT(stereoDisparityPx(rig, 5.0, fov, height), 0.0);  // in front of it
    EXPECT_NEAR(stereoDisparityPx(rig, 20.0, fov, height), 0.0, 1e-12);
}

TEST(Stereo, SeparationIsAFractionOfTheDistanceToTheNearestObjectUnlessFixed)
{
    CameraSettings camera;
    camera.eyeSeparationFraction = 0.05;
    std::vector<NavigationTarget> targets(2);
    targets[0].centre = {0.0, 400.0, 0.0};
    targets[0].radiusPc = 10.0;
    targets[1].centre = {0.0, 0.0, 0.02};  // a star 0.02 pc from the second eye below
    targets[1].nebula = false;
    CameraPose far;
    far.eye = {0.0, 0.0, 100.0};
    far.lookAt = {0.0, 400.0, 0.0};
    CameraPose near;
    near.eye = {0.0, 0.0, 0.0};
    near.lookAt = {0.0, 1.0, 0.0};
    const double farDistance = nearestSurfaceDistance(far.eye, targets);
    EXPECT_NEAR(stereoRigOf(camera, far, targets).separationPc, 0.05 * farDistance, 1e-12);
    EXPECT_NEAR(stereoRigOf(camera, near, targets).separationPc, 0.05 * 0.02, 1e-12);
    // The nearest object on the zero-parallax plane.
    EXPECT_NEAR(stereoRigOf(camera, far, targets).convergencePc, farDistance, 1e-12);
    EXPECT_NEAR(stereoRigOf(camera, near, targets).convergencePc, 0.02, 1e-12);
    // A camera at a star (a flight starting at the Sun) measures from the next object out.
    CameraPose atStar = near;
    atStar.eye = targets[1].centre;
    EXPECT_NEAR(stereoRigOf(camera, atStar, targets).separationPc,
                0.05 * nearestSurfaceDistance(atStar.eye, {targets[0]}), 1e-12);
    camera.eyeSeparationPc = 0.3;
    camera.convergencePc = 12.0;
    EXPECT_EQ(stereoRigOf(camera, near, targets).separationPc, 0.3);
    EXPECT_EQ(stereoRigOf(camera, near, targets).convergencePc, 12.0);
}

TEST(Stereo, CameraKeysAreReadAndRefusedWithTheirLocation)
{
    const SceneLoadResult good = loadSceneString(
        "[camera]\nstereo = \"top_bottom\"\neye_separation_fraction = 0.02\nconvergence_pc = 7.5\n",
        "stereo.toml");
    ASSERT_TRUE(good.errors.empty()) << good.errors[0].format();
    EXPECT_EQ(stereoLayoutOf(good.scene.camera.stereo), StereoLayout::TopBottom);
    EXPECT_EQ(good.scene.camera.eyeSeparationFraction, 0.02);
    EXPECT_EQ(good.scene.camera.convergencePc, 7.5);
    EXPECT_FALSE(good.scene.camera.eyeSeparationPc);

    struct Case {
        const char* body;
        const char* message;
    };
    const Case cases[] = {
        {"stereo = \"anaglyph\"\n", "stereo.toml:2:10: camera.stereo"},
        {"stereo = \"side_by_side\"\nprojection = \"fisheye\"\n",
         "expected projection = \"perspective\" or"},
        {"eye_separation_pc = 0\n", "camera.eye_separation_pc"},
        {"eye_separation_fraction = 2\n", "camera.eye_separation_fraction"},
        {"convergence_pc = -1\n", "camera.convergence_pc"},
    };
    for (const Case& c : cases) {
        const SceneLoadResult r =
            loadSceneString(std::string("[camera]\n") + c.body, "stereo.toml");
        ASSERT_FALSE(r.errors.empty()) << c.body;
        EXPECT_NE(r.errors[0].format().find(c.message), std::string::npos)
            << c.body << " -> " << r.errors[0].format();
    }
}

TEST(Stereo, OdsColumnsSendTheirTangentRayThroughThePoint)
{
    // Brute force against pixelOfEyePoint: the ray of the pixel it returns (origin
    // eyeRayOriginOfPixel, direction eyeDirectionOfPixel) passes through the point.
    const int w = 1024, h = 512;
    for (const double offset : {0.05, -0.05, 0.7, -0.7}) {
        ImmersiveProjection p;
        p.kind = ProjectionKind::Equirectangular;
        p.odsEyeOffsetPc = offset;
        for (const glm::dvec3 point :
             {glm::dvec3(0.3, 0.1, -2.0), glm::dvec3(-3.0, -1.0, 0.5), glm::dvec3(1.5, 2.0, 1.5),
              glm::dvec3(0.01, 0.4, 0.9), glm::dvec3(-0.2, 0.0, 5.0)}) {
            const std::optional<glm::dvec2> pixel = pixelOfEyePoint(p, point, w, h);
            ASSERT_TRUE(pixel);
            const glm::dvec3 origin = eyeRayOriginOfPixel(p, *pixel, w);
            const glm::dvec3 dir = *eyeDirectionOfPixel(p, *pixel, w, h);
            const glm::dvec3 toPoint = point - origin;
            const double miss = glm::length(toPoint - glm::dot(toPoint, dir) * dir);
            EXPECT_LT(miss, 1e-12 * glm::length(point)) << "offset " << offset;
            EXPECT_GT(glm::dot(toPoint, dir), 0.0);  // in front of the eye, not behind it
            EXPECT_NEAR(glm::length(origin), std::abs(offset), 1e-15);
        }
        // Inside the blind cylinder: not seen.
        EXPECT_FALSE(pixelOfEyePoint(p, glm::dvec3(0.5 * offset, 3.0, 0.0), w, h));
    }
    // Far away both eyes agree with the mono panorama; near, the right eye sees a point ahead
    // further left (smaller longitude), by asin(r / rho) each.
    ImmersiveProjection left, right, mono;
    left.kind = right.kind = mono.kind = ProjectionKind::Equirectangular;
    left.odsEyeOffsetPc = -0.1;
    right.odsEyeOffsetPc = 0.1;
    const glm::dvec3 far(1e5, 0.0, -1e6), near(0.0, 0.0, -2.0);
    EXPECT_NEAR(pixelOfEyePoint(left, far, w, h)->x, pixelOfEyePoint(mono, far, w, h)->x, 1e-4);
    EXPECT_NEAR(pixelOfEyePoint(right, far, w, h)->x, pixelOfEyePoint(mono, far, w, h)->x, 1e-4);
    const double shift = std::asin(0.1 / 2.0) / (2.0 * 3.14159265358979323846) * w;
    EXPECT_NEAR(pixelOfEyePoint(right, near, w, h)->x, 0.5 * w - shift, 1e-9);
    EXPECT_NEAR(pixelOfEyePoint(left, near, w, h)->x, 0.5 * w + shift, 1e-9);
    // What the caster shades grows by the offset.
    const auto bounds = windowBoundsOfSphere(right, glm::dvec3(0.0, 0.0, -10.0), 1.0, w, h);
    const auto monoBounds = windowBoundsOfSphere(mono, glm::dvec3(0.0, 0.0, -10.0), 1.0, w, h);
    ASSERT_TRUE(bounds && monoBounds);
    EXPECT_GT(bounds->x1 - bounds->x0, monoBounds->x1 - monoBounds->x0);
}

}  // namespace
}  // namespace nebula
