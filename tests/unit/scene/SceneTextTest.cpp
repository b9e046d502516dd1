// Number formatting, message quoting, typo suggestions and the nesting guard.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "scene/SceneText.h"
#include "scene/TomlNestingGuard.h"

namespace nebula {
namespace {

TEST(SceneText, NumbersKeepFloatnessAndRoundTrip)
{
    EXPECT_EQ(formatNumber(128.0), "128.0");
    EXPECT_EQ(formatNumber(0.16), "0.16");
    EXPECT_EQ(formatNumber(-3.0), "-3.0");
    EXPECT_EQ(formatNumber(100000.0), "100000.0");
    EXPECT_EQ(formatNumber(1e-300), "1e-300");
    EXPECT_EQ(formatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
    EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
    for (double v : {0.1, 1.0 / 3.0, 6.02214076e23, -2.5e-7, 4294967295.0})
        EXPECT_EQ(std::stod(formatNumber(v)), v) << formatNumber(v);
    EXPECT_EQ(formatVec3({0.0, -30.0, 0.5}), "[0.0, -30.0, 0.5]");
}

TEST(SceneText, QuotingEscapesAndCuts)
{
    EXPECT_EQ(quoteForMessage("aces"), "\"aces\"");
    EXPECT_EQ(quoteForMessage("a\"b\\c"), "\"a\\\"b\\\\c\"");
    EXPECT_EQ(quoteForMessage(std::string("a\0b\x1b", 4)), "\"a\\x00b\\x1b\"");
    EXPECT_EQ(quoteForMessage("caf\xc3\xa9"), "\"caf\\xc3\\xa9\"");
    EXPECT_EQ(quoteForMessage(std::string(50, 'x'), 10), "\"xxxxxxxxxx\"...");
}

TEST(SceneText, EditDistanceCountsTranspositionsAsOne)
{
    EXPECT_EQ(editDistance("", ""), 0u);
    EXPECT_EQ(editDistance("abc", ""), 3u);
    EXPECT_EQ(editDistance("sizepc", "size_pc"), 1u);
    EXPECT_EQ(editDistance("widht", "width"), 1u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
}

TEST(SceneText, SuggestionsOnlyForLikelyTypos)
{
    const std::vector<std::string> keys = {"width", "height", "steps", "fov_deg", "size_pc"};
    EXPECT_EQ(closestName("widht", keys), "width");
    EXPECT_EQ(closestName("Height", keys), "height");
    EXPECT_EQ(closestName("sizepc", keys), "size_pc");
    EXPECT_EQ(closestName("fov_degrees", keys), "fov_deg");
    EXPECT_EQ(closestName("colour", keys), "");
    EXPECT_EQ(closestName("x", keys), "");
    EXPECT_EQ(closestName(std::string(1000, 'w'), keys), "");
}

TEST(TomlNestingGuard, OrdinaryScenesPass)
{
    EXPECT_EQ(findOverNestedLine("[nebula.generator]\nseed = 1\nv = [1.5, 2.5, 3.5]\n"), 0u);
    EXPECT_EQ(findOverNestedLine("a.b.c = 1979-05-27T07:32:00.999\n"), 0u);
    // Dots inside strings and comments are not keys.
    EXPECT_EQ(
        findOverNestedLine("s = \"" + std::string(1000, '.') + "\"\n# " + std::string(1000, '.') +
                           "\nm = '''\n" + std::string(1000, '.') + "\n'''\n"),
        0u);
    // Many floats on one line have one decimal point each.
    std::string floats = "v = [";
    for (int i = 0; i < 1000; ++i) floats += "1.5, ";
    EXPECT_EQ(findOverNestedLine(floats + "]\n"), 0u);
}

TEST(TomlNestingGuard, DeepKeysAreFoundOnTheirLine)
{
    std::string deep = "[a";
    for (int i = 0; i < 200; ++i) deep += ".a";
    EXPECT_EQ(findOverNestedLine("x = 1\n\n" + deep + "]\n"), 3u);

    std::string quoted = "\"q\"";
    for (int i = 0; i < 200; ++i) quoted += " . \"q\"";
    EXPECT_EQ(findOverNestedLine(quoted + " = 1"), 1u);

    // Digit keys look like numbers, but a token with two dots is no number.
    std::string digits = "1";
    for (int i = 0; i < 200; ++i) digits += ".1";
    EXPECT_EQ(findOverNestedLine(digits + " = 1"), 1u);
}

}  // namespace
}  // namespace nebula
