#pragma once
// A scripted camera flight as plain, resolved values: what SceneLoader makes of a scene file's
// [flight] table and its [[flight.key]] entries (every position already in pc, every name already
// looked up), or of a per-frame camera CSV. FlightPath (same folder) evaluates it at any time.
// Times are seconds of animation: frame f is at f / frames_per_second.

#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

namespace nebula {

// How the camera travels from one key to the next.
enum class FlightSegmentKind {
    // Centripetal Catmull-Rom through the eyes of consecutive spline keys, the speed continuous
    // across them; orientation by squad of the keys' orientations, or kept on the look-at point
    // when both keys look at the same point.
    Spline,
    // The optimal zoom-and-pan path of van Wijk & Nuij (InfoVis 2003) from this key's view to the
    // next's, in the metric of the distance to the look-at point: constant apparent speed across
    // orders of magnitude of distance.
    FlyTo,
    // Around orbitCentre about orbitAxis by orbitDegrees, looking at the centre, at this key's
    // distance from it; the next key's eye is where the orbit ends (the loader puts it there,
    // orbitEndEye in FlightPath.h). The whole view turns rigidly, so it looks at the centre
    // throughout when this key's lookAt is the centre (the loader sets it so).
    Orbit,
};

// Easing at the ends of a segment: the speed falls smoothly to zero there. A key is at rest when
// the segment leaving it eases in or the one arriving eases out; FlightPath then brings every
// segment touching that key (of any kind) to rest there, so no segment starts with a jump.
enum class FlightEase {
    None,
    In,
    Out,
    InOut
};  // In: leaves this key from rest; Out: arrives at rest

struct FlightKey {
    double timeSeconds = 0.0;
    glm::dvec3 eye{0.0};                  // pc
    glm::dvec3 lookAt{0.0};               // pc
    glm::dvec3 up{0.0, 0.0, 1.0};         // need not be orthogonal to the view direction
    double rollDegrees = 0.0;             // about the view direction, after up; > 0 banks right
    double fovDegrees = 45.0;             // vertical; geometric in tan(fov / 2) between keys
    std::optional<double> exposureStops;  // keyed exposure; linear in stops between keyed keys
    std::optional<double> clockMyr;       // scene-clock time at this key; linear between keyed keys
    std::optional<double> overlayOpacity;  // [overlay] strength at this key, 0..1; linear between
    // The segment that leaves this key (unused on the last key).
    FlightSegmentKind segment = FlightSegmentKind::Spline;
    FlightEase ease = FlightEase::None;
    double rho = 1.42;                    // FlyTo: van Wijk & Nuij's zoom/pan trade-off
    glm::dvec3 orbitCentre{0.0};          // Orbit
    glm::dvec3 orbitAxis{0.0, 0.0, 1.0};  // Orbit: unit
    double orbitDegrees = 0.0;            // Orbit: right-handed about orbitAxis
    std::string place;                    // "file:line:col" of the key, for messages
};

// One row of a per-frame camera file (`nebula flight export`, the viewer's recordings).
struct CameraSample {
    double timeSeconds = 0.0;
    glm::dvec3 eye{0.0};                   // pc
    glm::dvec3 forward{0.0, 1.0, 0.0};     // unit
    glm::dvec3 up{0.0, 0.0, 1.0};          // unit, orthogonal to forward
    double fovDegrees = 45.0;              // vertical
    std::optional<double> exposureStops;   // the frame's exposure, when the file has the column
    std::optional<double> overlayOpacity;  // the [overlay]'s strength, 0..1, when it has that
};

struct FlightSettings {
    std::vector<FlightKey> keys;        // at least 2 when a flight is keyed; times increasing
    std::vector<CameraSample> samples;  // a played-back camera file instead of keys
    std::string cameraFile;             // [flight] camera_file as written ("" = keys)
    bool present() const { return !keys.empty() || !samples.empty(); }
};

}  // namespace nebula
