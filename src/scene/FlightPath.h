#pragma once
// A scripted camera flight (Flight.h) evaluated at any time: where the camera is, where it looks,
// its field of view and its keyed exposure and clock. One implementation for `nebula render`
// sequences, the viewer's playback and its go-to. Pure math in double precision throughout, so a
// flight 10 kpc from the Sun keeps steps of 1e-6 pc smooth.
//
// Segments (the segment from key i to key i + 1 is of keys[i].segment):
//   Spline  Maximal runs of consecutive spline segments are one centripetal Catmull-Rom curve
//           through their eyes (CentripetalSpline), timed as a whole (ArcLengthTiming) so that
//           the speed is continuous across their keys. Orientation: where both keys of a segment
//           look at exactly the same point the camera keeps looking at it (up and roll
//           interpolated); otherwise squad of the keys' orientations. Both by the fraction of the
//           segment's arc length travelled, so the view comes to rest where the camera does.
//   FlyTo   van Wijk & Nuij's path (ZoomPanPath) in (pan along the line between the look-at
//           points, distance to the look-at point), s = S * ease(time fraction). The view direction
//           turns with the pan, by u / u1 (panFraction): it turns while the camera is far out and
//           the look-at point moves, and the long zoom legs at either end, where u hardly
//           changes, are a straight dolly along the final (or first) direction; the fraction tends
//           continuously to its pure-zoom limit, so a tiny pan does not change how it turns.
//           With no motion at all (same look-at point, same distance) it turns by the eased time.
//   Orbit   The whole camera (eye, view direction, up) turns rigidly about the axis through
//           orbitCentre by orbitDegrees * ease(time fraction): its distance from the axis and
//           from the centre stays, and it looks at the centre throughout when the key looks at
//           the centre (the loader sets look_at to it). The next key's eye is orbitEndEye.
// Ease: a key is at rest when the segment leaving it eases in or the one arriving eases out; every
// segment touching it (of any kind) then has speed 0 there, so no kind of segment jumps from rest.
//
// Field of view: geometric in tan(fov / 2) (linear in the log of the magnification) by the
// segment's progress (the arc-length fraction, s / S, or the eased time): a zoom from 60 to 1
// degrees then magnifies at a constant rate, as the fly_to's distance changes at a constant rate in
// its log; linear in degrees would crawl at the wide end and rush at the narrow one.
// Exposure (stops) and clock (Myr): linear in time between the keys that have them, held before
// the first and after the last such key, nullopt when no key has one.
//
// Camera samples (a per-frame camera file) replace the keys when present: eye linear, orientation
// slerp, fov linear between the samples around t; each sample exactly at its time.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "scene/CentripetalSpline.h"
#include "scene/Flight.h"
#include "scene/FlightTiming.h"
#include "scene/ZoomPanPath.h"

namespace nebula {

struct FlightPose {
    glm::dvec3 eye{0.0};                // pc
    glm::dvec3 forward{0.0, 1.0, 0.0};  // unit
    glm::dvec3 up{0.0, 0.0, 1.0};       // unit, orthogonal to forward
    double fovDegrees = 45.0;
    std::optional<double> exposureStops;
    std::optional<double> clockMyr;
    std::optional<double> overlayOpacity;
};

// Where an Orbit segment that starts at key ends: the eye turned about the axis through
// orbitCentre by orbitDegrees. The loader puts the next key's eye there.
glm::dvec3 orbitEndEye(const FlightKey& key);

class FlightPath {
public:
    // Throws std::invalid_argument (naming the key's place) for fewer than 2 keys (and no
    // samples), key or sample times not strictly increasing, a key whose eye is its look-at
    // point, or an orbit with a zero axis.
    explicit FlightPath(const FlightSettings& settings);

    double startSeconds() const;
    double endSeconds() const;
    FlightPose at(double timeSeconds) const;  // clamped to [startSeconds, endSeconds]

private:
    struct SplineRun {
        size_t firstKey, lastKey;
        CentripetalSpline spline;
        ArcLengthTiming timing;
        std::vector<double> cumulative;                       // arc length at each key of the run
        std::vector<glm::dquat> orientations, intermediates;  // squad's q_i and s_i
    };
    struct ScalarTrack {  // a keyed exposure or clock
        std::vector<double> times, values;
        std::optional<double> at(double time) const;
    };

    FlightPose sampledAt(double time) const;
    FlightPose splineAt(size_t segment, double time) const;
    FlightPose flyToAt(size_t segment, double time) const;
    FlightPose orbitAt(size_t segment, double time) const;
    double fovAt(size_t segment, double progress) const;
    double timeFraction(size_t segment, double time) const;
    FlightEase easeOfSegment(size_t segment) const;

    std::vector<FlightKey> _keys;
    std::vector<double> _keyTimes, _sampleTimes;
    std::vector<CameraSample> _samples;
    std::vector<glm::dquat> _sampleOrientations;
    std::vector<glm::dvec3> _forwards, _ups;  // per key: unit view direction, unrolled true up
    std::vector<bool> _restAtKey;
    std::vector<SplineRun> _runs;
    std::vector<int> _runOfSegment;                     // -1 for FlyTo and Orbit segments
    std::vector<std::optional<ZoomPanPath>> _zoomPans;  // per segment, FlyTo only
    ScalarTrack _exposure, _clock, _overlay;
};

}  // namespace nebula
