// Stellarium's western sky culture as shipped (catalogs/stellarium/skycultures/western, fetched
// by tools/fetch-stellarium-data): Orion's figure and names; and damaged files reported by line
// or refused naming the file.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "data/SkyCulture.h"

namespace nebula {
namespace {

std::string folderWith(const std::string& name, const std::string& lines)
{
    const std::string dir = std::string(NEBULA_TEST_OUTPUT_DIR) + "/sky_culture_" + name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/constellationship.fab") << lines;
    return dir;
}

TEST(SkyCulture, TheWesternConstellations)
{
    const std::string dir =
        std::string(NEBULA_TESTS_DIR) + "/../catalogs/stellarium/skycultures/western";
    if (!std::filesystem::exists(dir + "/constellationship.fab"))
        GTEST_SKIP() << dir << " missing: run tools/fetch-stellarium-data";
    const SkyCultureLoad load = loadSkyCulture(dir);
    ASSERT_TRUE(load.ok) << load.error;
    EXPECT_EQ(load.culture.stats.rowsRejected, 0u) << load.culture.stats.summary();
    EXPECT_EQ(load.culture.constellations.size(), 88u);  // the IAU's 88
    const Constellation* orion = nullptr;
    for (const Constellation& c : load.culture.constellations)
        if (c.abbreviation == "Ori") orion = &c;
    ASSERT_NE(orion, nullptr);
    EXPECT_EQ(orion->name, "Orion");
    // Betelgeuse (HIP 27989) and Bellatrix (25336) are both in the figure.
    bool betelgeuse = false, bellatrix = false;
    for (const auto& [a, b] : orion->segments) {
        betelgeuse = betelgeuse || a == 27989 || b == 27989;
        bellatrix = bellatrix || a == 25336 || b == 25336;
    }
    EXPECT_TRUE(betelgeuse);
    EXPECT_TRUE(bellatrix);
    EXPECT_EQ(load.culture.starNames.at(27989), "Betelgeuse");
    EXPECT_EQ(load.culture.starNames.at(32349), "Sirius");
}

TEST(SkyCulture, BadLinesAreReportedAndSkipped)
{
    const std::string dir = folderWith("bad_lines",
                                       "Ori 1 27989 25336\n"
                                       "Xyz 2 1 2 3\n"
                                       "Abc 1 0 5\n"
                                       "Def 99999999 1 2\n"
                                       "Ghi 1 1 x\n"
                                       "\n"
                                       "Uma 1 1 2\n");
    const SkyCultureLoad load = loadSkyCulture(dir);
    ASSERT_TRUE(load.ok) << load.error;
    EXPECT_EQ(load.culture.constellations.size(), 2u);
    const std::string summary = load.culture.stats.summary();
    EXPECT_EQ(load.culture.stats.rowsRejected, 4u) << summary;
    EXPECT_NE(summary.find(":2: expected 4 HIP numbers for 2 segments, got 3"), std::string::npos)
        << summary;
    EXPECT_NE(summary.find(":3: segment 1"), std::string::npos) << summary;
    EXPECT_NE(summary.find(":4: expected an abbreviation and a segment count"), std::string::npos)
        << summary;
}

TEST(SkyCulture, AnUnusableFileIsRefusedNamingIt)
{
    for (const std::string& text :
         {std::string(""), std::string("only junk\n"), std::string("Ori 1 1\0 2\n", 11)}) {
        const std::string dir = folderWith("unusable", text);
        const SkyCultureLoad load = loadSkyCulture(dir);
        EXPECT_FALSE(load.ok);
        EXPECT_NE(load.error.find(dir + "/constellationship.fab"), std::string::npos) << load.error;
    }
    const SkyCultureLoad missing = loadSkyCulture("/nonexistent/culture");
    EXPECT_FALSE(missing.ok);
    EXPECT_NE(missing.error.find("/nonexistent/culture/constellationship.fab"), std::string::npos);
}

}  // namespace
}  // namespace nebula
