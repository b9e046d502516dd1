// ZoomPanPath (van Wijk & Nuij 2003): end points met, constant speed in its metric, the pure-zoom
// case and its continuity with the closed form across the switch.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene/ZoomPanPath.h"

namespace nebula {
namespace {

// The worst relative deviation from 1 of the metric speed over `samples` central differences.
double worstSpeedDeviation(const ZoomPanPath& path, double rho, int samples)
{
    const double S = path.length();
    const double h = 1e-5 * S;
    double worst = 0.0;
    for (int i = 0; i < samples; ++i) {
        const double s = h + (S - 2.0 * h) * (i + 0.5) / samples;
        const double du = path.panAt(s + h) - path.panAt(s - h);
        const double dw = path.zoomAt(s + h) - path.zoomAt(s - h);
        const double speed = zoomPanMetricLength(du, dw, path.zoomAt(s), rho) / (2.0 * h);
        worst = std::max(worst, std::fabs(speed - 1.0));
    }
    return worst;
}

double endError(const ZoomPanPath& path, double w1, double u1)
{
    const double S = path.length();
    return std::max(std::fabs(path.zoomAt(S) - w1) / w1,
                    u1 > 0.0 ? std::fabs(path.panAt(S) - u1) / u1 : std::fabs(path.panAt(S)));
}

TEST(FlightZoomPan, ZoomFrom400To0p01PcWithA1PcPanHasConstantMetricSpeed)
{
    const double rho = 1.42;
    const ZoomPanPath path(400.0, 0.01, 1.0, rho);
    ASSERT_FALSE(path.isPureZoom());
    EXPECT_EQ(path.zoomAt(0.0), 400.0);
    EXPECT_EQ(path.panAt(0.0), 0.0);
    const double end = endError(path, 0.01, 1.0);
    const double speed = worstSpeedDeviation(path, rho, 1000);
    std::printf("[measured] 400->0.01 pc, 1 pc pan: S %.6g, end error %.3g, speed deviation %.3g\n",
                path.length(), end, speed);
    // End: r1 - r0 carries ~1e-15 absolute, amplified by sinh/cosh ratios of O(1): ~1e-14.
    EXPECT_LT(end, 1e-12);
    // Central differences with h = 1e-5 S: truncation O(h^2 |w'''/w|) ~ 1e-9, rounding ~1e-11.
    EXPECT_LT(speed, 1e-7);
    // Pure-zoom length would be ln(4e4) / rho = 7.46; the pan makes it only slightly longer.
    EXPECT_GT(path.length(), std::log(4e4) / rho);
    EXPECT_LT(path.length(), std::log(4e4) / rho + 1.0);
}

TEST(FlightZoomPan, PurePanZoomsOutAndBackAtConstantMetricSpeed)
{
    const double rho = 1.42;
    const ZoomPanPath path(1.0, 1.0, 10.0, rho);
    const double end = endError(path, 1.0, 10.0);
    const double speed = worstSpeedDeviation(path, rho, 1000);
    std::printf("[measured] pure pan 10 widths: S %.6g, end error %.3g, speed deviation %.3g\n",
                path.length(), end, speed);
    EXPECT_LT(end, 1e-12);
    EXPECT_LT(speed, 1e-7);
    // Symmetric: the highest point is half-way, both in s and in u.
    const double mid = 0.5 * path.length();
    EXPECT_NEAR(path.panAt(mid), 5.0, 1e-12);
    EXPECT_GT(path.zoomAt(mid), 1.0);
    EXPECT_LT(path.zoomAt(mid - 0.1), path.zoomAt(mid));
    EXPECT_LT(path.zoomAt(mid + 0.1), path.zoomAt(mid));
}

TEST(FlightZoomPan, PureZoomIsExponentialInS)
{
    const double rho = 1.42;
    for (double w1 : {0.01, 400.0 * 400.0}) {
        const ZoomPanPath path(400.0, w1, 0.0, rho);
        ASSERT_TRUE(path.isPureZoom());
        EXPECT_NEAR(path.length(), std::fabs(std::log(w1 / 400.0)) / rho, 1e-14);
        const double k = w1 > 400.0 ? 1.0 : -1.0;
        for (double f : {0.0, 0.25, 0.5, 1.0}) {
            const double s = f * path.length();
            EXPECT_NEAR(path.zoomAt(s) / (400.0 * std::exp(k * rho * s)), 1.0, 1e-15);
            EXPECT_EQ(path.panAt(s), 0.0);
        }
        EXPECT_NEAR(path.zoomAt(path.length()) / w1, 1.0, 1e-14);
        EXPECT_LT(worstSpeedDeviation(path, rho, 1000), 1e-7);
    }
}

TEST(FlightZoomPan, NoMotionIsTheEmptyPath)
{
    const ZoomPanPath path(3.0, 3.0, 0.0);
    EXPECT_EQ(path.length(), 0.0);
    EXPECT_EQ(path.zoomAt(0.0), 3.0);
    EXPECT_EQ(path.panFraction(0.0), 0.0);
}

TEST(FlightZoomPan, TinyPanIsContinuousAcrossTheSwitchToPureZoom)
{
    const double rho = 1.42, w0 = 400.0, w1 = 0.01;
    // eps = rho^2 u1 / sqrt|w1^2 - w0^2|: the switch lies at u1 = 1e-8 * 400 / rho^2.
    const double atSwitch =
        ZoomPanPath::kPureZoomBelowEps * std::sqrt(w0 * w0 - w1 * w1) / (rho * rho);
    const ZoomPanPath below(w0, w1, atSwitch * (1.0 - 1e-9), rho);
    const ZoomPanPath above(w0, w1, atSwitch * (1.0 + 1e-9), rho);
    ASSERT_TRUE(below.isPureZoom());
    ASSERT_FALSE(above.isPureZoom());
    double worst = std::fabs(below.length() - above.length()) / above.length();
    for (int i = 0; i <= 100; ++i) {
        const double f = i / 100.0;
        worst = std::max(
            worst,
            std::fabs(below.zoomAt(f * below.length()) / above.zoomAt(f * above.length()) - 1.0));
        worst = std::max(worst, std::fabs(below.panFraction(f * below.length()) -
                                          above.panFraction(f * above.length())));
    }
    std::printf("[measured] jump across the pure-zoom switch %.3g (relative)\n", worst);
    // The forms differ by O(eps^2) = 1e-16; the u1 step of 2e-9 moves things by ~1e-9 * eps^2;
    // what is left is rounding of S ~ 7.5 and exp(-rho s) over five orders of magnitude.
    EXPECT_LT(worst, 1e-12);
    // The closed form stays accurate deep into tiny pans too (no cancellation blow-up).
    const ZoomPanPath tiny(w0, w1, 1e-5, rho);  // eps = 5e-8: just above the switch
    ASSERT_FALSE(tiny.isPureZoom());
    EXPECT_LT(endError(tiny, w1, 1e-5), 1e-12);
    EXPECT_LT(worstSpeedDeviation(tiny, rho, 1000), 1e-7);
    const ZoomPanPath tinyPure(w0, w1, 1e-12, rho);
    EXPECT_EQ(tinyPure.panAt(tinyPure.length()), 1e-12);  // the pure-zoom form still makes the pan
}

TEST(FlightZoomPan, RefusesNonPositiveZoomOrRho)
{
    EXPECT_THROW(ZoomPanPath(0.0, 1.0, 1.0), std::invalid_argument);
    EXPECT_THROW(ZoomPanPath(1.0, -1.0, 1.0), std::invalid_argument);
    EXPECT_THROW(ZoomPanPath(1.0, 1.0, -1.0), std::invalid_argument);
    EXPECT_THROW(ZoomPanPath(1.0, 1.0, 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace nebula
