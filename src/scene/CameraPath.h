#pragma once
// The camera of each frame of a scene's animation: the scripted flight ([flight], FlightPath)
// when the scene has one, otherwise the orbit of [animation] about [camera] look_at.

#include <glm/vec3.hpp>
#include <memory>
#include <optional>

#include "scene/Scene.h"

namespace nebula {

class FlightPath;

struct CameraPose {
    glm::dvec3 eye{0.0};
    glm::dvec3 lookAt{0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    glm::dvec3 forward() const;  // unit, eye -> lookAt
    glm::dvec3 trueUp() const;   // unit, orthogonal to forward, in the plane of up
};

// Everything of one frame that the camera path decides.
struct FrameView {
    CameraPose pose;
    // The view direction and up as the path computed them (unit, orthogonal): a camera file
    // exported from these plays back to the same pose bitwise, where pose.forward() re-derived
    // from lookAt - eye could differ in the last bit.
    glm::dvec3 forward{0.0, 1.0, 0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    double fovDegrees = 45.0;  // vertical
    std::optional<double>
        exposureStops;  // a flight's keyed (or played-back) exposure, replacing [render] exposure
    std::optional<double> clockMyr;        // a flight's keyed scene-clock time
    std::optional<double> overlayOpacity;  // a flight's keyed [overlay] strength, 0..1
    double timeSeconds = 0.0;              // of animation: frame / frames_per_second
};

// Set up once per scene (a flight's splines and arc lengths), then asked per frame.
class SceneCamera {
public:
    explicit SceneCamera(const Scene& scene);
    ~SceneCamera();
    SceneCamera(SceneCamera&&) noexcept;
    SceneCamera& operator=(SceneCamera&&) noexcept;

    FrameView at(int frame) const;

private:
    // Copies, so that a SceneCamera outlives (and moves apart from) the Scene it came from.
    CameraSettings _camera;
    AnimationSettings _animation;
    std::unique_ptr<FlightPath> _flight;  // null without [flight]
};

// Frame f of n without a flight: the eye orbits lookAt about the up axis by orbitDegrees * f / n.
// With one: the flight's camera at f / frames_per_second (sets the flight up on each call; use
// SceneCamera for sequences).
CameraPose cameraPoseAtFrame(const Scene& scene, int frame);

}  // namespace nebula
