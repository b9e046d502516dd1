// SceneClock: each mode forward and backward, starts inside and outside the range, whole periods
// landing exactly, empty ranges, ranges completed from the data, and frames to seconds.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "scene/SceneClock.h"

namespace nebula {
namespace {

// Range [2, 6] Myr (length 4) unless a test says otherwise: not starting at 0, so that a
// forgotten "- begin" shows.
ClockSettings settings(ClockMode mode, double rate, std::optional<double> start = std::nullopt)
{
    ClockSettings s;
    s.present = true;
    s.mode = mode;
    s.rateMyrPerSecond = rate;
    s.startMyr = start;
    s.beginMyr = 2.0;
    s.endMyr = 6.0;
    return s;
}

const ClockRange kData{0.0, 10.0};

TEST(SceneClock, DefaultStartIsTheBeginOfTheRange)
{
    for (ClockMode mode : {ClockMode::Loop, ClockMode::Once, ClockMode::Bounce}) {
        const SceneClock clock(settings(mode, 1.0), kData);
        EXPECT_EQ(clock.timeAtSeconds(0.0), 2.0);
        EXPECT_EQ(clock.timeAtSeconds(1.5), 3.5);
    }
}

TEST(SceneClock, ZeroRateHoldsTheStart)
{
    const SceneClock clock(settings(ClockMode::Loop, 0.0, 3.25), kData);
    for (double s : {0.0, 1.0, 1e6}) EXPECT_EQ(clock.timeAtSeconds(s), 3.25) << s;
}

TEST(SceneClock, OnceClampsAtBothEnds)
{
    const SceneClock forward(settings(ClockMode::Once, 2.0), kData);
    EXPECT_EQ(forward.timeAtSeconds(1.0), 4.0);
    EXPECT_EQ(forward.timeAtSeconds(2.0), 6.0);
    EXPECT_EQ(forward.timeAtSeconds(100.0), 6.0);
    EXPECT_EQ(forward.timeAtSeconds(-1.0), 2.0);  // before frame 0: the start, clamped

    const SceneClock backward(settings(ClockMode::Once, -1.0, 6.0), kData);
    EXPECT_EQ(backward.timeAtSeconds(0.0), 6.0);
    EXPECT_EQ(backward.timeAtSeconds(1.0), 5.0);
    EXPECT_EQ(backward.timeAtSeconds(4.0), 2.0);
    EXPECT_EQ(backward.timeAtSeconds(50.0), 2.0);

    // A start outside the range is clamped from the first frame on.
    const SceneClock outside(settings(ClockMode::Once, 1.0, -5.0), kData);
    EXPECT_EQ(outside.timeAtSeconds(0.0), 2.0);
    EXPECT_EQ(outside.timeAtSeconds(8.0), 3.0);
}

TEST(SceneClock, LoopWrapsIntoTheHalfOpenRange)
{
    const SceneClock clock(settings(ClockMode::Loop, 1.0), kData);
    EXPECT_EQ(clock.timeAtSeconds(3.0), 5.0);
    EXPECT_EQ(clock.timeAtSeconds(4.0), 2.0);  // end is begin again
    EXPECT_EQ(clock.timeAtSeconds(5.0), 3.0);
    EXPECT_EQ(clock.timeAtSeconds(400.0), 2.0);  // exact at many whole periods
    EXPECT_EQ(clock.timeAtSeconds(401.5), 3.5);
    EXPECT_EQ(clock.timeAtSeconds(-1.0), 5.0);  // before frame 0 it wraps too
    EXPECT_EQ(clock.timeAtSeconds(-4.0), 2.0);
}

TEST(SceneClock, LoopBackward)
{
    const SceneClock clock(settings(ClockMode::Loop, -1.0), kData);
    EXPECT_EQ(clock.timeAtSeconds(0.0), 2.0);
    EXPECT_EQ(clock.timeAtSeconds(1.0), 5.0);
    EXPECT_EQ(clock.timeAtSeconds(3.0), 3.0);
    EXPECT_EQ(clock.timeAtSeconds(4.0), 2.0);
    EXPECT_EQ(clock.timeAtSeconds(-8.0), 2.0);
    EXPECT_EQ(clock.timeAtSeconds(0.5), 5.5);
}

TEST(SceneClock, LoopFromAStartMidRangeAndOutsideIt)
{
    const SceneClock mid(settings(ClockMode::Loop, 1.0, 5.0), kData);
    EXPECT_EQ(mid.timeAtSeconds(0.0), 5.0);
    EXPECT_EQ(mid.timeAtSeconds(1.0), 2.0);
    EXPECT_EQ(mid.timeAtSeconds(2.5), 3.5);

    // 11 is 9 past begin: 2 periods and 1, so 3; and 1 a second later.
    const SceneClock outside(settings(ClockMode::Loop, 1.0, 11.0), kData);
    EXPECT_EQ(outside.timeAtSeconds(0.0), 3.0);
    EXPECT_EQ(outside.timeAtSeconds(3.0), 2.0);
    const SceneClock below(settings(ClockMode::Loop, 1.0, -3.0), kData);
    EXPECT_EQ(below.timeAtSeconds(0.0), 5.0);
}

TEST(SceneClock, LoopStaysInsideWithAwkwardNumbers)
{
    // 0.1 Myr per frame at 30 fps over [0.3, 1.7]: no value may leave [begin, end).
    ClockSettings s = settings(ClockMode::Loop, 3.0);
    s.beginMyr = 0.3;
    s.endMyr = 1.7;
    const SceneClock clock(s, kData);
    for (int frame = -1000; frame <= 1000; ++frame) {
        const double t = clock.timeAtFrame(frame, 30.0);
        ASSERT_GE(t, 0.3) << frame;
        ASSERT_LE(t, 1.7) << frame;
    }
}

TEST(SceneClock, BouncePingPongs)
{
    const SceneClock clock(settings(ClockMode::Bounce, 1.0), kData);
    const double expected[][2] = {{0, 2},  {1, 3},  {4, 6},  {5, 5},  {7, 3},   {8, 2},  {9, 3},
                                  {12, 6}, {16, 2}, {-1, 3}, {-4, 6}, {800, 2}, {804, 6}};
    for (const auto& [s, t] : expected) EXPECT_EQ(clock.timeAtSeconds(s), t) << s;
}

TEST(SceneClock, BounceBackwardAndMidRange)
{
    // Backward from begin it turns at once: the mirror image of forward.
    const SceneClock backward(settings(ClockMode::Bounce, -1.0), kData);
    EXPECT_EQ(backward.timeAtSeconds(1.0), 3.0);
    EXPECT_EQ(backward.timeAtSeconds(4.0), 6.0);
    EXPECT_EQ(backward.timeAtSeconds(6.0), 4.0);

    const SceneClock mid(settings(ClockMode::Bounce, -2.0, 5.0), kData);
    EXPECT_EQ(mid.timeAtSeconds(0.0), 5.0);
    EXPECT_EQ(mid.timeAtSeconds(1.0), 3.0);
    EXPECT_EQ(mid.timeAtSeconds(1.5), 2.0);
    EXPECT_EQ(mid.timeAtSeconds(2.0), 3.0);
    EXPECT_EQ(mid.timeAtSeconds(3.5), 6.0);
    EXPECT_EQ(mid.timeAtSeconds(4.0), 5.0);
}

TEST(SceneClock, BounceIsContinuous)
{
    // No jump anywhere: neighbouring samples differ by at most rate * step.
    const SceneClock clock(settings(ClockMode::Bounce, 0.7, 4.4), kData);
    double previous = clock.timeAtSeconds(-20.0);
    for (int i = -1999; i <= 2000; ++i) {
        const double t = clock.timeAtSeconds(i * 0.01);
        ASSERT_GE(t, 2.0);
        ASSERT_LE(t, 6.0);
        ASSERT_LE(std::fabs(t - previous), 0.007 + 1e-12) << i;
        previous = t;
    }
}

TEST(SceneClock, ZeroLengthRangeAlwaysGivesBegin)
{
    for (ClockMode mode : {ClockMode::Loop, ClockMode::Once, ClockMode::Bounce}) {
        ClockSettings s = settings(mode, 3.0, 7.0);
        s.beginMyr.reset();
        s.endMyr.reset();
        const SceneClock clock(s, ClockRange{4.0, 4.0});
        for (double sec : {-3.0, 0.0, 0.3, 1e9}) EXPECT_EQ(clock.timeAtSeconds(sec), 4.0) << sec;
        EXPECT_EQ(clock.range().beginMyr, 4.0);
        EXPECT_EQ(clock.range().endMyr, 4.0);
    }
}

TEST(SceneClock, RangeComesFromTheDataWhereNotGiven)
{
    ClockSettings s;
    s.rateMyrPerSecond = 1.0;
    const SceneClock data(s, ClockRange{1.0, 3.0});
    EXPECT_EQ(data.range().beginMyr, 1.0);
    EXPECT_EQ(data.range().endMyr, 3.0);
    EXPECT_EQ(data.timeAtSeconds(0.0), 1.0);
    EXPECT_EQ(data.timeAtSeconds(2.5), 1.5);  // the default mode is loop

    s.beginMyr = 2.0;
    const SceneClock begin(s, ClockRange{1.0, 3.0});
    EXPECT_EQ(begin.range().beginMyr, 2.0);
    EXPECT_EQ(begin.range().endMyr, 3.0);

    s.beginMyr.reset();
    s.endMyr = 2.5;
    const SceneClock end(s, ClockRange{1.0, 3.0});
    EXPECT_EQ(end.range().beginMyr, 1.0);
    EXPECT_EQ(end.range().endMyr, 2.5);
}

TEST(SceneClock, AGivenEndOnTheWrongSideOfTheDataShrinksTheRangeToIt)
{
    ClockSettings s;
    s.rateMyrPerSecond = 1.0;
    s.beginMyr = 5.0;  // after the data's last step
    const SceneClock begin(s, ClockRange{1.0, 3.0});
    EXPECT_EQ(begin.range().beginMyr, 5.0);
    EXPECT_EQ(begin.range().endMyr, 5.0);
    EXPECT_EQ(begin.timeAtSeconds(1.0), 5.0);

    s.beginMyr.reset();
    s.endMyr = 0.5;  // before the data's first step
    const SceneClock end(s, ClockRange{1.0, 3.0});
    EXPECT_EQ(end.range().beginMyr, 0.5);
    EXPECT_EQ(end.range().endMyr, 0.5);

    // Neither given and the data backwards (a caller's bug): empty at the data's begin.
    s.endMyr.reset();
    const SceneClock backwards(s, ClockRange{3.0, 1.0});
    EXPECT_EQ(backwards.range().beginMyr, 3.0);
    EXPECT_EQ(backwards.range().endMyr, 3.0);
}

TEST(SceneClock, FramesAreFrameOverFramesPerSecondSeconds)
{
    const SceneClock clock(settings(ClockMode::Once, 0.5), kData);
    EXPECT_EQ(clock.timeAtFrame(0, 24.0), 2.0);
    EXPECT_EQ(clock.timeAtFrame(48, 24.0), 3.0);  // 2 s at 0.5 Myr/s
    EXPECT_DOUBLE_EQ(clock.timeAtFrame(1, 30.0), 2.0 + 0.5 / 30.0);
    EXPECT_EQ(clock.timeAtFrame(240, 30.0), 6.0);
    EXPECT_EQ(clock.timeAtFrame(10000, 30.0), 6.0);
    // Not > 0: the time of frame 0 rather than an exception in the viewer's update.
    EXPECT_EQ(clock.timeAtFrame(48, 0.0), 2.0);
    EXPECT_EQ(clock.timeAtFrame(48, -24.0), 2.0);
    EXPECT_EQ(clock.timeAtFrame(48, std::nan("")), 2.0);
}

TEST(SceneClock, HugeTimesGiveAnInRangeValue)
{
    const double huge = std::numeric_limits<double>::max();
    for (ClockMode mode : {ClockMode::Loop, ClockMode::Once, ClockMode::Bounce}) {
        const SceneClock clock(settings(mode, huge), kData);
        for (double s : {huge, -huge, std::nan("")}) {
            const double t = clock.timeAtSeconds(s);
            EXPECT_GE(t, 2.0) << int(mode) << " " << s;
            EXPECT_LE(t, 6.0) << int(mode) << " " << s;
        }
    }
    EXPECT_EQ(SceneClock(settings(ClockMode::Once, huge), kData).timeAtSeconds(huge), 6.0);
}

}  // namespace
}  // namespace nebula
