#include "scene/Stereo.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

namespace nebula {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

StereoLayout stereoLayoutOf(const std::string& stereo)
{
    if (stereo == "off") return StereoLayout::Off;
    if (stereo == "side_by_side") return StereoLayout::SideBySide;
    if (stereo == "top_bottom") return StereoLayout::TopBottom;
    if (stereo == "separate") return StereoLayout::Separate;
    throw std::invalid_argument("unknown stereo layout \"" + stereo + "\"");
}

StereoRig stereoRigOf(const CameraSettings& camera, const CameraPose& pose,
                      const std::vector<NavigationTarget>& targets)
{
    // A star the camera sits at (a flight that starts at the Sun) is the observer's own.
    constexpr double kOwnStarPc = 1e-6;
    const bool needNearest = !camera.eyeSeparationPc || !camera.convergencePc;
    const double nearest =
        needNearest ? nearestSurfaceDistance(pose.eye, targets, kOwnStarPc) : 0.0;
    StereoRig rig;
    rig.separationPc =
        camera.eyeSeparationPc ? *camera.eyeSeparationPc : camera.eyeSeparationFraction * nearest;
    rig.convergencePc = camera.convergencePc ? *camera.convergencePc : nearest;
    return rig;
}

StereoEye stereoEye(const StereoRig& rig, EyeSide side, const CameraPose& pose, double fovYDegrees,
                    double aspect)
{
    const double sign = double(static_cast<int>(side));
    const glm::dvec3 right = glm::normalize(glm::cross(pose.forward(), pose.trueUp()));
    StereoEye eye;
    eye.offsetPc = sign * 0.5 * rig.separationPc * right;
    // A point on the axis at the convergence distance is s/2 to the other side of this eye:
    // at NDC x = -sign * (s/2) / (D tan(fov_x / 2)); shifting by the opposite brings it to 0.
    const double tanHalfX = aspect * std::tan(0.5 * fovYDegrees * kDeg);
    eye.ndcShiftX = sign * 0.5 * rig.separationPc / (rig.convergencePc * tanHalfX);
    return eye;
}

double stereoDisparityPx(const StereoRig& rig, double zPc, double fovYDegrees, int heightPx)
{
    const double focalPx = 0.5 * heightPx / std::tan(0.5 * fovYDegrees * kDeg);
    return rig.separationPc * focalPx * (1.0 / rig.convergencePc - 1.0 / zPc);
}

}  // namespace nebula
