#pragma once
// Stereo pairs of a flat perspective view (issue 17): two parallel cameras, one on each side of
// the scene's camera along its right axis, with off-axis (asymmetric) frusta that meet at the
// zero-parallax plane, so that nothing is toed in and no vertical parallax arises (the
// "parallel axis asymmetric frustum" rig of Bourke, "Calculating stereo pairs", 1999).
// Pure math (no GL): SceneRenderer applies an eye's offset to the pose and its shift to the
// projection matrix (OffscreenRenderer::setCamera).
//
// Eye separation across astronomical scales: a fixed separation is useless when one flight goes
// from 400 pc to 0.01 pc, so by default it is a fraction of the distance from the camera to the
// nearest object's surface (scene/Navigation.h's nearestSurfaceDistance: a nebula's bounding
// sphere or a star), the stereographers' "1/30 rule" for the nearest object. A fixed separation
// in pc may be given instead. The zero-parallax (screen) plane lies at that same nearest
// distance by default: the nearest object sits on the screen and everything else behind it (no
// crossed disparity, nothing to strain the eyes in front of the screen), and the disparity of the
// far background is then the fraction times the focal length in pixels at every scale (1/30 of
// 1158 px: 39 px for a 1080-row image of 50 deg). A scripted flight's look-at is only a
// direction, so the look-at point could not serve; convergence_pc fixes the plane instead.
//
// Disparity: a point at eye-frame depth z (pc in front of the camera) lands in the right eye's
// image  disparity = s * f * (1/D - 1/z)  pixels to the right of where it lands in the left
// eye's (f = (H/2) / tan(fov_y/2), the focal length in pixels; s the separation, D the
// convergence distance): zero at D, s * f / D at infinity (uncrossed: behind the screen),
// negative in front of the zero-parallax plane.

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "scene/CameraPath.h"
#include "scene/Navigation.h"
#include "scene/Scene.h"

namespace nebula {

enum class StereoLayout {
    Off,
    SideBySide,  // left eye | right eye, one image twice the width
    TopBottom,   // left eye over right eye, one image twice the height
    Separate,    // two files, NAME-left_NNNN and NAME-right_NNNN
};

// [camera] stereo: "off", "side_by_side", "top_bottom", "separate".
StereoLayout stereoLayoutOf(const std::string& stereo);

// The rig of one frame, both in pc.
struct StereoRig {
    double separationPc = 0.0;   // between the two eyes
    double convergencePc = 1.0;  // from the camera to the zero-parallax plane
};

// [camera] eye_separation_pc / eye_separation_fraction and convergence_pc, applied to this view:
// the fraction is of nearestSurfaceDistance(pose.eye, targets) (stars within 1e-6 pc of the eye
// left out), and so is the convergence distance when not given.
StereoRig stereoRigOf(const CameraSettings& camera, const CameraPose& pose,
                      const std::vector<NavigationTarget>& targets);

// One eye: where it is relative to the scene's camera, and the horizontal shift of its image
// (in NDC, added to x after projection) that puts the zero-parallax plane where the scene's
// camera sees it.
struct StereoEye {
    glm::dvec3 offsetPc{0.0};  // world; along the camera's right
    double ndcShiftX = 0.0;
};
enum class EyeSide { Left = -1, Right = +1 };
StereoEye stereoEye(const StereoRig& rig, EyeSide side, const CameraPose& pose, double fovYDegrees,
                    double aspect);

// The disparity law above: x_right - x_left in pixels (positive: behind the screen) of a point
// at depth zPc for an image heightPx tall.
double stereoDisparityPx(const StereoRig& rig, double zPc, double fovYDegrees, int heightPx);

}  // namespace nebula
