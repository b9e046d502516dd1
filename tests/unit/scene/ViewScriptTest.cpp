// `nebula view --script` (scene/ViewScript.h): events read with their times, lines and values;
// every malformed line refused with the file, line and what was expected.

#include <gtest/gtest.h>

#include "data/InputError.h"
#include "scene/ViewScript.h"

namespace nebula {
namespace {

TEST(ViewScript, ReadsEveryAction)
{
    const std::vector<ViewScriptEvent> events = parseViewScript(
        "# a comment\n"
        "0 select Horsehead Nebula\n"
        "0.5 keydown w   # held\n"
        "1.5 keyup w\n"
        "1.5 key page_up\n"
        "2 click 240 192\n"
        "2.5 drag 100 100 140 100\n"
        "\n"
        "3 set render.exposure 1.5\n"
        "3 set nebula.dust.albedo 0.45\n"
        "3 set nebula.star[1].offset_pc -3 0.5 1\n"
        "3 set render.tone_map reinhard\n"
        "3 set labels false\n"
        "3.2 goto M42\n"
        "3.5 wait\n"
        "4 screenshot\n"
        "4 save\n"
        "5 quit\n",
        "s.txt");
    ASSERT_EQ(events.size(), 16u);
    EXPECT_EQ(events[0].action, ViewScriptAction::Select);
    EXPECT_EQ(events[0].name, "Horsehead Nebula");
    EXPECT_EQ(events[0].line, 2);
    EXPECT_EQ(events[1].action, ViewScriptAction::KeyDown);
    EXPECT_EQ(events[1].name, "w");
    EXPECT_EQ(events[1].timeSeconds, 0.5);
    EXPECT_EQ(events[3].name, "page_up");
    EXPECT_EQ(events[4].numbers, (std::vector<double>{240, 192}));
    EXPECT_EQ(events[5].numbers.size(), 4u);
    EXPECT_EQ(events[6].name, "render.exposure");
    EXPECT_EQ(events[6].numbers, std::vector<double>{1.5});
    EXPECT_EQ(events[7].numbers, std::vector<double>{0.45});
    EXPECT_EQ(events[8].name, "nebula.star.offset_pc");
    EXPECT_EQ(events[8].starIndex, 1);
    EXPECT_EQ(events[8].numbers, (std::vector<double>{-3, 0.5, 1}));
    EXPECT_EQ(events[9].text, "reinhard");
    EXPECT_EQ(events[10].text, "false");
    EXPECT_EQ(events[11].action, ViewScriptAction::GoTo);
    EXPECT_EQ(events[15].action, ViewScriptAction::Quit);
    EXPECT_EQ(events[15].line, 18);
}

std::string errorOf(const std::string& text)
{
    try {
        parseViewScript(text, "s.txt");
    } catch (const InputError& e) {
        return e.what();
    }
    return "(accepted)";
}

TEST(ViewScript, RefusesMalformedLinesNamingTheLine)
{
    EXPECT_EQ(errorOf("1 quit\n0.5 quit\n"), "s.txt:2: times must not decrease: 0.5 after 1.0");
    EXPECT_EQ(errorOf("x quit\n"), "s.txt:1: expected a time in seconds >= 0 first, got \"x\"");
    EXPECT_EQ(errorOf("-1 quit\n"), "s.txt:1: expected a time in seconds >= 0 first, got \"-1\"");
    EXPECT_EQ(errorOf("nan quit\n"), "s.txt:1: expected a time in seconds >= 0 first, got \"nan\"");
    EXPECT_EQ(errorOf("1\n"), "s.txt:1: expected an action after the time");
    EXPECT_EQ(errorOf("1 qiut\n"), "s.txt:1: unknown action \"qiut\" (did you mean \"quit\"?)");
    EXPECT_NE(errorOf("1 key ctrl\n").find("s.txt:1: key: unknown key \"ctrl\""),
              std::string::npos);
    EXPECT_EQ(errorOf("1 click 10\n"), "s.txt:1: click: expected 2 numbers, got 1 words");
    EXPECT_EQ(errorOf("1 click 10 -4\n"),
              "s.txt:1: click: expected window pixels (0 to 65535), got \"-4\"");
    EXPECT_EQ(errorOf("1 quit now\n"), "s.txt:1: quit: expected nothing after it, got 1 words");
    EXPECT_NE(errorOf("1 set nebula.size_pc 3\n").find("is not on the panel"), std::string::npos);
    EXPECT_NE(errorOf("1 set nebula.star.offset_pc 1 2 3\n").find("say which star"),
              std::string::npos);
    EXPECT_EQ(errorOf("1 set nebula.dust.albedo 2\n"),
              "s.txt:1: set nebula.dust.albedo: expected a number from 0.01 to 1, got 2");
    EXPECT_EQ(errorOf("1 set render.band_exposure 1 2\n"),
              "s.txt:1: set render.band_exposure: expected 3 numbers, got 2");
    EXPECT_NE(errorOf("1 set render.tone_map sepia\n")
                  .find("s.txt:1: set render.tone_map: expected one of"),
              std::string::npos);
    EXPECT_EQ(errorOf("1 set render.steps 2.5\n").substr(0, 31), "s.txt:1: set render.steps: expe");
    EXPECT_EQ(errorOf("1 set labels maybe\n"), "s.txt:1: set labels: expected true or false");
}

}  // namespace
}  // namespace nebula
