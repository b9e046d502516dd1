// Stellarium's deep-sky photographs (data/NebulaPhotographs.h): textures.json read by the lenient
// JSON reader, damaged and hostile copies refused with file, line and column; the sky <-> pixel
// map exact at the corners and invertible; image names matched to catalogue ids; and, on the
// real files (after tools/fetch-stellarium-data), every photograph valid, the famous nebulae
// found, and the orientation of m42.png checked against where the Trapezium really is.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "data/NebulaCatalog.h"
#include "data/NebulaPhotographs.h"
#include "data/PngCheck.h"
#include "data/PngImage.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;

const std::string kRealFolder = std::string(NEBULA_TESTS_DIR) + "/../catalogs/stellarium/nebulae";
const std::string kRealJson = kRealFolder + "/textures.json";
const char* const kFetchHint =
    "catalogs/stellarium/nebulae/textures.json missing: run tools/fetch-stellarium-data";

std::string writeFixture(const std::string& name, const std::string& text)
{
    const std::string dir = std::string(NEBULA_TEST_OUTPUT_DIR) + "/photographs_" + name;
    fs::create_directories(dir);
    const std::string path = dir + "/textures.json";
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// One subTiles entry with the given worldCoords (and the usual textureCoords).
std::string entry(const std::string& image, const std::string& world,
                  const std::string& texture = "[[[0,0], [1,0], [1,1], [0,1]]]")
{
    return "\t{\n\t\t\"imageCredits\" : {\"short\" : \"Someone\"},\n\t\t\"imageUrl\" : \"" + image +
           "\",\n\t\t\"worldCoords\" : " + world + ",\n\t\t\"textureCoords\" : " + texture +
           ",\n\t\t\"minResolution\" : 0.2,\n\t\t\"maxBrightness\" : 13.5\n\t}";
}

std::string document(const std::vector<std::string>& entries)
{
    std::string s =
        "{\n\t\"shortName\": \"Nebulae\",\n\t\"minResolution\" : 0.05,\n\t\"subTiles\" : [\n";
    for (std::size_t i = 0; i < entries.size(); ++i)
        s += entries[i] + (i + 1 < entries.size() ? ",\n" : "\n");
    return s + "\t]\n}\n";
}

// As Stellarium writes it: numbers with a bare '.', a negative RA, "Short", tabs, two quads.
const std::string kGood = R"({
	"shortName": "Nebulae",
	"minResolution" : 0.05,
	"alphaBlend" : true,
	"subTiles" : [
	{
		"imageCredits" : {"Short": "Starhopper", "infoUrl": "https://commons.wikimedia.org/wiki/File:M002.jpg"},
		"imageUrl" : "m2.png",
		"worldCoords" : [[[323.4989,-.9794], [323.22,-.9794], [323.2201,-.6994], [323.499,-.6994]]],
		"textureCoords" : [[[0,0], [1,0], [1,1], [0,1]]],
		"minResolution" : .5,
		"maxBrightness" : 13.9
	},
	{
		"imageCredits": {"short" : "Grasslands Observatory \"3 towers\" \u00e9"},
		"imageUrl" : "m6.png",
		"worldCoords" :	[[[-94.6498, -32.5023], [-95.2120, -32.5211], [-95.2327, -32.0470], [-94.6735, -32.0283]],
		                 [[1, 1], [2, 1], [2, 2], [1, 2]]],
		"textureCoords" : [[[0,0], [1,0], [1,1], [0,1]], [[0,0], [1,0], [1,1], [0,1]]],
		"minResolution" : 0.4746226417,
		"birthJD": 2106215.0
	}
	]
}
)";

NebulaPhotographsLoad loadText(const std::string& name, const std::string& text,
                               const JsonLimits& limits = {})
{
    return loadNebulaPhotographs(writeFixture(name, text), limits);
}

// ---- reading -----------------------------------------------------------------------------------

TEST(NebulaPhotographs, ReadsStellariumsDialect)
{
    const NebulaPhotographsLoad load = loadText("good", kGood);
    ASSERT_TRUE(load.ok) << load.error;
    EXPECT_EQ(load.set.stats.rowsRejected, 0u) << load.set.stats.summary();
    ASSERT_EQ(load.set.photographs.size(), 2u);
    const Photograph& m2 = load.set.photographs[0];
    EXPECT_EQ(m2.imageFile, "m2.png");
    EXPECT_EQ(m2.credit.text, "Starhopper");  // spelled "Short"
    EXPECT_EQ(m2.credit.infoUrl, "https://commons.wikimedia.org/wiki/File:M002.jpg");
    EXPECT_DOUBLE_EQ(m2.corners[0].raDeg, 323.4989);
    EXPECT_DOUBLE_EQ(m2.corners[0].decDeg, -0.9794);
    EXPECT_DOUBLE_EQ(m2.corners[2].decDeg, -0.6994);
    EXPECT_EQ(m2.textureCoords[2], glm::dvec2(1, 1));
    EXPECT_DOUBLE_EQ(m2.minResolution, 0.5);
    EXPECT_TRUE(m2.hasMaxBrightness);
    EXPECT_DOUBLE_EQ(m2.maxBrightness, 13.9);
    EXPECT_EQ(m2.index, 0u);
    EXPECT_EQ(m2.line, 6u);
    EXPECT_EQ(m2.extraQuads, 0u);

    const Photograph& m6 = load.set.photographs[1];
    EXPECT_EQ(m6.credit.text, "Grasslands Observatory \"3 towers\" \xc3\xa9");
    EXPECT_EQ(m6.credit.infoUrl, "");
    EXPECT_NEAR(m6.corners[0].raDeg, 360.0 - 94.6498, 1e-12);  // wrapped into [0, 360)
    EXPECT_FALSE(m6.hasMaxBrightness);
    EXPECT_EQ(m6.extraQuads, 1u);  // the second quad is counted, not used
    EXPECT_EQ(load.set.imagePath(m6), fs::path(load.set.source).parent_path().string() + "/m6.png");
    EXPECT_EQ(load.set.find("m6.png"), &m6);
}

// Whole-file problems: the message names the file, line and column and what was expected.
TEST(NebulaPhotographs, DamagedFilesAreRefusedWithTheirPlace)
{
    struct Case {
        const char* name;
        std::string text;
        std::string expected;
    };
    const std::string truncated = kGood.substr(0, kGood.find("[323.22"));
    const std::vector<Case> cases = {
        {"truncated", truncated, ":9:40: expected a value, found the end of the file"},
        {"truncated_in_object", "{\"subTiles\" : [ {\"imageUrl\" : \"m1.png\"",
         ":1:39: expected ',' or '}' to close the object opened at 1:17, found the end of the "
         "file"},
        {"unterminated_string", "{\n  \"subTiles\" : [\n  { \"imageUrl\" : \"m42.png,\n  }]}\n",
         ":3:27: unterminated string (opened at 3:18): expected '\"', found the end of the line"},
        {"bad_number", "{\"subTiles\" : [{\"worldCoords\" : [[[83.1.2, -5]]]}]}",
         ":1:36: expected a number, found '83.1.2'"},
        {"bad_number_letters", "{\"subTiles\" : [{\"minResolution\" : 1e5x}]}",
         ":1:35: expected a number, found '1e5x'"},
        {"overflowing_number", "{\"subTiles\" : [{\"minResolution\" : 1e999}]}",
         ":1:35: expected a finite number, found '1e999'"},
        {"no_subtiles", "{\"shortName\" : \"x\"}",
         ":1:1: expected \"subTiles\", an array of photographs"},
        {"subtiles_not_array", "{\"subTiles\" : 3}",
         ":1:15: expected \"subTiles\", an array of photographs, found a number"},
        {"not_object", "[1, 2]", ":1:1: expected an object with \"subTiles\", found an array"},
        {"junk_after", "{\"subTiles\" : []} x",
         ":1:19: expected the end of the file after the value, found 'x'"},
        {"bad_escape", "{\"subTiles\" : [], \"a\" : \"\\q\"}", ":1:27: expected an escape"},
        {"nul", std::string("{\"subTiles\" : [], \"a\" : \"\0\"}", 28),
         ":1:26: expected text or '\"'"},
        {"deep_nesting",
         "{\"subTiles\" : " + std::string(100000, '[') + std::string(100000, ']') + "}",
         ":1:46: nesting deeper than 32 levels"},
        {"bare_word", "{\"subTiles\" : [nan]}", ":1:16: expected a value"},
        {"empty", "", ":1:1: expected a value"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const NebulaPhotographsLoad load = loadText(c.name, c.text);
        EXPECT_FALSE(load.ok);
        EXPECT_NE(load.error.find("photographs_" + std::string(c.name) + "/textures.json"),
                  std::string::npos)
            << load.error;
        EXPECT_NE(load.error.find(c.expected), std::string::npos) << load.error;
    }
}

TEST(NebulaPhotographs, HugeFilesAreRefusedBeforeReading)
{
    // 9 MiB of blanks, over the 8 MiB limit: refused by its size, not parsed.
    const NebulaPhotographsLoad load = loadText("huge", std::string(9u << 20, ' '));
    EXPECT_FALSE(load.ok);
    EXPECT_NE(load.error.find("over the limit of 8388608 bytes"), std::string::npos) << load.error;
    // And a file under the size limit with too many values.
    JsonLimits limits;
    limits.maxValues = 1000;
    std::string many = "{\"subTiles\" : [";
    for (int i = 0; i < 2000; ++i) many += "0,";
    many += "0]}";
    const NebulaPhotographsLoad counted = loadText("many_values", many, limits);
    EXPECT_FALSE(counted.ok);
    EXPECT_NE(counted.error.find("more than 1000 values"), std::string::npos) << counted.error;
}

TEST(NebulaPhotographs, NotAFileIsRefused)
{
    const NebulaPhotographsLoad missing = loadNebulaPhotographs("/nonexistent/textures.json");
    EXPECT_FALSE(missing.ok);
    EXPECT_NE(missing.error.find("/nonexistent/textures.json"), std::string::npos);
    const NebulaPhotographsLoad folder = loadNebulaPhotographs(NEBULA_TEST_OUTPUT_DIR);
    EXPECT_FALSE(folder.ok);
}

// Bad entries are skipped, each reported with its line, index and image.
TEST(NebulaPhotographs, BadEntriesAreRejectedWithTheirIndexAndImage)
{
    const std::string good =
        "[[[83.6970, 21.9454], [83.5510, 21.9559], [83.5621, 22.0906], [83.7082, 22.0803]]]";
    struct Case {
        std::string entry;
        std::string expected;
    };
    const std::vector<Case> cases = {
        {"\t{\"imageUrl\" : \"nowc.png\", \"textureCoords\" : [[[0,0], [1,0], [1,1], [0,1]]]}",
         "subTiles[1] (nowc.png): no worldCoords"},
        {entry("three.png", "[[[83.69, 21.94], [83.55, 21.95], [83.56, 22.09]]]"),
         "subTiles[1] (three.png): worldCoords[0] has 3 corners, expected 4"},
        {entry("notpair.png", "[[[83.69, 21.94], [83.55], [83.56, 22.09], [83.7, 22.08]]]"),
         "subTiles[1] (notpair.png): worldCoords[0][1] (line 16) must be [RA, Dec], two numbers"},
        {entry("string.png", "[[[83.69, 21.94], [83.55, \"x\"], [83.56, 22.09], [83.7, 22.08]]]"),
         "subTiles[1] (string.png): worldCoords[0][1]"},
        {entry("degenerate.png",
               "[[[83.69, 21.94], [83.69, 21.94], [83.56, 22.09], [83.7, 22.08]]]"),
         "subTiles[1] (degenerate.png): worldCoords: degenerate: corners 0 and 1 are the same "
         "point"},
        {entry("line.png", "[[[83.0, 0.0], [83.5, 0.0], [84.0, 0.0], [83.5, 0.5]]]"),
         "subTiles[1] (line.png): worldCoords: degenerate"},
        {entry(
             "bowtie.png",
             "[[[83.6970, 21.9454], [83.5621, 22.0906], [83.5510, 21.9559], [83.7082, 22.0803]]]"),
         "subTiles[1] (bowtie.png): worldCoords: the quadrilateral is self-intersecting"},
        {entry("concave.png", "[[[84.0, 22.0], [83.0, 22.0], [83.0, 23.0], [83.3, 22.3]]]"),
         "subTiles[1] (concave.png): worldCoords: the quadrilateral is not convex"},
        {entry("huge.png", "[[[10, -35], [80, -35], [80, 35], [10, 35]]]"),
         "subTiles[1] (huge.png): worldCoords: corners 0 and 2 are 95.70985888 degrees apart, more "
         "than 60"},
        {entry("dec.png", "[[[83.69, 91.94], [83.55, 21.95], [83.56, 22.09], [83.7, 22.08]]]"),
         "subTiles[1] (dec.png): worldCoords: corner 0: Dec 91.94 not in [-90, 90]"},
        {entry("ra.png", "[[[1000, 21.94], [83.55, 21.95], [83.56, 22.09], [83.7, 22.08]]]"),
         "subTiles[1] (ra.png): corner 0: RA 1000 is not an angle in (-720, 720) degrees"},
        {entry("tex.png", good, "[[[0,0], [1,1], [1,0], [0,1]]]"),
         "subTiles[1] (tex.png): textureCoords: the quadrilateral is self-intersecting"},
        {entry("quads.png", good, "[[[0,0], [1,0], [1,1], [0,1]], [[0,0], [1,0], [1,1], [0,1]]]"),
         "subTiles[1] (quads.png): 1 worldCoords quads but 2 textureCoords quads"},
        {entry("../escape.png", good), "subTiles[1] (../escape.png): imageUrl must be a file name"},
        {entry("/etc/x.png", good), "imageUrl must be a file name"},
        {"\t{\"imageUrl\" : 3}", "subTiles[1] (no imageUrl): imageUrl must be a non-empty string"},
        {"\t[1, 2]", "subTiles[1] (no imageUrl): expected an object, found an array"},
        {entry("m1.png", good), "subTiles[1] (m1.png): imageUrl already used by subTiles[0]"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        SCOPED_TRACE(cases[i].expected);
        const NebulaPhotographsLoad load = loadText(
            "bad_entry_" + std::to_string(i), document({entry("m1.png", good), cases[i].entry}));
        ASSERT_TRUE(load.ok) << load.error;
        EXPECT_EQ(load.set.photographs.size(), 1u);
        ASSERT_EQ(load.set.stats.rowsRejected, 1u);
        ASSERT_EQ(load.set.stats.rejections.size(), 1u);
        const std::string& why = load.set.stats.rejections[0];
        EXPECT_NE(why.find("textures.json:"), std::string::npos) << why;
        EXPECT_NE(why.find(cases[i].expected), std::string::npos) << why;
    }
}

// ---- the mapping -------------------------------------------------------------------------------

Photograph photograph(std::array<Equatorial, 4> corners,
                      std::array<glm::dvec2, 4> uv = {glm::dvec2(0, 0), glm::dvec2(1, 0),
                                                      glm::dvec2(1, 1), glm::dvec2(0, 1)})
{
    Photograph p;
    p.imageFile = "test.png";
    p.corners = corners;
    p.textureCoords = uv;
    return p;
}

// Fields as the real file has them: Orion (rotated), one across RA 0, one at the pole, and a
// tiny one (a Hubble frame 3' across).
std::vector<Photograph> testPhotographs()
{
    return {
        photograph({Equatorial{86.083, -7.122},
                    {82.8645, -7.5215},
                    {82.4686, -4.3286},
                    {85.6746, -3.9321}}),
        photograph({Equatorial{1.2, -1.0}, {359.1, -1.1}, {359.0, 1.0}, {1.1, 1.1}}),
        photograph({Equatorial{0.0, 87.0}, {90.0, 87.0}, {180.0, 87.0}, {270.0, 87.0}}),
        photograph({Equatorial{200.1662, 34.1094},
                    {200.1150, 34.1215},
                    {200.1300, 34.1638},
                    {200.1808, 34.1517}}),
        // Texture coordinates not the unit square (part of an image, mirrored).
        photograph({Equatorial{84.0, -6.0}, {83.0, -6.0}, {83.0, -5.0}, {84.0, -5.0}},
                   {glm::dvec2(0.9, 0.1), glm::dvec2(0.1, 0.2), glm::dvec2(0.2, 0.8),
                    glm::dvec2(0.8, 0.9)}),
    };
}

TEST(PhotographMapping, CornersMapExactlyToTheirTextureCoordinates)
{
    for (const Photograph& p : testPhotographs()) {
        PhotographMapping m;
        std::string error;
        ASSERT_TRUE(m.build(p, 1024, 512, error)) << error;
        for (int i = 0; i < 4; ++i) {
            SCOPED_TRACE(i);
            const glm::dvec2 uv = m.skyToTexture(p.corners[i].raDeg, p.corners[i].decDeg);
            EXPECT_NEAR(uv.x, p.textureCoords[i].x, 1e-9);
            EXPECT_NEAR(uv.y, p.textureCoords[i].y, 1e-9);
            const glm::dvec2 px = m.skyToPixel(p.corners[i].raDeg, p.corners[i].decDeg);
            EXPECT_NEAR(px.x, p.textureCoords[i].x * 1024, 1e-6);
            EXPECT_NEAR(px.y, (1 - p.textureCoords[i].y) * 512, 1e-6);
            const Equatorial back = m.textureToSky(p.textureCoords[i]);
            const double dRa = std::remainder(back.raDeg - p.corners[i].raDeg, 360.0);
            EXPECT_NEAR(dRa * std::cos(p.corners[i].decDeg * M_PI / 180), 0.0, 1e-9);
            EXPECT_NEAR(back.decDeg, p.corners[i].decDeg, 1e-9);
        }
    }
}

TEST(PhotographMapping, PixelToSkyToPixelRoundTrips)
{
    for (const Photograph& p : testPhotographs()) {
        PhotographMapping m;
        std::string error;
        ASSERT_TRUE(m.build(p, 1024, 1024, error)) << error;
        double worst = 0.0;
        for (int j = -2; j <= 34; ++j)
            for (int i = -2; i <= 34; ++i) {
                const glm::dvec2 px(i * 32.0 + 0.5, j * 32.0 + 0.5);
                const Equatorial sky = m.pixelToSky(px);
                worst = std::max(worst, glm::length(m.skyToPixel(sky.raDeg, sky.decDeg) - px));
            }
        EXPECT_LT(worst, 1e-6) << p.corners[0].raDeg;
    }
}

TEST(PhotographMapping, ContainsItsFieldAndNothingElse)
{
    const std::vector<Photograph> ps = testPhotographs();
    PhotographMapping orion, zero, pole;
    std::string error;
    ASSERT_TRUE(orion.build(ps[0], 1024, 1024, error));
    ASSERT_TRUE(zero.build(ps[1], 1024, 1024, error));
    ASSERT_TRUE(pole.build(ps[2], 1024, 1024, error));
    EXPECT_TRUE(orion.containsSky(83.8186, -5.3897));
    EXPECT_FALSE(orion.containsSky(83.8186, -8.0));
    EXPECT_FALSE(orion.containsSky(263.8186, 5.3897));  // the antipode projects nowhere
    EXPECT_TRUE(zero.containsSky(0.0, 0.0));
    EXPECT_TRUE(zero.containsSky(359.5, 0.5));
    EXPECT_FALSE(zero.containsSky(180.0, 0.0));
    EXPECT_TRUE(pole.containsSky(123.0, 89.9));
    EXPECT_FALSE(pole.containsSky(123.0, 85.0));
    // Orion is ~3.2 degrees square.
    EXPECT_NEAR(orion.extentDeg(), 3.2, 0.1);
    EXPECT_TRUE(std::isnan(orion.skyToPixel(263.8, 5.4).x));
    EXPECT_FALSE(orion.build(ps[0], 0, 10, error));
    EXPECT_NE(error.find("not positive"), std::string::npos);
}

// ---- names -------------------------------------------------------------------------------------

TEST(NebulaPhotographs, ImageNamesAndCatalogueIdsReduceToOneDesignation)
{
    for (const auto& [image, designation] :
         std::vector<std::pair<std::string, std::string>>{{"m42.png", "m42"},
                                                          {"ic434.png", "ic434"},
                                                          {"n7000.png", "ngc7000"},
                                                          {"ic2118-1.png", "ic2118"},
                                                          {"ic2118-2.png", "ic2118"},
                                                          {"barnard33.png", "b33"},
                                                          {"barnard_loop-1.png", "barnard_loop-1"},
                                                          {"m1dumont.png", "m1"},
                                                          {"sh2-155.png", "sh2-155"},
                                                          {"sh2-1-2.png", "sh2-1"},
                                                          {"m15-vasey.png", "m15"},
                                                          {"ic348-dss.png", "ic348"},
                                                          {"n2903oleg.png", "ngc2903"},
                                                          {"pleiades.png", "pleiades"},
                                                          {"Medusa-vasey.png", "medusa-vasey"},
                                                          {"u10214.png", "ugc10214"}})
        EXPECT_EQ(photographDesignation(image), designation) << image;
    for (const auto& [id, designation] :
         std::vector<std::pair<std::string, std::string>>{{"M42", "m42"},
                                                          {"IC 434", "ic434"},
                                                          {"NGC 7000", "ngc7000"},
                                                          {"B33", "b33"},
                                                          {"Barnard 33", "b33"},
                                                          {"Barnard 68", "b68"},
                                                          {"Sh2-155", "sh2-155"},
                                                          {"M 042", "m42"},
                                                          {"Orion Nebula", ""},
                                                          {"30 Doradus", ""},
                                                          {"Caldwell 9", ""},
                                                          {"M42a", ""}})
        EXPECT_EQ(catalogDesignation(id), designation) << id;
}

TEST(NebulaPhotographs, NebulaeFindTheirPhotographsByNameThenBySky)
{
    const std::string orion =
        "[[[86.083,-7.122], [82.8645,-7.5215], [82.4686,-4.3286], [85.6746,-3.9321]]]";
    const std::string small = "[[[83.9,-5.5], [83.7,-5.5], [83.7,-5.3], [83.9,-5.3]]]";
    const NebulaPhotographsLoad load = loadText(
        "match",
        document({entry("wide.png", orion), entry("m42.png", small), entry("core.png", small)}));
    ASSERT_TRUE(load.ok) << load.error;
    ASSERT_EQ(load.set.photographs.size(), 3u);
    const std::vector<PhotographMapping> mappings = textureMappings(load.set);
    CatalogNebula m42;
    m42.ids = {"Orion Nebula", "M42", "NGC 1976"};
    m42.raDeg = 83.8221, m42.decDeg = -5.3911, m42.majorArcmin = 85;
    NebulaPhotographMatch match = photographsOf(m42, load.set, mappings);
    EXPECT_EQ(match.kind, PhotographMatchKind::ByName);
    EXPECT_EQ(match.photographs, std::vector<std::size_t>{1});
    CatalogNebula m43 = m42;
    m43.ids = {"M43"};
    m43.majorArcmin = 5;  // fits the small fields too: smallest first, then file order
    match = photographsOf(m43, load.set, mappings);
    EXPECT_EQ(match.kind, PhotographMatchKind::BySky);
    EXPECT_EQ(match.photographs, (std::vector<std::size_t>{1, 2, 0}));
    m43.majorArcmin = 60;  // only the wide one is big enough
    match = photographsOf(m43, load.set, mappings);
    EXPECT_EQ(match.photographs, std::vector<std::size_t>{0});
    m43.raDeg = 200;
    match = photographsOf(m43, load.set, mappings);
    EXPECT_EQ(match.kind, PhotographMatchKind::None);
    EXPECT_TRUE(match.photographs.empty());
}

// ---- the real photographs (after tools/fetch-stellarium-data) -----------------------------------

bool haveRealPhotographs() { return fs::exists(kRealJson); }

TEST(NebulaPhotographs, RealFileHasOver500ValidPhotographs)
{
    if (!haveRealPhotographs()) GTEST_SKIP() << kFetchHint;
    const NebulaPhotographsLoad load = loadNebulaPhotographs(kRealJson);
    ASSERT_TRUE(load.ok) << load.error;
    EXPECT_EQ(load.set.stats.rowsRejected, 0u) << load.set.stats.summary();
    EXPECT_GE(load.set.photographs.size(), 500u);
    std::size_t withCredit = 0, withUrl = 0;
    for (const Photograph& p : load.set.photographs) {
        SCOPED_TRACE(p.imageFile);
        const PngCheck png = checkPngStructure(load.set.imagePath(p));
        ASSERT_TRUE(png.isPng);
        EXPECT_EQ(png.problem, "");
        PhotographMapping m;
        std::string error;
        EXPECT_TRUE(m.build(p, int(png.width), int(png.height), error)) << error;
        EXPECT_EQ(p.extraQuads, 0u);
        withCredit += !p.credit.text.empty();
        withUrl += !p.credit.infoUrl.empty();
    }
    EXPECT_EQ(withCredit, load.set.photographs.size());  // every photograph is credited
    EXPECT_GT(withUrl, 400u);
    ASSERT_TRUE(fs::exists(kRealFolder + "/copyright"));
}

struct RealSet {
    NebulaPhotographs set;
    std::vector<PhotographMapping> mappings;
    NebulaCatalog catalog;
};

std::string matchText(const NebulaPhotographMatch& match, const NebulaPhotographs& set)
{
    std::string s = photographMatchKindName(match.kind);
    for (std::size_t i : match.photographs) s += " " + set.photographs[i].imageFile;
    return s;
}

TEST(NebulaPhotographs, RealNebulaeFindTheirPhotographs)
{
    if (!haveRealPhotographs()) GTEST_SKIP() << kFetchHint;
    const NebulaPhotographsLoad load = loadNebulaPhotographs(kRealJson);
    ASSERT_TRUE(load.ok) << load.error;
    const NebulaCatalogLoad catalog =
        loadNebulaCatalog(std::string(NEBULA_TESTS_DIR) + "/../catalogs/nebulae.csv");
    ASSERT_TRUE(catalog.ok) << catalog.error;
    const std::vector<PhotographMapping> mappings = textureMappings(load.set);
    // The report: every nebula of the catalogue and what it found.
    for (const CatalogNebula& n : catalog.catalog.nebulae())
        std::cout << "[photographs] " << n.name << " (" << n.ids[0]
                  << "): " << matchText(photographsOf(n, load.set, mappings), load.set) << "\n";
    const std::vector<std::pair<std::string, std::string>> expected = {
        {"M42", "by name m42.png"},        {"IC 434", "by name ic434.png"},
        {"M8", "by name m8.png"},          {"M16", "by name m16.png"},
        {"M17", "by name m17.png"},        {"M20", "by name m20.png"},
        {"M78", "by name m78.png"},        {"IC 2118", "by name ic2118-1.png ic2118-2.png"},
        {"NGC 7000", "by name n7000.png"},
    };
    for (const auto& [id, text] : expected) {
        const CatalogNebula* n = catalog.catalog.find(id);
        ASSERT_NE(n, nullptr) << id;
        EXPECT_EQ(matchText(photographsOf(*n, load.set, mappings), load.set), text) << id;
    }
    // The Horsehead has no image of its own: the smallest field around it that is big enough.
    const CatalogNebula* b33 = catalog.catalog.find("B33");
    ASSERT_NE(b33, nullptr);
    const NebulaPhotographMatch horsehead = photographsOf(*b33, load.set, mappings);
    EXPECT_EQ(horsehead.kind, PhotographMatchKind::BySky);
    ASSERT_FALSE(horsehead.photographs.empty());
}

// The orientation test: θ¹ Ori C, the star that lights M42, sits in the Trapezium, the saturated
// core of m42.png. If texture v = 0 were the FIRST row (or u mirrored), the catalogue position
// would land hundreds of pixels from it.
TEST(NebulaPhotographs, RealTrapeziumIsTheBrightestSpotOfM42)
{
    if (!haveRealPhotographs()) GTEST_SKIP() << kFetchHint;
    const NebulaPhotographsLoad load = loadNebulaPhotographs(kRealJson);
    ASSERT_TRUE(load.ok) << load.error;
    const Photograph* m42 = load.set.find("m42.png");
    ASSERT_NE(m42, nullptr);
    const RgbImageLoad png = readPngRgb8(load.set.imagePath(*m42));
    ASSERT_TRUE(png.ok) << png.error;
    const RgbImage& image = png.image;
    // The brightest 15x15 box (summed luminance, from an integral image): the Trapezium's
    // saturated glow, not a single hot pixel or star.
    const int w = image.width, h = image.height, r = 7;
    std::vector<double> sum(std::size_t(w + 1) * (h + 1), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            const double lum = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            sum[(y + 1) * (w + 1) + x + 1] =
                lum + sum[y * (w + 1) + x + 1] + sum[(y + 1) * (w + 1) + x] - sum[y * (w + 1) + x];
        }
    double best = -1;
    glm::dvec2 brightest(0);
    for (int y = r; y + r < h; ++y)
        for (int x = r; x + r < w; ++x) {
            const int x0 = x - r, y0 = y - r, x1 = x + r + 1, y1 = y + r + 1;
            const double s = sum[y1 * (w + 1) + x1] - sum[y0 * (w + 1) + x1] -
                             sum[y1 * (w + 1) + x0] + sum[y0 * (w + 1) + x0];
            if (s > best) best = s, brightest = glm::dvec2(x + 0.5, y + 0.5);
        }
    const double ra = 83.81859, dec = -5.38968;  // θ¹ Ori C, J2000
    PhotographMapping mapping;
    std::string error;
    ASSERT_TRUE(mapping.build(*m42, w, h, error)) << error;
    const glm::dvec2 star = mapping.skyToPixel(ra, dec);
    std::cout << "[photographs] m42.png " << w << "x" << h << ": brightest box at (" << brightest.x
              << ", " << brightest.y << "), theta1 Ori C maps to (" << star.x << ", " << star.y
              << ")\n";
    EXPECT_LT(glm::length(star - brightest), 15.0);

    // The same corners with rows the other way round (v = 0 the first row), or columns.
    Photograph flippedRows = *m42, flippedColumns = *m42;
    for (glm::dvec2& uv : flippedRows.textureCoords) uv.y = 1 - uv.y;
    for (glm::dvec2& uv : flippedColumns.textureCoords) uv.x = 1 - uv.x;
    for (const Photograph* wrong : {&flippedRows, &flippedColumns}) {
        PhotographMapping m;
        ASSERT_TRUE(m.build(*wrong, w, h, error)) << error;
        EXPECT_GT(glm::length(m.skyToPixel(ra, dec) - brightest), 100.0);
    }
}

// Every kind of PNG the package has (RGB, palette, grey, RGBA) decodes to 8-bit RGB; a cut or
// fake copy is refused naming the file, before libpng sees it.
TEST(PngImage, RealPhotographsOfEveryKindDecode)
{
    if (!haveRealPhotographs()) GTEST_SKIP() << kFetchHint;
    for (const char* name : {"m42.png", "abell39.png", "m39-dss.png", "ic410.png"}) {
        SCOPED_TRACE(name);
        const std::string path = kRealFolder + "/" + name;
        const PngCheck check = checkPngStructure(path);
        const RgbImageLoad load = readPngRgb8(path);
        ASSERT_TRUE(load.ok) << load.error;
        EXPECT_EQ(load.image.width, int(check.width));
        EXPECT_EQ(load.image.height, int(check.height));
        EXPECT_EQ(load.image.rgb.size(), std::size_t(check.width) * check.height * 3);
        std::uint64_t total = 0;
        for (std::uint8_t v : load.image.rgb) total += v;
        EXPECT_GT(total, 0u);  // not all black
    }
    // The first half of m42.png, and a text file called .png.
    std::ifstream in(kRealFolder + "/m42.png", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string dir = std::string(NEBULA_TEST_OUTPUT_DIR) + "/png_image";
    fs::create_directories(dir);
    std::ofstream(dir + "/cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::ofstream(dir + "/text.png", std::ios::binary) << "not a png\n";
    const RgbImageLoad cut = readPngRgb8(dir + "/cut.png");
    EXPECT_FALSE(cut.ok);
    EXPECT_NE(cut.error.find(dir + "/cut.png: "), std::string::npos) << cut.error;
    const RgbImageLoad text = readPngRgb8(dir + "/text.png");
    EXPECT_FALSE(text.ok);
    EXPECT_NE(text.error.find("not a PNG"), std::string::npos) << text.error;
    EXPECT_FALSE(readPngRgb8(dir).ok);  // a folder
}

}  // namespace
}  // namespace nebula
