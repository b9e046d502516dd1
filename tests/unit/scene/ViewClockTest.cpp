// The viewer's animation time (scene/ViewClock.h): play, pause, rates, reversing and steps.

#include <gtest/gtest.h>

#include "scene/ViewClock.h"

namespace nebula {
namespace {

TEST(ViewClock, PlaysAtItsRateAndPauses)
{
    ViewClock clock(30.0);
    EXPECT_TRUE(clock.playing());
    clock.advance(0.5);
    EXPECT_EQ(clock.frame(), 15);
    clock.faster();
    clock.advance(0.5);  // at x2: one more second of animation
    EXPECT_EQ(clock.frame(), 45);
    clock.togglePlay();
    clock.advance(10.0);
    EXPECT_EQ(clock.frame(), 45);
    clock.togglePlay();
    clock.slower();
    clock.slower();  // x0.5
    clock.advance(1.0);
    EXPECT_EQ(clock.frame(), 60);
}

TEST(ViewClock, ReversesStepsAndStopsAtTheStart)
{
    ViewClock clock(10.0);
    clock.advance(1.0);
    clock.reverse();
    clock.advance(0.4);
    EXPECT_EQ(clock.frame(), 6);
    clock.advance(5.0);  // not before frame 0
    EXPECT_EQ(clock.frame(), 0);
    EXPECT_EQ(clock.seconds(), 0.0);
    clock.step(3);
    EXPECT_FALSE(clock.playing());
    EXPECT_EQ(clock.frame(), 3);
    clock.step(-5);
    EXPECT_EQ(clock.frame(), 0);
}

TEST(ViewClock, RatesStayWithinTheirBounds)
{
    ViewClock clock(24.0);
    for (int i = 0; i < 20; ++i) clock.faster();
    EXPECT_EQ(clock.rate(), ViewClock::kMaxRate);
    clock.reverse();
    for (int i = 0; i < 40; ++i) clock.slower();
    EXPECT_EQ(clock.rate(), -1.0 / ViewClock::kMaxRate);
}

}  // namespace
}  // namespace nebula
