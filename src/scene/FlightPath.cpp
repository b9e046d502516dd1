#include "scene/FlightPath.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <string>

#include "scene/FlightOrientation.h"

namespace nebula {
namespace {

constexpr double kDegrees = 3.14159265358979323846 / 180.0;

std::string where(const FlightKey& key, size_t index)
{
    const std::string name = "flight key " + std::to_string(index);
    return key.place.empty() ? name : key.place + ": " + name;
}

// The interval [times[i], times[i + 1]] that holds time (clamped to the first and last).
size_t intervalOf(const std::vector<double>& times, double time)
{
    const auto after = std::upper_bound(times.begin(), times.end(), time);
    const std::ptrdiff_t i = (after - times.begin()) - 1;
    return size_t(std::clamp<std::ptrdiff_t>(i, 0, std::ptrdiff_t(times.size()) - 2));
}

glm::dquat rotationAbout(const glm::dvec3& axis, double degrees)
{
    return glm::angleAxis(degrees * kDegrees, glm::normalize(axis));
}

}  // namespace

glm::dvec3 orbitEndEye(const FlightKey& key)
{
    return key.orbitCentre +
           rotationAbout(key.orbitAxis, key.orbitDegrees) * (key.eye - key.orbitCentre);
}

std::optional<double> FlightPath::ScalarTrack::at(double time) const
{
    if (times.empty()) return std::nullopt;
    if (!(time > times.front())) return values.front();
    if (!(time < times.back())) return values.back();
    const size_t i = intervalOf(times, time);
    const double f = (time - times[i]) / (times[i + 1] - times[i]);
    return values[i] + (values[i + 1] - values[i]) * f;
}

FlightPath::FlightPath(const FlightSettings& settings)
    : _keys(settings.keys), _samples(settings.samples)
{
    if (!_samples.empty()) {
        for (size_t i = 1; i < _samples.size(); ++i)
            if (!(_samples[i].timeSeconds > _samples[i - 1].timeSeconds))
                throw std::invalid_argument("camera sample " + std::to_string(i) +
                                            ": times must be strictly increasing");
        for (const CameraSample& sample : _samples) {
            _sampleTimes.push_back(sample.timeSeconds);
            _sampleOrientations.push_back(orientationFromView(sample.forward, sample.up));
            if (sample.exposureStops) {
                _exposure.times.push_back(sample.timeSeconds);
                _exposure.values.push_back(*sample.exposureStops);
            }
            if (sample.overlayOpacity) {
                _overlay.times.push_back(sample.timeSeconds);
                _overlay.values.push_back(*sample.overlayOpacity);
            }
        }
        alignHemispheres(_sampleOrientations);
        return;
    }
    const size_t n = _keys.size();
    if (n < 2) throw std::invalid_argument("a keyed flight needs at least 2 keys");
    for (size_t i = 0; i < n; ++i) {
        const FlightKey& key = _keys[i];
        if (i > 0 && !(key.timeSeconds > _keys[i - 1].timeSeconds))
            throw std::invalid_argument(where(key, i) +
                                        ": time_s must be greater than the previous key's");
        if (!(glm::length(key.lookAt - key.eye) > 0.0))
            throw std::invalid_argument(where(key, i) + ": eye and look_at are the same point");
        if (i + 1 < n && key.segment == FlightSegmentKind::Orbit &&
            !(glm::length(key.orbitAxis) > 0.0))
            throw std::invalid_argument(where(key, i) + ": orbit axis is zero");
        _keyTimes.push_back(key.timeSeconds);
        _forwards.push_back(glm::normalize(key.lookAt - key.eye));
        _ups.push_back(orthonormalUp(_forwards.back(), key.up));
        _restAtKey.push_back((i + 1 < n && easesIn(key.ease)) ||
                             (i > 0 && easesOut(_keys[i - 1].ease)));
        if (key.exposureStops) {
            _exposure.times.push_back(key.timeSeconds);
            _exposure.values.push_back(*key.exposureStops);
        }
        if (key.clockMyr) {
            _clock.times.push_back(key.timeSeconds);
            _clock.values.push_back(*key.clockMyr);
        }
        if (key.overlayOpacity) {
            _overlay.times.push_back(key.timeSeconds);
            _overlay.values.push_back(*key.overlayOpacity);
        }
    }

    _runOfSegment.assign(n - 1, -1);
    _zoomPans.resize(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
        const FlightKey& key = _keys[i];
        if (key.segment == FlightSegmentKind::FlyTo) {
            const FlightKey& next = _keys[i + 1];
            _zoomPans[i].emplace(glm::length(key.lookAt - key.eye),
                                 glm::length(next.lookAt - next.eye),
                                 glm::length(next.lookAt - key.lookAt), key.rho);
        }
        if (key.segment != FlightSegmentKind::Spline || _runOfSegment[i] >= 0) continue;
        size_t last = i + 1;  // the run's last key
        while (last + 1 < n && _keys[last].segment == FlightSegmentKind::Spline) ++last;
        std::vector<glm::dvec3> eyes;
        std::vector<double> times;
        std::vector<bool> rest;
        std::vector<glm::dquat> orientations;
        for (size_t k = i; k <= last; ++k) {
            eyes.push_back(_keys[k].eye);
            times.push_back(_keys[k].timeSeconds);
            rest.push_back(_restAtKey[k]);
            orientations.push_back(
                orientationFromView(_forwards[k], _keys[k].up, _keys[k].rollDegrees));
        }
        CentripetalSpline spline(eyes);
        std::vector<double> cumulative(1, 0.0);
        for (size_t k = 0; k < spline.segmentCount(); ++k)
            cumulative.push_back(cumulative.back() + spline.segmentLength(k));
        ArcLengthTiming timing(times, cumulative, rest);
        alignHemispheres(orientations);
        std::vector<glm::dquat> intermediates(orientations.size());
        intermediates.front() = orientations.front();
        intermediates.back() = orientations.back();
        for (size_t k = 1; k + 1 < orientations.size(); ++k)
            intermediates[k] =
                squadIntermediate(orientations[k - 1], orientations[k], orientations[k + 1]);
        _runs.push_back(SplineRun{i, last, std::move(spline), std::move(timing),
                                  std::move(cumulative), std::move(orientations),
                                  std::move(intermediates)});
        for (size_t k = i; k < last; ++k) _runOfSegment[k] = int(_runs.size() - 1);
    }
}

double FlightPath::startSeconds() const
{
    return _samples.empty() ? _keys.front().timeSeconds : _samples.front().timeSeconds;
}

double FlightPath::endSeconds() const
{
    return _samples.empty() ? _keys.back().timeSeconds : _samples.back().timeSeconds;
}

FlightPose FlightPath::at(double timeSeconds) const
{
    const double time = std::clamp(timeSeconds, startSeconds(), endSeconds());
    if (!_samples.empty()) return sampledAt(time);
    const size_t segment = intervalOf(_keyTimes, time);
    FlightPose pose;
    switch (_keys[segment].segment) {
        case FlightSegmentKind::Spline:
            pose = splineAt(segment, time);
            break;
        case FlightSegmentKind::FlyTo:
            pose = flyToAt(segment, time);
            break;
        case FlightSegmentKind::Orbit:
            pose = orbitAt(segment, time);
            break;
    }
    pose.exposureStops = _exposure.at(time);
    pose.clockMyr = _clock.at(time);
    pose.overlayOpacity = _overlay.at(time);
    return pose;
}

double FlightPath::timeFraction(size_t segment, double time) const
{
    const double t0 = _keys[segment].timeSeconds, t1 = _keys[segment + 1].timeSeconds;
    return std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
}

FlightEase FlightPath::easeOfSegment(size_t segment) const
{
    return easeOf(_restAtKey[segment], _restAtKey[segment + 1]);
}

double FlightPath::fovAt(size_t segment, double progress) const
{
    const double a = _keys[segment].fovDegrees, b = _keys[segment + 1].fovDegrees;
    if (progress <= 0.0 || a == b) return a;
    if (progress >= 1.0) return b;
    const double ta = std::tan(0.5 * a * kDegrees), tb = std::tan(0.5 * b * kDegrees);
    const double t = ta * std::pow(tb / ta, progress);
    return 2.0 * std::atan(t) / kDegrees;
}

FlightPose FlightPath::splineAt(size_t segment, double time) const
{
    const SplineRun& run = _runs[size_t(_runOfSegment[segment])];
    const size_t j = segment - run.firstKey;
    const double length = run.spline.segmentLength(j);
    const double travelled =
        std::clamp(run.timing.distanceAt(time) - run.cumulative[j], 0.0, length);
    const double u = run.spline.parameterAtLength(j, travelled);
    // A segment of no length (refused by the loader) still turns, by the eased time.
    const double progress = length > 0.0
                                ? travelled / length
                                : easeFraction(easeOfSegment(segment), timeFraction(segment, time));
    FlightPose pose;
    pose.eye = run.spline.position(j, u);
    const FlightKey& a = _keys[segment];
    const FlightKey& b = _keys[segment + 1];
    const glm::dvec3 toTarget = a.lookAt - pose.eye;
    if (a.lookAt == b.lookAt && glm::length(toTarget) > 0.0) {
        pose.forward = glm::normalize(toTarget);
        const glm::dvec3 up = slerpDirection(_ups[segment], _ups[segment + 1], progress);
        const double roll = a.rollDegrees + (b.rollDegrees - a.rollDegrees) * progress;
        pose.up = rolledUp(pose.forward, up, roll);
    } else {
        const glm::dquat q = squad(run.orientations[j], run.orientations[j + 1],
                                   run.intermediates[j], run.intermediates[j + 1], progress);
        pose.forward = forwardOf(q);
        pose.up = upOf(q);
    }
    pose.fovDegrees = fovAt(segment, progress);
    return pose;
}

FlightPose FlightPath::flyToAt(size_t segment, double time) const
{
    const ZoomPanPath& path = *_zoomPans[segment];
    const FlightKey& a = _keys[segment];
    const FlightKey& b = _keys[segment + 1];
    const double eased = easeFraction(easeOfSegment(segment), timeFraction(segment, time));
    const double s = path.length() * eased;
    const double turned = path.length() > 0.0 ? path.panFraction(s) : eased;
    FlightPose pose;
    pose.forward = slerpDirection(_forwards[segment], _forwards[segment + 1], turned);
    const glm::dvec3 lookAt = a.lookAt + (b.lookAt - a.lookAt) * path.panFraction(s);
    pose.eye = lookAt - pose.forward * path.zoomAt(s);
    const glm::dvec3 up = slerpDirection(_ups[segment], _ups[segment + 1], turned);
    pose.up = rolledUp(pose.forward, up, a.rollDegrees + (b.rollDegrees - a.rollDegrees) * turned);
    pose.fovDegrees = fovAt(segment, path.length() > 0.0 ? s / path.length() : eased);
    return pose;
}

FlightPose FlightPath::orbitAt(size_t segment, double time) const
{
    const FlightKey& key = _keys[segment];
    const double eased = easeFraction(easeOfSegment(segment), timeFraction(segment, time));
    const glm::dquat turn = rotationAbout(key.orbitAxis, key.orbitDegrees * eased);
    FlightPose pose;
    pose.eye = key.orbitCentre + turn * (key.eye - key.orbitCentre);
    pose.forward = glm::normalize(turn * _forwards[segment]);
    pose.up =
        orthonormalUp(pose.forward, turn * rolledUp(_forwards[segment], key.up, key.rollDegrees));
    pose.fovDegrees = fovAt(segment, eased);
    return pose;
}

FlightPose FlightPath::sampledAt(double time) const
{
    FlightPose pose;
    pose.exposureStops = _exposure.at(time);
    pose.overlayOpacity = _overlay.at(time);
    auto fromSample = [&](const CameraSample& sample) {
        pose.eye = sample.eye;
        pose.forward = sample.forward;
        pose.up = sample.up;
        pose.fovDegrees = sample.fovDegrees;
        return pose;
    };
    if (_samples.size() == 1) return fromSample(_samples.front());
    const size_t i = intervalOf(_sampleTimes, time);
    const CameraSample& a = _samples[i];
    const CameraSample& b = _samples[i + 1];
    if (time == a.timeSeconds) return fromSample(a);
    if (time == b.timeSeconds) return fromSample(b);
    const double f = (time - a.timeSeconds) / (b.timeSeconds - a.timeSeconds);
    pose.eye = a.eye + (b.eye - a.eye) * f;
    const glm::dquat q = slerpShortest(_sampleOrientations[i], _sampleOrientations[i + 1], f);
    pose.forward = forwardOf(q);
    pose.up = upOf(q);
    pose.fovDegrees = a.fovDegrees + (b.fovDegrees - a.fovDegrees) * f;
    return pose;
}

}  // namespace nebula
