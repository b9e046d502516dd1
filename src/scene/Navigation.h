#pragma once
// The interactive viewer's camera (`nebula view`): fly, orbit and go-to at astronomical scales,
// as pure math (no OSG, no GL) so it is unit-tested without a window. The window (app/ViewCommand)
// turns key and mouse events into NavigationInput and asks pose() each frame.
//
// Speed law (fly): speed = distance to the nearest surface / kSecondsToSurface (pc/s), the
// distance being that from the eye to the nearest nebula's bounding sphere or star
// (nearestSurfaceDistance), clamped to [kMinDistancePc, kMaxDistancePc]. Every frame moves the
// eye by at most dt / kSecondsToSurface of the distance left, so the approach to a surface is
// exponential: 400 pc and 0.01 pc each take a few seconds, and nothing is overshot.
//
// Go-to: a two-key FlightPath (scene/FlightPath.h) whose one segment is a FlyTo, i.e. van Wijk &
// Nuij's zoom-and-pan path (scene/ZoomPanPath.h), from the current view (looking at the point
// nearestSurfaceDistance ahead) to a view of the target from goToDistance(radius), along the
// line from the current eye to the target. Its duration grows with the path's length in the
// zoom-pan metric (goToSeconds), so a long trip is not rushed and a short one not dragged.
//
// Orbit: the eye turns about the selected object's centre (yaw about the camera's up, pitch
// about its right axis) and zooms geometrically (its distance times e^(zoom * dt)), so orbiting
// a 0.01 pc disc and a 20 pc cloud feel the same.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/CameraPath.h"
#include "scene/FlightPath.h"
#include "scene/Scene.h"

namespace nebula {

// Something the camera can fly to or near: a nebula (its bounding sphere) or a star (radius 0).
struct NavigationTarget {
    std::string name;     // the scene's name, else the catalogue id
    std::string catalog;  // catalogue id, "" = none
    glm::dvec3 centre{0.0};
    double radiusPc = 0.0;
    bool nebula = true;
};

// The scene's nebulae (bounding sphere of the cube), their stars, the [[star]] entries, the
// [stars] catalogue's stars as drawn (to mag_limit, with a parallax) and the Sun, in that order.
std::vector<NavigationTarget> navigationTargets(const Scene& scene);

// Distance from eye to the nearest target's surface (its sphere; 0 radius for a star), at least
// a tenth of a nebula's radius (inside it too),
// so flying inside a nebula stays controllable. Clamped to [kMinDistancePc, kMaxDistancePc];
// kMaxDistancePc with no targets. Stars closer than ignoreStarsWithinPc are left out (a camera
// placed at the Sun is not 0 pc from the nearest object for a stereo rig).
double nearestSurfaceDistance(const glm::dvec3& eye, const std::vector<NavigationTarget>& targets,
                              double ignoreStarsWithinPc = 0.0);

// Fly speed (pc/s) at that distance.
double flySpeed(double surfaceDistancePc);

// How far from a target of this radius a go-to stops: the sphere fills about 60% of the height
// of a view of fovDegrees.
double goToDistance(double radiusPc, double fovDegrees);
// Seconds a go-to of zoom-pan length S (ZoomPanPath::length) takes.
double goToSeconds(double zoomPanLength);

// Case-insensitive: the exact name or catalogue id first, else the first target whose name or
// id starts with `text`; -1 when none.
int findTarget(const std::vector<NavigationTarget>& targets, const std::string& text);
// The longest common extension of `text` among the names and ids it begins (Tab completion).
std::string completeTargetName(const std::vector<NavigationTarget>& targets,
                               const std::string& text);

// The target under a point of the view (click to go to): ndc in [-1, 1] (x right, y up) of a
// perspective view of vertical fovDegrees and this aspect (width / height). The first sphere the
// ray through it enters, or a star within pickDegrees of it; spheres around the eye are skipped
// (the nebula one is inside is not what one clicks). -1 when none.
int pickTarget(const std::vector<NavigationTarget>& targets, const CameraPose& pose,
               double fovDegrees, double aspect, double ndcX, double ndcY,
               double pickDegrees = 0.5);
// Where a point appears in that view (ndc); nullopt behind the camera.
std::optional<glm::dvec2> projectToView(const glm::dvec3& point, const CameraPose& pose,
                                        double fovDegrees, double aspect);

// One frame's input: axes in [-1, 1] (held keys), angles in degrees (mouse motion this frame).
struct NavigationInput {
    double forward = 0.0;     // W/S, up/down arrows
    double right = 0.0;       // D/A, right/left arrows
    double up = 0.0;          // R/F (page up/down)
    double roll = 0.0;        // E/Q: degrees per second * kRollDegreesPerSecond
    double yawDegrees = 0.0;  // mouse look (fly) or turn about the centre (orbit); > 0 turns right
    double pitchDegrees = 0.0;  // > 0 looks up
};

enum class NavigationMode { Fly, Orbit, GoTo };

class Navigator {
public:
    static constexpr double kSecondsToSurface = 1.0;
    static constexpr double kMinDistancePc = 1e-7;  // ~ 4 solar radii
    static constexpr double kMaxDistancePc = 1e5;
    static constexpr double kRollDegreesPerSecond = 60.0;
    static constexpr double kOrbitZoomPerSecond = 1.0;  // e-folds of distance per second

    Navigator(const CameraPose& start, double fovDegrees, std::vector<NavigationTarget> targets);
    ~Navigator();

    // Advances dt seconds of wall time. Fly: moves by the speed law; Orbit: turns about the
    // centre, forward/back zooms; GoTo: follows the flight (input ignored) and goes back to Fly
    // (or Orbit of the target, when it was asked so) when it ends.
    void update(double dt, const NavigationInput& input);

    // Flies to target `index` along the FlyTo path; then orbits it when orbitAfter.
    void goTo(size_t index, bool orbitAfter = true);
    // The nebula after the selected one (the first one when none), cyclically; -1 when none.
    int nextNebula() const;
    void orbit(size_t index);  // orbit target `index` from where the camera is
    void fly();                // back to flying from where the camera is
    // Flying from this camera (a benchmark's played-back path): any go-to is dropped.
    void place(const CameraSample& camera);

    NavigationMode mode() const { return _mode; }
    CameraPose pose() const;
    const glm::dvec3& eye() const { return _eye; }
    const glm::dvec3& forward() const { return _forward; }
    const glm::dvec3& up() const { return _up; }
    double fovDegrees() const { return _fov; }
    int selected() const { return _selected; }
    const std::vector<NavigationTarget>& targets() const { return _targets; }
    // The flight of the go-to in progress (null otherwise) and its duration.
    const FlightPath* goToFlight() const { return _flight.get(); }
    double goToDuration() const { return _flightSeconds; }
    // Distance to the nearest surface at the eye (what sets the speed), pc.
    double surfaceDistance() const { return nearestSurfaceDistance(_eye, _targets); }
    // The camera of this frame as a camera-file row (CameraPathFile.h) at `timeSeconds`.
    CameraSample sample(double timeSeconds) const;

private:
    void turn(double yawDegrees, double pitchDegrees, double rollDegrees);
    void orthonormalise();

    glm::dvec3 _eye, _forward, _up;
    double _fov;
    std::vector<NavigationTarget> _targets;
    NavigationMode _mode = NavigationMode::Fly;
    int _selected = -1;
    std::unique_ptr<FlightPath> _flight;
    double _flightTime = 0.0, _flightSeconds = 0.0;
    bool _orbitAfter = false;
};

}  // namespace nebula
