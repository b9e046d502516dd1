#include "scene/CameraPath.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/FlightPath.h"

namespace nebula {

glm::dvec3 CameraPose::forward() const { return glm::normalize(lookAt - eye); }

glm::dvec3 CameraPose::trueUp() const
{
    const glm::dvec3 f = forward();
    return glm::normalize(glm::cross(glm::cross(f, up), f));
}

namespace {

CameraPose orbitPoseAtFrame(const CameraSettings& camera, const AnimationSettings& animation,
                            int frame)
{
    CameraPose pose{camera.position, camera.lookAt, camera.up};
    const int frames = animation.frames > 0 ? animation.frames : 1;
    const double angle = glm::radians(animation.orbitDegrees) * frame / frames;
    if (angle != 0.0) {
        const glm::dmat4 rotation = glm::rotate(glm::dmat4(1.0), angle, glm::normalize(camera.up));
        pose.eye =
            camera.lookAt + glm::dvec3(rotation * glm::dvec4(camera.position - camera.lookAt, 0.0));
    }
    return pose;
}

}  // namespace

SceneCamera::SceneCamera(const Scene& scene)
    : _camera(scene.camera),
      _animation(scene.animation),
      _flight(scene.flight.present() ? std::make_unique<FlightPath>(scene.flight) : nullptr)
{
}

SceneCamera::~SceneCamera() = default;
SceneCamera::SceneCamera(SceneCamera&&) noexcept = default;
SceneCamera& SceneCamera::operator=(SceneCamera&&) noexcept = default;

FrameView SceneCamera::at(int frame) const
{
    FrameView view;
    view.timeSeconds = frame / _animation.framesPerSecond;
    if (!_flight) {
        view.pose = orbitPoseAtFrame(_camera, _animation, frame);
        view.forward = view.pose.forward();
        view.up = view.pose.trueUp();
        view.fovDegrees = _camera.fovDegrees;
        return view;
    }
    const FlightPose pose = _flight->at(view.timeSeconds);
    // The look-at point 1 pc ahead: only its direction matters to the renderer; eye + forward -
    // eye keeps the direction to ~1e-16 |eye| / 1 pc radians (4e-14 at 400 pc from the Sun).
    view.pose = CameraPose{pose.eye, pose.eye + pose.forward, pose.up};
    view.forward = pose.forward;
    view.up = pose.up;
    view.fovDegrees = pose.fovDegrees;
    view.exposureStops = pose.exposureStops;
    view.clockMyr = pose.clockMyr;
    view.overlayOpacity = pose.overlayOpacity;
    return view;
}

CameraPose cameraPoseAtFrame(const Scene& scene, int frame)
{
    if (!scene.flight.present()) return orbitPoseAtFrame(scene.camera, scene.animation, frame);
    return SceneCamera(scene).at(frame).pose;
}

}  // namespace nebula
