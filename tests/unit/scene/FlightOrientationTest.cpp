// FlightOrientation: views round-trip through quaternions, slerp and squad take the shorter arc and
// stay unit, up is orthonormalised with a fallback when it is parallel to the view.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "physics/constants.h"
#include "scene/FlightOrientation.h"

namespace nebula {
namespace {

double unitError(const glm::dquat& q)
{
    return std::fabs(std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z) - 1.0);
}

TEST(FlightOrientation, ViewRoundTripsThroughTheQuaternion)
{
    const glm::dvec3 forward = glm::normalize(glm::dvec3(1.0, 2.0, -0.5));
    const glm::dquat q = orientationFromView(3.0 * forward, glm::dvec3(0.0, 0.0, 1.0));
    EXPECT_LT(glm::length(forwardOf(q) - forward), 1e-15);
    EXPECT_LT(glm::length(upOf(q) - orthonormalUp(forward, glm::dvec3(0.0, 0.0, 1.0))), 1e-15);
    // Roll +90: up turns to the camera's right, forward x up.
    const glm::dquat rolled = orientationFromView(forward, glm::dvec3(0.0, 0.0, 1.0), 90.0);
    const glm::dvec3 right = glm::cross(forward, upOf(q));
    EXPECT_LT(glm::length(upOf(rolled) - right), 1e-15);
    EXPECT_LT(glm::length(forwardOf(rolled) - forward), 1e-15);
}

TEST(FlightOrientation, UpParallelToForwardFallsBackToAnAxis)
{
    for (const glm::dvec3& f :
         {glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(0.0, 0.0, -1.0), glm::dvec3(1.0, 0.0, 0.0)}) {
        const glm::dvec3 up = orthonormalUp(f, f);
        EXPECT_NEAR(glm::length(up), 1.0, 1e-15);
        EXPECT_NEAR(glm::dot(up, f), 0.0, 1e-15);
        const glm::dvec3 zero = orthonormalUp(f, glm::dvec3(0.0));
        EXPECT_NEAR(glm::length(zero), 1.0, 1e-15);
    }
    // Nearly parallel but not degenerate: still orthogonal to rounding (Gram-Schmidt twice).
    const glm::dvec3 f = glm::normalize(glm::dvec3(0.3, 0.4, 0.5));
    const glm::dvec3 up = orthonormalUp(f, f + glm::dvec3(1e-9, 0.0, 0.0));
    EXPECT_NEAR(glm::dot(up, f), 0.0, 1e-15);
}

TEST(FlightOrientation, SlerpTakesTheShorterArcWhateverTheSign)
{
    const glm::dquat a = glm::angleAxis(0.0, glm::dvec3(0.0, 0.0, 1.0));
    const glm::dquat b = glm::angleAxis(0.5, glm::dvec3(0.0, 0.0, 1.0));
    const glm::dquat minusB(-b.w, -b.x, -b.y, -b.z);  // the same rotation
    for (double h : {0.0, 0.25, 0.5, 1.0}) {
        const glm::dquat p = slerpShortest(a, b, h), m = slerpShortest(a, minusB, h);
        EXPECT_NEAR(angleBetween(p, m), 0.0, 1e-7);  // angleBetween's own floor: sqrt(eps)
        EXPECT_NEAR(angleBetween(a, p), 0.5 * h,
                    1e-14);  // along the 0.5 rad arc, not the 2 pi - 0.5 one
        EXPECT_LT(unitError(m), 1e-15);
    }
    // Tiny angles keep their precision (where acos of the dot product has none).
    const glm::dquat c = glm::angleAxis(1e-9, glm::dvec3(1.0, 0.0, 0.0));
    EXPECT_NEAR(angleBetween(a, slerpShortest(a, c, 0.5)), 0.5e-9, 1e-18);
}

TEST(FlightOrientation, SquadIsUnitThroughItsKeysAndShortestAcrossSignFlips)
{
    std::vector<glm::dquat> keys;
    for (int i = 0; i < 5; ++i) {
        glm::dquat q = glm::angleAxis(0.6 * i, glm::normalize(glm::dvec3(0.2, 1.0, 0.1 * i)));
        if (i % 2)
            q = glm::dquat(-q.w, -q.x, -q.y, -q.z);  // signs as an unaligned source gives them
        keys.push_back(q);
    }
    alignHemispheres(keys);
    for (size_t i = 1; i < keys.size(); ++i)
        EXPECT_GE(keys[i - 1].w * keys[i].w + keys[i - 1].x * keys[i].x +
                      keys[i - 1].y * keys[i].y + keys[i - 1].z * keys[i].z,
                  0.0);
    std::vector<glm::dquat> s(keys.size());
    s.front() = keys.front();
    s.back() = keys.back();
    for (size_t i = 1; i + 1 < keys.size(); ++i)
        s[i] = squadIntermediate(keys[i - 1], keys[i], keys[i + 1]);
    for (size_t i = 0; i + 1 < keys.size(); ++i) {
        EXPECT_LT(angleBetween(squad(keys[i], keys[i + 1], s[i], s[i + 1], 0.0), keys[i]), 1e-7);
        EXPECT_LT(angleBetween(squad(keys[i], keys[i + 1], s[i], s[i + 1], 1.0), keys[i + 1]),
                  1e-7);
        const double span = angleBetween(keys[i], keys[i + 1]);
        double travelled = 0.0;
        glm::dquat previous = keys[i];
        for (int k = 1; k <= 100; ++k) {
            const glm::dquat q = squad(keys[i], keys[i + 1], s[i], s[i + 1], k / 100.0);
            EXPECT_LT(unitError(q), 1e-15);
            travelled += angleBetween(previous, q);
            previous = q;
        }
        // The short way: the turn travelled is near the key-to-key angle (squad bends a little off
        // the great arc, a few percent here), never the 2 pi - span of the long way round.
        EXPECT_LT(travelled, 1.2 * span) << i;
    }
    // C1 across the interior keys: equal angular velocity on both sides (uniform key spacing).
    for (size_t i = 1; i + 1 < keys.size(); ++i) {
        const double h = 1e-6;
        const double before =
            angleBetween(squad(keys[i - 1], keys[i], s[i - 1], s[i], 1.0 - h), keys[i]) / h;
        const double after =
            angleBetween(keys[i], squad(keys[i], keys[i + 1], s[i], s[i + 1], h)) / h;
        EXPECT_NEAR(after / before, 1.0,
                    1e-4);  // O(h) difference plus angleBetween's ~1e-8 / h floor
    }
}

TEST(FlightOrientation, AntiparallelDirectionsStillInterpolate)
{
    const glm::dvec3 a(1.0, 0.0, 0.0), b(-1.0, 0.0, 0.0);
    const glm::dvec3 mid = slerpDirection(a, b, 0.5);
    EXPECT_NEAR(glm::length(mid), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(mid, a), 0.0, 1e-15);
    EXPECT_LT(glm::length(slerpDirection(a, b, 1.0) - b), 1e-15);
}

}  // namespace
}  // namespace nebula
