// The [clock] table, [animation] frames_per_second and [[nebula]] time_offset_myr: values land
// in their structs, absence leaves the clock off, and bad values are errors at their line naming
// the key.

#include <gtest/gtest.h>

#include <string>

#include "SceneTestUtil.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

using test::allErrors;

const std::string kCamera = "[camera]\nposition = [0.0, -10.0, 0.0]\n";

SceneLoadResult load(const std::string& tables)
{
    return loadSceneString(kCamera + tables, "clock.toml");
}

// The first error's "file:line:col: key: message", for checking all of it at once.
std::string firstError(const SceneLoadResult& r)
{
    return r.errors.empty() ? std::string("(no errors)") : r.errors[0].format();
}

TEST(ClockTable, AbsentTableLeavesTheClockOff)
{
    const SceneLoadResult r = load("");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_FALSE(r.scene.clock.present);
    EXPECT_DOUBLE_EQ(r.scene.clock.rateMyrPerSecond, 0.0);
    EXPECT_DOUBLE_EQ(r.scene.animation.framesPerSecond, 30.0);
}

TEST(ClockTable, DefaultsAreAStoppedLoopOverTheData)
{
    const SceneLoadResult r = load("[clock]\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const ClockSettings& c = r.scene.clock;
    EXPECT_TRUE(c.present);
    EXPECT_FALSE(c.startMyr.has_value());
    EXPECT_DOUBLE_EQ(c.rateMyrPerSecond, 0.0);
    EXPECT_EQ(c.mode, ClockMode::Loop);
    EXPECT_FALSE(c.beginMyr.has_value());
    EXPECT_FALSE(c.endMyr.has_value());
}

TEST(ClockTable, EveryKeyIsStored)
{
    const SceneLoadResult r = load(
        "[animation]\nframes = 120\nframes_per_second = 24\n"
        "[clock]\nstart_myr = 1.5\nrate_myr_per_s = -0.25\nmode = \"bounce\"\nbegin_myr = 0.5\n"
        "end_myr = 3\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const ClockSettings& c = r.scene.clock;
    EXPECT_TRUE(c.present);
    ASSERT_TRUE(c.startMyr.has_value());
    EXPECT_DOUBLE_EQ(*c.startMyr, 1.5);
    EXPECT_DOUBLE_EQ(c.rateMyrPerSecond, -0.25);
    EXPECT_EQ(c.mode, ClockMode::Bounce);
    ASSERT_TRUE(c.beginMyr.has_value());
    EXPECT_DOUBLE_EQ(*c.beginMyr, 0.5);
    ASSERT_TRUE(c.endMyr.has_value());
    EXPECT_DOUBLE_EQ(*c.endMyr, 3.0);  // an integer is accepted for a number
    EXPECT_DOUBLE_EQ(r.scene.animation.framesPerSecond, 24.0);
}

TEST(ClockTable, EachModeIsRead)
{
    const std::pair<const char*, ClockMode> modes[] = {
        {"loop", ClockMode::Loop}, {"once", ClockMode::Once}, {"bounce", ClockMode::Bounce}};
    for (const auto& [name, mode] : modes) {
        const SceneLoadResult r = load(std::string("[clock]\nmode = \"") + name + "\"\n");
        ASSERT_TRUE(r.ok()) << name << "\n" << allErrors(r);
        EXPECT_EQ(r.scene.clock.mode, mode) << name;
    }
}

TEST(ClockTable, OnlyOneEndOfTheRangeMayBeGiven)
{
    const SceneLoadResult begin = load("[clock]\nbegin_myr = 2.0\n");
    ASSERT_TRUE(begin.ok()) << allErrors(begin);
    EXPECT_TRUE(begin.scene.clock.beginMyr.has_value());
    EXPECT_FALSE(begin.scene.clock.endMyr.has_value());
    const SceneLoadResult end = load("[clock]\nend_myr = -2.0\n");
    ASSERT_TRUE(end.ok()) << allErrors(end);
    EXPECT_FALSE(end.scene.clock.beginMyr.has_value());
    EXPECT_TRUE(end.scene.clock.endMyr.has_value());
}

TEST(ClockTable, TimeOffsetIsPerNebula)
{
    const SceneLoadResult r = load(
        "[[nebula]]\nname = \"young\"\n[[nebula]]\nname = \"old\"\ntime_offset_myr = 2.5\n"
        "[[nebula]]\nname = \"earlier\"\ntime_offset_myr = -1\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    ASSERT_EQ(r.scene.nebulae.size(), 3u);
    EXPECT_DOUBLE_EQ(r.scene.nebulae[0].timeOffsetMyr, 0.0);
    EXPECT_DOUBLE_EQ(r.scene.nebulae[1].timeOffsetMyr, 2.5);
    EXPECT_DOUBLE_EQ(r.scene.nebulae[2].timeOffsetMyr, -1.0);
}

TEST(ClockTable, BadValuesNameTheKeyAndLine)
{
    struct Case {
        std::string tables, error;
    };
    // Lines: 1-2 are [camera], 3 the table header, 4 the key.
    const Case cases[] = {
        {"[clock]\nrate_myr_per_s = \"fast\"\n",
         "clock.toml:4:18: clock.rate_myr_per_s: expected a finite number, got a string "
         "(\"fast\")"},
        {"[clock]\nrate_myr_per_s = inf\n",
         "clock.toml:4:18: clock.rate_myr_per_s: expected a finite number, got inf"},
        {"[clock]\nstart_myr = nan\n",
         "clock.toml:4:13: clock.start_myr: expected a finite number, got nan"},
        {"[clock]\nbegin_myr = true\n",
         "clock.toml:4:13: clock.begin_myr: expected a finite number, got a boolean (true)"},
        {"[clock]\nend_myr = [1.0]\n",
         "clock.toml:4:11: clock.end_myr: expected a finite number, got an array of 1 value"},
        {"[clock]\nmode = \"loops\"\n",
         "clock.toml:4:8: clock.mode: expected one of \"loop\", \"once\", \"bounce\", got "
         "\"loops\"; did you mean \"loop\"?"},
        {"[clock]\nmode = \"pingpong\"\n",
         "clock.toml:4:8: clock.mode: expected one of \"loop\", \"once\", \"bounce\", got "
         "\"pingpong\""},
        {"[animation]\nframes_per_second = 0\n",
         "clock.toml:4:21: animation.frames_per_second: expected a number > 0 and <= 1000, got 0"},
        {"[animation]\nframes_per_second = -24.0\n",
         "clock.toml:4:21: animation.frames_per_second: expected a number > 0 and <= 1000, got "
         "-24.0"},
        {"[animation]\nframes_per_second = 1000.5\n",
         "clock.toml:4:21: animation.frames_per_second: expected a number > 0 and <= 1000, got "
         "1000.5"},
        {"[[nebula]]\ntime_offset_myr = \"2 Myr\"\nname = \"n\"\n",
         "clock.toml:4:19: nebula[0].time_offset_myr: expected a finite number, got a string "
         "(\"2 Myr\")"},
    };
    for (const Case& c : cases) {
        const SceneLoadResult r = load(c.tables);
        ASSERT_EQ(r.errors.size(), 1u) << c.tables << allErrors(r);
        EXPECT_EQ(firstError(r), c.error) << c.tables;
    }
}

TEST(ClockTable, FramesPerSecondUpToTheLimitIsAccepted)
{
    const SceneLoadResult r = load("[animation]\nframes_per_second = 1000\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_DOUBLE_EQ(r.scene.animation.framesPerSecond, 1000.0);
}

TEST(ClockTable, EndMustComeAfterBegin)
{
    const SceneLoadResult later = load("[clock]\nbegin_myr = 5.0\nend_myr = 3.0\n");
    ASSERT_EQ(later.errors.size(), 1u) << allErrors(later);
    EXPECT_EQ(firstError(later),
              "clock.toml:4:13: clock.begin_myr: expected begin_myr < end_myr, got 5.0 >= 3.0");

    // An empty range has nothing to play: refused as well.
    const SceneLoadResult equal = load("[clock]\nend_myr = 2.0\nbegin_myr = 2.0\n");
    ASSERT_EQ(equal.errors.size(), 1u) << allErrors(equal);
    EXPECT_EQ(equal.errors[0].keyPath, "clock.begin_myr");
    EXPECT_EQ(equal.errors[0].line, 5);
    EXPECT_NE(equal.errors[0].message.find("expected begin_myr < end_myr, got 2.0 >= 2.0"),
              std::string::npos)
        << allErrors(equal);
}

TEST(ClockTable, ARefusedEndIsNotReportedTwice)
{
    const SceneLoadResult r = load("[clock]\nbegin_myr = 5.0\nend_myr = \"3\"\n");
    ASSERT_EQ(r.errors.size(), 1u) << allErrors(r);
    EXPECT_EQ(r.errors[0].keyPath, "clock.end_myr");
}

TEST(ClockTable, UnknownKeysGetASuggestion)
{
    const SceneLoadResult r = load("[clock]\nrate_myr_per_sec = 1.0\n");
    ASSERT_EQ(r.errors.size(), 1u) << allErrors(r);
    EXPECT_EQ(firstError(r),
              "clock.toml:4:1: clock.rate_myr_per_sec: unknown key 'rate_myr_per_sec' in "
              "[clock]; did you mean 'rate_myr_per_s'?");

    const SceneLoadResult typo = load("[clock]\nstrat_myr = 1.0\n");
    ASSERT_EQ(typo.errors.size(), 1u) << allErrors(typo);
    EXPECT_NE(typo.errors[0].message.find("did you mean 'start_myr'?"), std::string::npos)
        << allErrors(typo);

    // The key of another table is pointed there.
    const SceneLoadResult elsewhere = load("[clock]\nframes_per_second = 24\n");
    ASSERT_EQ(elsewhere.errors.size(), 1u) << allErrors(elsewhere);
    EXPECT_NE(elsewhere.errors[0].message.find("unknown key 'frames_per_second' in [clock]"),
              std::string::npos)
        << allErrors(elsewhere);
    EXPECT_NE(elsewhere.errors[0].message.find("it belongs in [animation]"), std::string::npos)
        << allErrors(elsewhere);
}

TEST(ClockTable, MisspelledTableGetsASuggestion)
{
    const SceneLoadResult r = load("[clok]\nrate_myr_per_s = 1.0\n");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.errors[0].message.find("unknown table [clok] at top level; did you mean [clock]?"),
              std::string::npos)
        << allErrors(r);
}

TEST(ClockTable, NotATableIsAnError)
{
    const SceneLoadResult r = loadSceneString("clock = 1.0\n" + kCamera, "clock.toml");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.errors[0].message.find("expected a table [clock]"), std::string::npos)
        << allErrors(r);
}

TEST(ClockSummary, ShowsTheClockAndTheOffsets)
{
    const SceneLoadResult r = load(
        "[animation]\nframes_per_second = 25\n"
        "[clock]\nrate_myr_per_s = -0.5\nmode = \"bounce\"\nbegin_myr = 1.0\n"
        "[[nebula]]\nname = \"young\"\n[[nebula]]\nname = \"old\"\ntime_offset_myr = 2.5\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const std::string summary = describeScene(r.scene);
    EXPECT_NE(summary.find("clock: bounce, -0.5 Myr/s (-0.02 Myr per frame at 25 frames/s), "
                           "from the range's begin, over 1 Myr .. last time step\n"),
              std::string::npos)
        << summary;
    EXPECT_NE(summary.find("time offset +2.5 Myr"), std::string::npos) << summary;
    // Only the nebula that has one shows an offset.
    EXPECT_EQ(summary.find("time offset"), summary.rfind("time offset")) << summary;
}

TEST(ClockSummary, NoClockLineWithoutTheTable)
{
    const SceneLoadResult r = load("[[nebula]]\nname = \"n\"\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const std::string summary = describeScene(r.scene);
    EXPECT_EQ(summary.find("clock:"), std::string::npos) << summary;
    EXPECT_EQ(summary.find("time offset"), std::string::npos) << summary;
}

}  // namespace
}  // namespace nebula
