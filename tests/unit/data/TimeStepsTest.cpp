// bracketTime and stepTimesMyr: the ends, exact steps, points between steps with their blend,
// uneven spacing against a linear search, and refused input.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "data/TimeSteps.h"

namespace nebula {
namespace {

void expectBracket(const TimeBracket& b, int lower, int upper, double blend)
{
    EXPECT_EQ(b.lower, lower);
    EXPECT_EQ(b.upper, upper);
    EXPECT_DOUBLE_EQ(b.blend, blend);
}

const std::vector<double> kTimes = {0.0, 0.5, 1.0, 2.0, 4.0};

TEST(BracketTime, AtOrBeyondTheEndsIsTheEndStepAlone)
{
    expectBracket(bracketTime(kTimes, 0.0), 0, 0, 0.0);
    expectBracket(bracketTime(kTimes, -3.0), 0, 0, 0.0);
    expectBracket(bracketTime(kTimes, -std::numeric_limits<double>::infinity()), 0, 0, 0.0);
    expectBracket(bracketTime(kTimes, 4.0), 4, 4, 0.0);
    expectBracket(bracketTime(kTimes, 1e300), 4, 4, 0.0);
    expectBracket(bracketTime(kTimes, std::numeric_limits<double>::infinity()), 4, 4, 0.0);
}

TEST(BracketTime, ExactlyOnAStepIsThatStepAlone)
{
    for (int k = 0; k < int(kTimes.size()); ++k)
        expectBracket(bracketTime(kTimes, kTimes[size_t(k)]), k, k, 0.0);
}

TEST(BracketTime, BetweenStepsBlendsLinearly)
{
    expectBracket(bracketTime(kTimes, 0.25), 0, 1, 0.5);
    expectBracket(bracketTime(kTimes, 0.75), 1, 2, 0.5);
    expectBracket(bracketTime(kTimes, 1.5), 2, 3, 0.5);
    expectBracket(bracketTime(kTimes, 3.0), 3, 4, 0.5);
    expectBracket(bracketTime(kTimes, 2.5), 3, 4, 0.25);
    expectBracket(bracketTime(kTimes, 3.5), 3, 4, 0.75);
    expectBracket(bracketTime(kTimes, 0.1), 0, 1, 0.2);
}

TEST(BracketTime, BlendIsStrictlyInsideJustNextToAStep)
{
    const double justAfter = std::nextafter(1.0, 2.0), justBefore = std::nextafter(2.0, 1.0);
    const TimeBracket after = bracketTime(kTimes, justAfter);
    EXPECT_EQ(after.lower, 2);
    EXPECT_EQ(after.upper, 3);
    EXPECT_GT(after.blend, 0.0);
    EXPECT_LT(after.blend, 1e-15);
    const TimeBracket before = bracketTime(kTimes, justBefore);
    EXPECT_EQ(before.lower, 2);
    EXPECT_EQ(before.upper, 3);
    EXPECT_LT(before.blend, 1.0);
    EXPECT_GT(before.blend, 1.0 - 1e-15);
}

TEST(BracketTime, SingleStepIsAlwaysThatStep)
{
    const std::vector<double> one = {3.0};
    for (double t : {-1.0, 3.0, 7.0}) expectBracket(bracketTime(one, t), 0, 0, 0.0);
}

TEST(BracketTime, AgreesWithALinearSearchOnUnevenSteps)
{
    std::vector<double> times;
    double t = -2.0;
    for (int k = 0; k < 97; ++k) {
        times.push_back(t);
        t += 0.01 + 0.3 * std::fabs(std::sin(k * 1.7));
    }
    for (int i = 0; i <= 4000; ++i) {
        const double q = -3.0 + i * (times.back() + 4.0) / 4000.0;
        const TimeBracket b = bracketTime(times, q);
        // Reconstructing t from the bracket is exact up to rounding: eq. 3.2 on the times.
        const double back =
            (1.0 - b.blend) * times[size_t(b.lower)] + b.blend * times[size_t(b.upper)];
        if (q <= times.front()) {
            ASSERT_EQ(b.upper, 0) << q;
        } else if (q >= times.back()) {
            ASSERT_EQ(b.lower, int(times.size()) - 1) << q;
        } else {
            ASSERT_LE(times[size_t(b.lower)], q) << q;
            ASSERT_GT(times[size_t(b.lower) + 1], q) << q;
            ASSERT_NEAR(back, q, 1e-12) << q;
            ASSERT_EQ(b.upper, b.blend > 0.0 ? b.lower + 1 : b.lower) << q;
        }
    }
}

TEST(BracketTime, RefusesBadInput)
{
    const double nan = std::nan("");
    EXPECT_THROW(bracketTime({}, 0.0), std::invalid_argument);
    EXPECT_THROW(bracketTime({0.0, 1.0, 1.0}, 0.5), std::invalid_argument);
    EXPECT_THROW(bracketTime({0.0, 2.0, 1.0}, 0.5), std::invalid_argument);
    EXPECT_THROW(bracketTime({0.0, nan, 1.0}, 0.5), std::invalid_argument);
    EXPECT_THROW(bracketTime({0.0, std::numeric_limits<double>::infinity()}, 0.5),
                 std::invalid_argument);
    EXPECT_THROW(bracketTime(kTimes, nan), std::invalid_argument);
}

TEST(StepTimes, FileTimesWhenGiven)
{
    const std::vector<double> file = {0.1, 0.2, 0.7};
    EXPECT_EQ(stepTimesMyr(file, 3), file);
}

TEST(StepTimes, StepKAtKMyrOtherwise)
{
    EXPECT_EQ(stepTimesMyr({}, 1), std::vector<double>({0.0}));
    EXPECT_EQ(stepTimesMyr({}, 4), std::vector<double>({0.0, 1.0, 2.0, 3.0}));
}

TEST(StepTimes, RefusesBadInput)
{
    EXPECT_THROW(stepTimesMyr({}, 0), std::invalid_argument);
    EXPECT_THROW(stepTimesMyr({0.0}, 0), std::invalid_argument);
    EXPECT_THROW(stepTimesMyr({0.0, 1.0}, 3), std::invalid_argument);  // not one per step
    EXPECT_THROW(stepTimesMyr({1.0, 0.0}, 2), std::invalid_argument);
    EXPECT_THROW(stepTimesMyr({0.0, std::nan("")}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace nebula
