// CentripetalSpline: through its points, C1 in the knot parameter, no overshoot on unevenly spaced
// collinear points, arc length against a brute-force Simpson integral, and its inverse.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <vector>

#include "scene/CentripetalSpline.h"

namespace nebula {
namespace {

const std::vector<glm::dvec3> kCurve = {
    {0.0, 0.0, 0.0}, {3.0, 1.0, 0.5}, {4.0, 7.0, -1.0}, {-2.0, 9.0, 2.0}, {-2.5, 9.2, 2.1}};

// Composite Simpson over 2e5 panels: the brute-force arc length the quadrature is judged by.
double simpsonLength(const CentripetalSpline& spline, size_t segment, double u)
{
    const int panels = 200000;
    const double h = u / panels;
    long double sum = 0.0;  // 2e5 terms: the long double keeps their rounding out of the reference
    for (int i = 0; i <= panels; ++i) {
        const double w = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * glm::length(spline.derivative(segment, i * h));
    }
    return double(sum * h / 3.0);
}

TEST(FlightSpline, PassesThroughEveryPointExactly)
{
    const CentripetalSpline spline(kCurve);
    double worst = 0.0;
    for (size_t k = 0; k < spline.segmentCount(); ++k) {
        EXPECT_EQ(spline.position(k, 0.0),
                  kCurve[k]);  // exact by construction (offset 0 from P[k])
        worst = std::max(worst, glm::length(spline.position(k, 1.0) - kCurve[k + 1]));
    }
    std::printf("[measured] spline end-of-segment error %.3g\n", worst);
    // The far end is a sum of O(1) terms: a few ulps of the coordinates (~1e-15).
    EXPECT_LT(worst, 1e-13);
}

TEST(FlightSpline, DerivativeIsContinuousInTheKnotParameter)
{
    const CentripetalSpline spline(kCurve);
    double worst = 0.0;
    for (size_t k = 0; k + 1 < spline.segmentCount(); ++k) {
        const glm::dvec3 before = spline.derivative(k, 1.0) / spline.knotInterval(k);
        const glm::dvec3 after = spline.derivative(k + 1, 0.0) / spline.knotInterval(k + 1);
        worst = std::max(worst, glm::length(after - before) / glm::length(before));
        // Finite differences of position agree with the analytic derivative (a wrong product-rule
        // term would show here): h = 1e-6, central, error O(h^2) ~ 1e-12 plus rounding 1e-10.
        const double h = 1e-6, u = 0.37;
        const glm::dvec3 fd = (spline.position(k, u + h) - spline.position(k, u - h)) / (2.0 * h);
        EXPECT_LT(glm::length(fd - spline.derivative(k, u)) / glm::length(fd), 1e-8);
    }
    std::printf("[measured] spline C1 velocity jump at keys (relative) %.3g\n", worst);
    // Centripetal Catmull-Rom is C1 in t analytically; what is left is rounding.
    EXPECT_LT(worst, 1e-12);
}

TEST(FlightSpline, UnevenCollinearPointsDoNotOvershootAndStayMonotone)
{
    const CentripetalSpline spline({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {10.0, 0.0, 0.0}});
    for (size_t k = 0; k < spline.segmentCount(); ++k) {
        const double x0 = spline.points()[k].x, x1 = spline.points()[k + 1].x;
        double previous = x0;
        for (int i = 0; i <= 1000; ++i) {
            const glm::dvec3 p = spline.position(k, i / 1000.0);
            EXPECT_GE(p.x, x0);
            EXPECT_LE(p.x, x1);
            EXPECT_GE(p.x, previous);  // monotone: the camera never backs up
            EXPECT_EQ(p.y, 0.0);
            EXPECT_EQ(p.z, 0.0);
            previous = p.x;
        }
    }
}

TEST(FlightSpline, ArcLengthMatchesBruteForceAndInvertsIt)
{
    const CentripetalSpline spline(kCurve);
    double worstLength = 0.0, worstInverse = 0.0;
    for (size_t k = 0; k < spline.segmentCount(); ++k) {
        const double reference = simpsonLength(spline, k, 1.0);
        worstLength =
            std::max(worstLength, std::fabs(spline.segmentLength(k) - reference) / reference);
        for (double f : {0.0, 1e-9, 0.1, 0.5, 0.9, 1.0 - 1e-12, 1.0}) {
            const double target = f * spline.segmentLength(k);
            const double u = spline.parameterAtLength(k, target);
            ASSERT_GE(u, 0.0);
            ASSERT_LE(u, 1.0);
            worstInverse = std::max(
                worstInverse, std::fabs(spline.lengthTo(k, u) - target) / spline.segmentLength(k));
        }
    }
    std::printf("[measured] arc length vs Simpson %.3g, inverse residual %.3g (relative)\n",
                worstLength, worstInverse);
    // Simpson's error at 2e5 panels is below 1e-17 (the reference does not move from 1e5 to 4e5
    // panels); measured 7e-16, 1e-14 leaves room for rounding. 4 Gauss panels gave 1.3e-12 here.
    EXPECT_LT(worstLength, 1e-14);
    EXPECT_LT(worstInverse, 2e-13);  // parameterAtLength's documented 1e-13 and rounding
}

TEST(FlightSpline, TwoPointsAreTheStraightSegmentAtConstantSpeed)
{
    const CentripetalSpline spline({{1.0, 2.0, 3.0}, {4.0, 6.0, 3.0}});
    EXPECT_NEAR(spline.segmentLength(0), 5.0, 1e-14);
    for (double u : {0.1, 0.5, 0.8}) {
        const glm::dvec3 p = spline.position(0, u);
        EXPECT_NEAR(p.x, 1.0 + 3.0 * u, 1e-14);
        EXPECT_NEAR(p.y, 2.0 + 4.0 * u, 1e-14);
        EXPECT_NEAR(glm::length(spline.derivative(0, u)), 5.0, 1e-13);
    }
}

TEST(FlightSpline, DuplicatePointsGiveNoNaN)
{
    const CentripetalSpline spline(
        {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {1.0, 1.0, 0.0}});
    for (size_t k = 0; k < spline.segmentCount(); ++k) {
        EXPECT_TRUE(std::isfinite(spline.segmentLength(k)));
        for (double u : {0.0, 0.3, 1.0}) {
            const glm::dvec3 p = spline.position(k, u), d = spline.derivative(k, u);
            EXPECT_TRUE(std::isfinite(p.x + p.y + p.z + d.x + d.y + d.z)) << k << " " << u;
        }
        EXPECT_TRUE(std::isfinite(spline.parameterAtLength(k, 0.5 * spline.segmentLength(k))));
    }
    EXPECT_LT(spline.segmentLength(0), 1e-9);  // the duplicate is a (near) constant point
    const CentripetalSpline allSame({{2.0, 2.0, 2.0}, {2.0, 2.0, 2.0}});
    EXPECT_EQ(allSame.position(0, 0.5), glm::dvec3(2.0));
    EXPECT_EQ(allSame.parameterAtLength(0, 1.0), 0.0);
}

TEST(FlightSpline, FarFromTheOriginKeepsMicroparsecDetail)
{
    // The same curve, scaled to 1e-3 pc and moved 10 kpc out: relative to its start it must be the
    // same to ~ulp(1e4) = 2e-12 pc, against the 1e-6 pc steps it must resolve.
    std::vector<glm::dvec3> near, far;
    const glm::dvec3 offset(1e4, -3e3, 2e3);
    for (const glm::dvec3& p : kCurve) {
        near.push_back(1e-3 * p);
        far.push_back(offset + 1e-3 * p);
    }
    const CentripetalSpline a(near), b(far);
    double worst = 0.0;
    for (size_t k = 0; k < a.segmentCount(); ++k)
        for (int i = 0; i <= 100; ++i)
            worst = std::max(
                worst, glm::length((b.position(k, i / 100.0) - offset) - a.position(k, i / 100.0)));
    std::printf("[measured] 10 kpc offset spline deviation %.3g pc\n", worst);
    EXPECT_LT(worst, 1e-11);
}

TEST(FlightSpline, RefusesFewerThanTwoPoints)
{
    EXPECT_THROW(CentripetalSpline({{0.0, 0.0, 0.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace nebula
