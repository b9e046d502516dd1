// ArcLengthTiming and easeFraction: through the keys, monotone, C1, zero speed at rest keys.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/FlightTiming.h"

namespace nebula {
namespace {

TEST(FlightTiming, PassesThroughTheKeysMonotoneAndC1)
{
    // Uneven times and distances, one resting interval (2 -> 2), one rest key (index 4).
    const ArcLengthTiming timing({0.0, 1.0, 1.5, 4.0, 5.0, 9.0},
                                 {0.0, 10.0, 11.0, 11.0, 30.0, 31.0},
                                 {false, false, false, false, true, false});
    const std::vector<double> times = {0.0, 1.0, 1.5, 4.0, 5.0, 9.0};
    const std::vector<double> distances = {0.0, 10.0, 11.0, 11.0, 30.0, 31.0};
    for (size_t i = 0; i < times.size(); ++i) EXPECT_EQ(timing.distanceAt(times[i]), distances[i]);
    EXPECT_EQ(timing.slopeAtKey(4), 0.0);
    double previous = 0.0, worstJump = 0.0;
    for (int i = 0; i <= 9000; ++i) {
        const double s = timing.distanceAt(i * 1e-3);
        EXPECT_GE(s, previous);  // never backs up
        previous = s;
    }
    for (size_t i = 1; i + 1 < times.size(); ++i) {
        const double h = 1e-7;
        const double left = (timing.distanceAt(times[i]) - timing.distanceAt(times[i] - h)) / h;
        const double right = (timing.distanceAt(times[i] + h) - timing.distanceAt(times[i])) / h;
        worstJump =
            std::max(worstJump, std::fabs(right - left) / std::max(1.0, timing.slopeAtKey(i)));
    }
    std::printf("[measured] timing one-sided speed jump at keys %.3g\n", worstJump);
    // One-sided differences differ by O(h s'') ~ 1e-7 * 40 plus rounding 1e-16 * 30 / 1e-7.
    EXPECT_LT(worstJump, 1e-4);
    // Clamped outside the keys.
    EXPECT_EQ(timing.distanceAt(-1.0), 0.0);
    EXPECT_EQ(timing.distanceAt(20.0), 31.0);
}

TEST(FlightTiming, TwoKeysWithoutEaseAreConstantSpeed)
{
    const ArcLengthTiming timing({2.0, 6.0}, {0.0, 8.0}, {false, false});
    for (double t : {2.0, 3.0, 4.5, 6.0}) {
        EXPECT_NEAR(timing.distanceAt(t), 2.0 * (t - 2.0), 1e-14);
        EXPECT_NEAR(timing.speedAt(t), 2.0, 1e-14);
    }
}

TEST(FlightTiming, RefusesBadKeys)
{
    EXPECT_THROW(ArcLengthTiming({0.0}, {0.0}, {false}), std::invalid_argument);
    EXPECT_THROW(ArcLengthTiming({0.0, 0.0}, {0.0, 1.0}, {false, false}), std::invalid_argument);
    EXPECT_THROW(ArcLengthTiming({0.0, 1.0}, {1.0, 0.0}, {false, false}), std::invalid_argument);
}

TEST(FlightTiming, EaseIsMonotoneC1AndRestsAtEasedEnds)
{
    for (FlightEase ease : {FlightEase::None, FlightEase::In, FlightEase::Out, FlightEase::InOut}) {
        EXPECT_EQ(easeFraction(ease, 0.0), 0.0);
        EXPECT_EQ(easeFraction(ease, 1.0), 1.0);
        EXPECT_EQ(easeFractionDerivative(ease, 0.0), easesIn(ease) ? 0.0 : 1.0);
        EXPECT_EQ(easeFractionDerivative(ease, 1.0), easesOut(ease) ? 0.0 : 1.0);
        double previous = 0.0;
        for (int i = 1; i <= 1000; ++i) {
            const double x = i / 1000.0, u = easeFraction(ease, x);
            EXPECT_GE(u, previous);
            previous = u;
            // The stated derivative is the derivative (central difference, error ~1e-12).
            if (i < 1000) {
                const double h = 1e-6;
                const double fd =
                    (easeFraction(ease, x + h) - easeFraction(ease, x - h)) / (2.0 * h);
                EXPECT_NEAR(fd, easeFractionDerivative(ease, x), 1e-8);
            }
        }
    }
    // Finite-difference speed at the eased ends is O(h): zero speed, not merely small.
    const double h = 1e-6;
    EXPECT_LT(easeFraction(FlightEase::InOut, h) / h, 1e-5);
    EXPECT_LT((1.0 - easeFraction(FlightEase::InOut, 1.0 - h)) / h, 1e-5);
    EXPECT_NEAR(easeFractionDerivative(FlightEase::InOut, 0.5), 1.5, 1e-15);  // smoothstep's peak
}

}  // namespace
}  // namespace nebula
