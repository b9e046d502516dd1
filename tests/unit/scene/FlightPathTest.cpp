// FlightPath: keys reproduced at their times, speed continuous across a spline run, orbits keep
// their radius and end where orbitEndEye says, a fly_to across five orders of magnitude changes
// log-distance at a nearly constant rate, keyed exposure and clock, sample playback.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <optional>

#include "scene/FlightPath.h"

namespace nebula {
namespace {

FlightKey key(double time, glm::dvec3 eye, glm::dvec3 lookAt,
              FlightSegmentKind segment = FlightSegmentKind::Spline)
{
    FlightKey k;
    k.timeSeconds = time;
    k.eye = eye;
    k.lookAt = lookAt;
    k.segment = segment;
    return k;
}

double relative(const glm::dvec3& a, const glm::dvec3& b)
{
    return glm::length(a - b) / std::max(1.0, glm::length(b));
}

// A mixed flight: a 3-key spline run (the middle key looking elsewhere: squad), a fly_to from 400
// pc to 0.01 pc, an orbit, and the end.
FlightSettings mixedFlight()
{
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {0, -30, 0}, {0, 0, 0}));
    flight.keys.push_back(key(2.0, {10, -20, 5}, {1, 1, 0}));
    flight.keys.back().fovDegrees = 30.0;
    flight.keys.back().rollDegrees = 10.0;
    flight.keys.push_back(key(3.0, {400, 0, 0}, {0, 0, 0}, FlightSegmentKind::FlyTo));
    flight.keys.push_back(key(8.0, {1.0, 0.01, 0}, {1, 0, 0}, FlightSegmentKind::Orbit));
    flight.keys.back().orbitCentre = flight.keys.back().lookAt;
    flight.keys.back().orbitAxis = {0, 0, 1};
    flight.keys.back().orbitDegrees = 120.0;
    flight.keys.back().fovDegrees = 20.0;
    const FlightKey orbit = flight.keys.back();  // a copy: push_back below may move the vector
    flight.keys.push_back(key(10.0, orbitEndEye(orbit), orbit.lookAt));
    return flight;
}

TEST(FlightPath, ReproducesEachKeyAtItsTime)
{
    const FlightSettings flight = mixedFlight();
    const FlightPath path(flight);
    EXPECT_EQ(path.startSeconds(), 0.0);
    EXPECT_EQ(path.endSeconds(), 10.0);
    for (const FlightKey& k : flight.keys) {
        const FlightPose pose = path.at(k.timeSeconds);
        const glm::dvec3 forward = glm::normalize(k.lookAt - k.eye);
        // 1e-9 relative: far above the rounding of any segment's end (~1e-14), far below anything
        // a viewer would see.
        EXPECT_LT(relative(pose.eye, k.eye), 1e-9) << k.timeSeconds;
        EXPECT_LT(glm::length(pose.forward - forward), 1e-9) << k.timeSeconds;
        EXPECT_NEAR(pose.fovDegrees, k.fovDegrees, 1e-9 * k.fovDegrees);
        EXPECT_NEAR(glm::dot(pose.up, pose.forward), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(pose.up), 1.0, 1e-12);
    }
    // Clamped outside.
    EXPECT_EQ(path.at(-5.0).eye, flight.keys.front().eye);
    EXPECT_LT(relative(path.at(50.0).eye, flight.keys.back().eye), 1e-9);
}

TEST(FlightPath, SpeedIsContinuousAcrossTheKeysOfASplineRun)
{
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {0, 0, 0}, {0, 50, 0}));
    flight.keys.push_back(key(1.0, {4, 1, 0}, {0, 50, 0}));
    flight.keys.push_back(key(3.0, {5, 9, 2}, {0, 50, 0}));
    flight.keys.push_back(key(3.5, {-1, 10, 2}, {0, 50, 0}));
    const FlightPath path(flight);
    double worst = 0.0;
    for (size_t i = 1; i + 1 < flight.keys.size(); ++i) {
        const double t = flight.keys[i].timeSeconds, h = 1e-6;
        const glm::dvec3 before = (path.at(t).eye - path.at(t - h).eye) / h;
        const glm::dvec3 after = (path.at(t + h).eye - path.at(t).eye) / h;
        worst = std::max(worst, glm::length(after - before) / glm::length(before));
    }
    std::printf("[measured] 4-key spline run: velocity jump at keys %.3g (relative, h = 1e-6 s)\n",
                worst);
    // One-sided differences differ by ~h |a| / |v| (a the acceleration), ~1e-6 here; a corner in
    // speed or direction would be O(1).
    EXPECT_LT(worst, 1e-4);
}

TEST(FlightPath, EasedKeysAreAtRest)
{
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {0, 0, 0}, {0, 50, 0}));
    flight.keys.back().ease = FlightEase::In;
    flight.keys.push_back(key(1.0, {4, 1, 0}, {0, 50, 0}));
    flight.keys.back().ease =
        FlightEase::Out;  // the segment leaving key 1 arrives at key 2 at rest
    flight.keys.push_back(key(3.0, {5, 9, 2}, {0, 50, 0}, FlightSegmentKind::FlyTo));
    flight.keys.push_back(key(4.0, {5, 49, 2}, {0, 50, 0}));
    const FlightPath path(flight);
    const double h = 1e-7;
    const double startSpeed = glm::length(path.at(h).eye - path.at(0.0).eye) / h;
    const double restSpeed = glm::length(path.at(3.0).eye - path.at(3.0 - h).eye) / h;
    const double flyToStart = glm::length(path.at(3.0 + h).eye - path.at(3.0).eye) / h;
    const double cruise = glm::length(path.at(2.0 + h).eye - path.at(2.0).eye) / h;
    std::printf("[measured] speeds at eased keys %.3g %.3g %.3g (cruise %.3g)\n", startSpeed,
                restSpeed, flyToStart, cruise);
    // Zero speed: the one-sided difference is O(h * acceleration), < 1e-4 of the cruise speed at
    // h = 1e-7 s (the fly_to's acceleration, ~5e3 pc/s^2 at its start, is the largest); a
    // segment that did not start from rest would show a ratio of O(1).
    EXPECT_LT(startSpeed, 1e-4 * cruise);
    EXPECT_LT(restSpeed, 1e-4 * cruise);
    EXPECT_LT(flyToStart, 1e-4 * cruise);  // the fly_to starts from rest too: key 2 is at rest
}

TEST(FlightPath, OrbitKeepsItsRadiusAndEndsAtOrbitEndEye)
{
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {3, 0, 1}, {0, 0, 0}, FlightSegmentKind::Orbit));
    flight.keys.back().orbitAxis = glm::normalize(glm::dvec3(0.1, 0.0, 1.0));
    flight.keys.back().orbitDegrees = 270.0;
    flight.keys.back().ease = FlightEase::InOut;
    const FlightKey orbit = flight.keys.back();  // a copy: push_back below may move the vector
    flight.keys.push_back(key(6.0, orbitEndEye(orbit), {0, 0, 0}));
    const FlightPath path(flight);
    const double radius = glm::length(orbit.eye);
    double worstRadius = 0.0, worstLook = 0.0;
    for (int i = 0; i <= 600; ++i) {
        const FlightPose pose = path.at(i * 0.01);
        worstRadius = std::max(worstRadius, std::fabs(glm::length(pose.eye) / radius - 1.0));
        worstLook = std::max(worstLook, glm::length(pose.forward - glm::normalize(-pose.eye)));
    }
    std::printf("[measured] orbit radius deviation %.3g, look-at deviation %.3g\n", worstRadius,
                worstLook);
    EXPECT_LT(worstRadius, 1e-14);  // a rotation: rounding only
    EXPECT_LT(worstLook, 1e-14);
    EXPECT_LT(relative(path.at(6.0).eye, orbitEndEye(orbit)), 1e-15);
    // 270 degrees about a tilted axis really went round (not the 90 degrees back).
    const glm::dvec3 quarter =
        path.at(3.0).eye;  // half-way in time and, by symmetry of InOut, angle
    const glm::dvec3 expected = glm::angleAxis(glm::radians(135.0), orbit.orbitAxis) * orbit.eye;
    EXPECT_LT(relative(quarter, expected), 1e-14);
}

TEST(FlightPath, FlyToFrom400PcTo0p01PcChangesLogDistanceAtANearlyConstantRate)
{
    // Both keys look along +y; the look-at point pans 1 pc along x (on the line y = 0), so the
    // distance to it is -eye.y throughout.
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {0, -400, 0}, {0, 0, 0}, FlightSegmentKind::FlyTo));
    flight.keys.push_back(key(10.0, {1, -0.01, 0}, {1, 0, 0}));
    const FlightPath path(flight);
    // d ln w / ds = -rho tanh(rho s + r0), s linear in time: here r0 ~ 5.3 (the pan is small
    // against 400 pc), so the rate is constant to ~e^(-2 r0) ~ 1e-4 of itself.
    const int samples = 1000;
    const double overall = std::log(0.01 / 400.0) / 10.0;
    double worst = 0.0;
    for (int i = 0; i < samples; ++i) {
        const double t0 = 10.0 * i / samples, t1 = 10.0 * (i + 1) / samples;
        const double rate =
            (std::log(-path.at(t1).eye.y) - std::log(-path.at(t0).eye.y)) / (t1 - t0);
        worst = std::max(worst, std::fabs(rate / overall - 1.0));
        EXPECT_NEAR(path.at(t0).forward.y, 1.0, 1e-15);  // the direction never changes
    }
    std::printf("[measured] fly_to 400->0.01 pc, 1 pc pan: log-distance rate deviation %.3g\n",
                worst);
    EXPECT_LT(worst, 1e-3);
    EXPECT_NEAR(path.at(10.0).eye.y, -0.01, 1e-15);
    EXPECT_NEAR(path.at(10.0).eye.x, 1.0, 1e-13);
}

TEST(FlightPath, ExposureAndClockAreLinearBetweenKeyedKeysAndHeldOutside)
{
    FlightSettings flight;
    for (int i = 0; i < 5; ++i)
        flight.keys.push_back(key(i, {double(i), -10, 0}, {double(i), 0, 0}));
    flight.keys[1].exposureStops = 1.0;
    flight.keys[3].exposureStops = -1.0;
    flight.keys[2].clockMyr = 5.0;
    const FlightPath path(flight);
    EXPECT_EQ(*path.at(0.0).exposureStops, 1.0);  // held before the first keyed key
    EXPECT_EQ(*path.at(1.0).exposureStops, 1.0);
    EXPECT_NEAR(*path.at(1.5).exposureStops, 0.5, 1e-15);
    EXPECT_NEAR(*path.at(2.5).exposureStops, -0.5, 1e-15);  // across the unkeyed key 2
    EXPECT_EQ(*path.at(3.0).exposureStops, -1.0);
    EXPECT_EQ(*path.at(4.0).exposureStops, -1.0);  // held after the last
    EXPECT_EQ(*path.at(0.5).clockMyr, 5.0);        // one keyed key: held everywhere
    EXPECT_EQ(*path.at(3.7).clockMyr, 5.0);
    FlightSettings plain = flight;
    for (FlightKey& k : plain.keys) k.exposureStops = k.clockMyr = std::nullopt;
    EXPECT_FALSE(FlightPath(plain).at(1.5).exposureStops.has_value());
    EXPECT_FALSE(FlightPath(plain).at(1.5).clockMyr.has_value());
}

TEST(FlightPath, SamplesPlayBackExactlyAtTheirTimes)
{
    FlightSettings flight;
    for (int i = 0; i < 4; ++i) {
        CameraSample s;
        s.timeSeconds = 0.1 * i;
        s.eye = {1e4 + 1e-6 * i * i, 2.0 * i, 0.0};  // 10 kpc out, micro-parsec steps
        const double a = 0.3 * i;
        s.forward = {std::cos(a), std::sin(a), 0.0};
        s.up = {0.0, 0.0, 1.0};
        s.fovDegrees = 40.0 + i;
        flight.samples.push_back(s);
    }
    const FlightPath path(flight);
    for (const CameraSample& s : flight.samples) {
        const FlightPose pose = path.at(s.timeSeconds);
        EXPECT_EQ(pose.eye, s.eye);
        EXPECT_EQ(pose.forward, s.forward);
        EXPECT_EQ(pose.up, s.up);
        EXPECT_EQ(pose.fovDegrees, s.fovDegrees);
    }
    const FlightPose mid = path.at(0.15);
    EXPECT_NEAR(mid.eye.x - 1e4, 1e-6 * 2.5, 1e-11);  // linear, the micro-parsec steps kept
    EXPECT_NEAR(std::atan2(mid.forward.y, mid.forward.x), 0.45, 1e-14);  // slerp: half-way in angle
    EXPECT_NEAR(mid.fovDegrees, 41.5, 1e-12);
    EXPECT_EQ(path.at(-1.0).eye, flight.samples.front().eye);
    EXPECT_EQ(path.at(9.0).eye, flight.samples.back().eye);
}

TEST(FlightPath, SamplesCarryTheOverlayAsKeysDo)
{
    // A camera file's overlay_opacity plays back as a flight's keyed overlay: exact at the rows
    // that give it, linear between them, none where no row gives it.
    FlightSettings flight;
    for (int i = 0; i < 3; ++i) {
        CameraSample s;
        s.timeSeconds = i;
        flight.samples.push_back(s);
    }
    flight.samples[0].overlayOpacity = 1.0;
    flight.samples[2].overlayOpacity = 0.0;
    const FlightPath path(flight);
    EXPECT_EQ(path.at(0.0).overlayOpacity, std::optional<double>(1.0));
    EXPECT_NEAR(*path.at(1.0).overlayOpacity, 0.5, 1e-15);
    EXPECT_EQ(path.at(2.0).overlayOpacity, std::optional<double>(0.0));
    FlightSettings without = flight;
    for (CameraSample& s : without.samples) s.overlayOpacity.reset();
    EXPECT_FALSE(FlightPath(without).at(1.0).overlayOpacity);
}

TEST(FlightPath, EveryPoseIsAnOrthonormalFrameAndTurnsWithoutJumps)
{
    const FlightPath path(mixedFlight());
    FlightPose previous = path.at(0.0);
    double worstStep = 0.0;
    for (int i = 1; i <= 10000; ++i) {
        const FlightPose pose = path.at(i * 1e-3);
        ASSERT_NEAR(glm::length(pose.forward), 1.0, 1e-12) << i;
        ASSERT_NEAR(glm::length(pose.up), 1.0, 1e-12) << i;
        ASSERT_NEAR(glm::dot(pose.forward, pose.up), 0.0, 1e-12) << i;
        worstStep = std::max(worstStep, glm::length(pose.forward - previous.forward) +
                                            glm::length(pose.up - previous.up));
        previous = pose;
    }
    std::printf("[measured] mixed flight: largest turn per 1 ms %.3g rad\n", worstStep);
    // The fastest turn here (squad towards the middle key, the fly_to's 90-degree turn) is a few
    // rad/s, i.e. ~1e-2 per ms; a flip of up or forward would be ~1 to 2.
    EXPECT_LT(worstStep, 0.05);
}

TEST(FlightPath, FovIsGeometricInTheTangentOfItsHalfAngle)
{
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {0, 0, 0}, {0, 0, 10}));
    flight.keys.back().fovDegrees = 60.0;
    flight.keys.push_back(key(2.0, {0, 4, 0}, {0, 4, 10}));
    flight.keys.back().fovDegrees = 1.0;
    const FlightPath path(flight);  // a straight, uneased segment: progress = time fraction
    const double mid = path.at(1.0).fovDegrees;
    const double expected =
        2.0 * std::atan(std::sqrt(std::tan(glm::radians(30.0)) * std::tan(glm::radians(0.5))));
    EXPECT_NEAR(glm::radians(mid), expected,
                1e-12);  // the arc-length inverse's 1e-13, and rounding
    EXPECT_NEAR(path.at(1.0).eye.y, 2.0, 1e-12);
}

TEST(FlightPath, OrbitTurnsTheKeysUpWithIt)
{
    FlightSettings flight;
    flight.keys.push_back(key(0.0, {0, -5, 0}, {0, 0, 0}, FlightSegmentKind::Orbit));
    flight.keys.back().up = {0, 0.3, 1};  // not orthogonal: orthonormalised first
    flight.keys.back().rollDegrees = 20.0;
    flight.keys.back().orbitAxis = {0, 0, 1};
    flight.keys.back().orbitDegrees = 90.0;
    const FlightKey orbit = flight.keys.back();
    flight.keys.push_back(key(1.0, orbitEndEye(orbit), {0, 0, 0}));
    const FlightPath path(flight);
    const glm::dvec3 up0 = path.at(0.0).up;
    const glm::dvec3 end = path.at(1.0 - 1e-12).up;  // still the orbit segment, at its end
    EXPECT_LT(glm::length(end - glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1)) * up0),
              1e-10);
    EXPECT_LT(glm::length(orbitEndEye(orbit) - glm::dvec3(5, 0, 0)), 1e-14);
}

TEST(FlightPath, TenKiloparsecsOutItIsTheSameFlightToMicroparsecs)
{
    // The mixed flight scaled to 1e-3 pc (its fly_to ends 1e-5 pc from its target) and moved
    // 10 kpc out, against the same flight at the origin. The flight at the origin is made from the
    // far one by subtracting the offset, which is exact (Sterbenz), so both are the same geometry
    // and only the evaluation differs: relative to the offset they agree to a few ulp(1e4) =
    // 2e-12 pc, far below the 1e-6 pc steps that must stay smooth (float would be ~1e-3 pc off).
    // (Scaling after moving would not do: rounding the keys at 10 kpc changes the 1e-5 pc end
    // distance by 1e-7 of itself, which moves the fly_to by 4e-10 pc: a different flight.)
    FlightSettings far = mixedFlight();
    const glm::dvec3 offset(-8e3, 6e3, 1e3);
    for (FlightKey& k : far.keys) {
        k.eye = offset + 1e-3 * k.eye;
        k.lookAt = offset + 1e-3 * k.lookAt;
        k.orbitCentre = offset + 1e-3 * k.orbitCentre;
    }
    far.keys.back().eye = orbitEndEye(far.keys[3]);
    FlightSettings near = far;
    for (FlightKey& k : near.keys) {
        k.eye -= offset;
        k.lookAt -= offset;
        k.orbitCentre -= offset;
    }
    const FlightPath a(near), b(far);
    double worst = 0.0;
    for (int i = 0; i <= 1000; ++i) {
        const double t = i * 1e-2;
        worst = std::max(worst, glm::length((b.at(t).eye - offset) - a.at(t).eye));
    }
    std::printf("[measured] 10 kpc out: deviation from the flight at the origin %.3g pc\n", worst);
    EXPECT_LT(worst, 1e-11);
}

TEST(FlightPath, RefusesTooFewKeysAndTimesThatDoNotIncrease)
{
    FlightSettings one;
    one.keys.push_back(key(0.0, {0, -1, 0}, {0, 0, 0}));
    EXPECT_THROW(FlightPath{one}, std::invalid_argument);
    FlightSettings same = one;
    same.keys.push_back(key(0.0, {0, -2, 0}, {0, 0, 0}));
    same.keys.back().place = "scene.toml:12:1";
    try {
        FlightPath{same};
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("scene.toml:12:1"), std::string::npos) << e.what();
    }
    FlightSettings blind = one;
    blind.keys.push_back(key(1.0, {0, 0, 0}, {0, 0, 0}));  // looks at its own eye
    EXPECT_THROW(FlightPath{blind}, std::invalid_argument);
}

}  // namespace
}  // namespace nebula
