// StarCatalog: the CSV format, KStars' text and binary catalogues, hostile input, and (when it
// has been fetched) the real 125,982-star stars.dat. Stellarium's catalogues:
// StarCatalogStellariumTest.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <string>

#include "data/StarCatalog.h"
#include "physics/coordinates.h"

namespace nebula {
namespace {

std::string fixture(const std::string& name)
{
    return std::string(NEBULA_TESTS_DIR) + "/data/stars/" + name;
}

std::string outputPath(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/stars-" + name;
}

std::string readBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string writeFile(const std::string& name, const std::string& bytes)
{
    const std::string path = outputPath(name);
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    // Removing first is 50x faster here than truncating a file that has data (ext4 journal).
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}

bool contains(const std::string& text, const std::string& fragment)
{
    return text.find(fragment) != std::string::npos;
}

// RA/Dec from "hhmmss.ss sddmmss.s" text, worked out here independently of the reader.
double raDeg(int h, int m, double s) { return (h + m / 60.0 + s / 3600.0) * 15.0; }
double decDeg(int sign, int d, int m, double s) { return sign * (d + m / 60.0 + s / 3600.0); }

const Star& findOrFail(const StarCatalog& catalog, const std::string& name)
{
    const Star* s = catalog.findByName(name);
    if (!s) {
        ADD_FAILURE() << name << " not found";
        static const Star empty;
        return empty;
    }
    return *s;
}

// ---- derived fields -------------------------------------------------------------------------

TEST(StarCatalog, MakeStarDerivesPositionAndAbsoluteMagnitude)
{
    const Star s = makeStar("Sirius", "alp CMa", 101.28717, -16.71611, 379.21, -1.44, 0.009, "A0");
    const double d = 1000.0 / 379.21;
    EXPECT_FALSE(s.atInfinity);
    // Same formula as coordinates.h: only rounding differs.
    EXPECT_LT(glm::length(s.positionPc - positionPcFromRaDec(101.28717, -16.71611, d)), 1e-12);
    EXPECT_NEAR(glm::length(s.positionPc), 2.637, 0.001);  // Sirius is 2.64 pc away
    EXPECT_NEAR(s.absoluteMag, -1.44 + 5.0 + 5.0 * std::log10(0.37921), 1e-12);

    const Star far = makeStar("", "", 10.0, -20.0, NAN, 6.5, NAN, "");
    EXPECT_TRUE(far.atInfinity);
    EXPECT_NEAR(glm::length(far.positionPc), kStarAtInfinityPc, 1e-6);
    EXPECT_LT(glm::length(glm::normalize(far.positionPc) - unitVectorFromRaDec(10.0, -20.0)),
              1e-12);
    EXPECT_TRUE(std::isnan(far.absoluteMag));
    const Star negative = makeStar("", "", 10.0, -20.0, -1.2, 6.5, NAN, "");
    EXPECT_TRUE(negative.atInfinity);
    EXPECT_EQ(negative.parallaxMas, -1.2);  // kept as measured
    EXPECT_EQ(makeStar("", "alp UMi", 0, 0, NAN, 2, NAN, "").name, "alp UMi");
}

// ---- CSV ----------------------------------------------------------------------------------

TEST(StarCatalog, ReadsTheCsvFormat)
{
    const StarCatalogLoad r = readStarCsv(fixture("stars-good.csv"));
    ASSERT_TRUE(r.ok) << r.error;
    const StarCatalog& c = r.catalog;
    EXPECT_EQ(c.stars().size(), 7u);
    EXPECT_EQ(c.stats().rowsRead, 7u);
    EXPECT_EQ(c.stats().rowsRejected, 0u) << c.stats().summary();
    EXPECT_EQ(c.source(), fixture("stars-good.csv"));

    const Star& sirius = findOrFail(c, "sirius");
    EXPECT_NEAR(sirius.raDeg, raDeg(6, 45, 8.92), 1e-9);
    EXPECT_NEAR(sirius.decDeg, decDeg(-1, 16, 42, 58.0), 1e-9);
    EXPECT_EQ(sirius.parallaxMas, 379.21);
    EXPECT_EQ(sirius.vMag, -1.44);
    EXPECT_EQ(sirius.bMinusV, 0.009);
    EXPECT_EQ(sirius.spectralType, "A0");
    EXPECT_NEAR(glm::length(sirius.positionPc), 1000.0 / 379.21, 1e-12);
    EXPECT_TRUE(std::isnan(sirius.pmRaCosDecMasPerYr));  // the CSV format has no proper motion

    const Star& vega = findOrFail(c, "VEGA");  // colon-separated sexagesimal
    EXPECT_NEAR(vega.raDeg, raDeg(18, 36, 56.34), 1e-9);
    EXPECT_NEAR(vega.decDeg, decDeg(+1, 38, 47, 1.3), 1e-9);
    const Star& polaris = findOrFail(c, "Polaris");  // space-separated sexagesimal
    EXPECT_NEAR(polaris.decDeg, decDeg(+1, 89, 15, 50.8), 1e-9);
    const Star& rigel = findOrFail(c, "rigel, bet ori");  // quoted name with a comma
    EXPECT_NEAR(rigel.decDeg, decDeg(-1, 8, 12, 5.9), 1e-9);
    EXPECT_EQ(findOrFail(c, "Betelgeuse").raDeg, 88.79294);

    const Star& far = findOrFail(c, "Far away");
    EXPECT_TRUE(far.atInfinity);
    EXPECT_TRUE(std::isnan(far.parallaxMas));
    EXPECT_TRUE(std::isnan(far.bMinusV));
    EXPECT_EQ(far.spectralType, "");
    EXPECT_NEAR(glm::length(far.positionPc), kStarAtInfinityPc, 1e-6);
    const Star& noisy = findOrFail(c, "Noisy");
    EXPECT_TRUE(noisy.atInfinity);
    EXPECT_EQ(noisy.parallaxMas, -1.2);
    EXPECT_EQ(c.findByName("Nobody"), nullptr);
    EXPECT_EQ(c.findByName(""), nullptr);
}

TEST(StarCatalog, CsvColumnsMayComeInAnyOrderAndSpectralTypeIsOptional)
{
    const StarCatalogLoad r = readStarCsv(fixture("stars-no-spectral.csv"));
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.catalog.stars().size(), 1u);
    const Star& s = r.catalog.stars()[0];
    EXPECT_EQ(s.name, "Sirius");
    EXPECT_EQ(s.raDeg, 101.28717);
    EXPECT_EQ(s.decDeg, -16.71611);
    EXPECT_EQ(s.vMag, -1.44);
    EXPECT_EQ(s.spectralType, "");
}

TEST(StarCatalog, CsvBadRowsAreCountedAndReportedWithLineNumbers)
{
    const std::string path = fixture("stars-bad-rows.csv");
    const StarCatalogLoad r = readStarCsv(path);
    ASSERT_TRUE(r.ok) << r.error;
    const CatalogLoadStats& stats = r.catalog.stats();
    EXPECT_EQ(stats.rowsRead, 12u);
    EXPECT_EQ(stats.rowsRejected, 10u) << stats.summary();
    EXPECT_EQ(r.catalog.stars().size(), 2u);
    ASSERT_EQ(stats.rejections.size(), 10u);
    // Each reason names file and line, and says what is wrong (line numbers count comments).
    const std::string expected[] = {
        path + ":4: right ascension \"25h\": hours must be 0-23, got 25",
        path + ":5: declination \"-95d\": must be within -90..+90 degrees, got -95",
        path + ":6: vmag is empty",
        path + ":7: vmag 'bright' is not a number",
        path + ":8: has 3 fields, the header 7",
        path + ":9: parallax_mas 'lots' is not a number",
        path + ":10: unterminated quote in field 1",
        path + ":11: bv 42 is implausible",
        path + ":12: right ascension \"35m17s\": minutes without hours",
        path + ":13: vmag 'nan' is not a number",
    };
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_TRUE(contains(stats.rejections[i], expected[i]))
            << "got:      " << stats.rejections[i] << "\nexpected: " << expected[i];
    }
    EXPECT_TRUE(contains(stats.summary(), "12 rows, 10 rejected"));
}

TEST(StarCatalog, OnlyTheFirstRejectionsAreSpelledOut)
{
    std::string csv = "name,ra,dec,parallax_mas,vmag,bv\n";
    for (int i = 0; i < 500; ++i) csv += "x,400,0,1,1,0\n";  // RA 400 deg: every row is bad
    csv += "ok,10,0,1,1,0\n";
    const StarCatalogLoad r = readStarCsv(writeFile("many-bad.csv", csv));
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.catalog.stats().rowsRejected, 500u);
    EXPECT_EQ(r.catalog.stats().rejections.size(), kMaxReportedRejections);
    EXPECT_TRUE(contains(r.catalog.stats().summary(), "and 490 more"));
}

TEST(StarCatalog, BadCsvFilesAreClearErrorsNamingTheFile)
{
    struct Case {
        std::string path, fragment;
    };
    const std::string dir = std::string(NEBULA_TEST_OUTPUT_DIR);
    const Case cases[] = {
        {fixture("no-such-file.csv"), "cannot open (No such file or directory)"},
        {writeFile("empty.csv", ""), "file is empty"},
        {fixture("stars-only-comments.csv"), "has no header line"},
        {fixture("stars-bad-header.csv"), ":1: unknown column 'parallax'"},
        {writeFile("missing-column.csv", "name,ra,dec,parallax_mas,bv\n"),
         "header lacks column 'vmag'"},
        {writeFile("twice.csv", "name,ra,ra,dec,parallax_mas,vmag,bv\n"), "appears twice"},
        {writeFile("header-only.csv", "name,ra,dec,parallax_mas,vmag,bv\n# nothing\n"),
         "no star rows"},
        {writeFile("all-bad.csv", "name,ra,dec,parallax_mas,vmag,bv\nx,abc,0,1,1,0\n"),
         "none of its 1 rows is a valid star"},
        {writeFile("nul.csv", std::string("name,ra\0\0", 9)), "NUL bytes"},
        {dir, "is a directory"},
    };
    for (const Case& c : cases) {
        const StarCatalogLoad r = readStarCsv(c.path);
        EXPECT_FALSE(r.ok) << c.path;
        EXPECT_TRUE(contains(r.error, c.path)) << r.error;
        EXPECT_TRUE(contains(r.error, c.fragment)) << r.error << "\nexpected: " << c.fragment;
    }
}

TEST(StarCatalog, RefusesFilesOverTheSizeLimitWithoutReadingThem)
{
    // A sparse file one byte over 2 GiB: no disk space used, and no read is attempted.
    const std::string path = outputPath("huge.csv");
    {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << "name,ra";
    }
    std::error_code ec;
    std::filesystem::resize_file(path, kMaxCatalogFileBytes + 1, ec);
    if (ec) GTEST_SKIP() << "cannot make a sparse file here: " << ec.message();
    const StarCatalogLoad r = loadStarCatalog(path, StarCatalogFormat::Csv);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, path + ": 2147483649 bytes, over the limit")) << r.error;
    std::filesystem::remove(path, ec);
    // The limit is a parameter, so the same path is checked on a small file too.
    const FileBytes small = readCatalogFile(fixture("stars-good.csv"), 100);
    EXPECT_FALSE(small.ok);
    EXPECT_TRUE(contains(small.error, "over the limit of 100 bytes")) << small.error;
}

// ---- KStars text --------------------------------------------------------------------------

TEST(StarCatalog, ReadsKStarsTextLines)
{
    const StarCatalogLoad r = readKStarsTextCatalog(fixture("kstars-text-mini.dat"));
    ASSERT_TRUE(r.ok) << r.error;
    const StarCatalog& c = r.catalog;
    EXPECT_EQ(c.stats().rowsRead, 9u);
    EXPECT_EQ(c.stats().rowsRejected, 0u) << c.stats().summary();
    ASSERT_EQ(c.stars().size(), 9u);

    // 064508.92 -164258.0 -000546.0-001223.100379.2 -1.4400.01A0 1   , alp CMa, Sirius
    const Star& sirius = c.stars()[0];
    EXPECT_EQ(sirius.name, "Sirius");
    EXPECT_EQ(sirius.designation, "alp CMa");
    EXPECT_NEAR(sirius.raDeg, raDeg(6, 45, 8.92), 1e-9);
    EXPECT_NEAR(sirius.decDeg, decDeg(-1, 16, 42, 58.0), 1e-9);
    EXPECT_EQ(sirius.parallaxMas, 379.2);
    EXPECT_EQ(sirius.vMag, -1.44);
    EXPECT_EQ(sirius.bMinusV, 0.01);
    EXPECT_EQ(sirius.spectralType, "A0");
    EXPECT_FALSE(sirius.atInfinity);
    EXPECT_EQ(sirius.pmRaCosDecMasPerYr, -546.0);  // columns 20-28 and 29-37
    EXPECT_EQ(sirius.pmDecMasPerYr, -1223.1);
    EXPECT_EQ(sirius.hip, 0);  // the format has no HIP numbers

    const Star& polaris = findOrFail(c, "alp UMi");  // lookup by designation
    EXPECT_EQ(polaris.name, "Polaris");
    EXPECT_NEAR(polaris.decDeg, decDeg(+1, 89, 15, 50.8), 1e-9);
    EXPECT_EQ(polaris.bMinusV, 0.64);
    const Star& vega = findOrFail(c, "Vega");
    EXPECT_EQ(vega.bMinusV, 0.0);  // written "-0.00"
    // A zero parallax in this format means none: the star goes to "infinity".
    const Star& xiUma = findOrFail(c, "xi UMa");
    EXPECT_TRUE(std::isnan(xiUma.parallaxMas));
    EXPECT_TRUE(xiUma.atInfinity);
    // No names at all, and a designation without a proper name.
    EXPECT_EQ(c.stars()[7].name, "");
    EXPECT_EQ(c.stars()[7].spectralType, "K5");
    EXPECT_EQ(c.stars()[8].name, "alp2Cen");
    EXPECT_EQ(c.stars()[8].designation, "alp2Cen");
}

TEST(StarCatalog, KStarsTextBadLinesAreReported)
{
    const std::string good =
        "064508.92 -164258.0 -000546.0-001223.100379.2 -1.4400.01A0 1            , alp CMa, "
        "Sirius";
    auto with = [&](std::size_t at, const std::string& text) {
        std::string line = good;
        line.replace(at, text.size(), text);
        return line;
    };
    const std::string text = "# comment\n" + with(4, "60.00") + "\n" +  // line 2
                             good.substr(0, 40) + "\n" +                // 3: short
                             with(0, "25") + "\n" +                     // 4: RA hours
                             with(2, "6x") + "\n" +                     // 5: RA digits
                             with(10, "*") + "\n" +                     // 6: Dec sign
                             with(11, "91") + "\n" +                    // 7: Dec range
                             with(38, "abcdefg") + "\n" +               // 8: parallax
                             with(46, "xx.xx") + "\n" +                 // 9: magnitude
                             with(9, "Q") + "\n" +                      // 10: columns
                             std::string(5000, '1') + "\n" +            // 11: too long
                             with(4, "60.50") + "\n" +                  // 12: seconds
                             good + "\r\n";                             // 13: CRLF ok
    const std::string path = writeFile("bad-lines.dat", text);
    const StarCatalogLoad r = readKStarsTextCatalog(path);
    ASSERT_TRUE(r.ok) << r.error;
    const CatalogLoadStats& stats = r.catalog.stats();
    EXPECT_EQ(stats.rowsRead, 12u);
    EXPECT_EQ(stats.rowsRejected, 10u) << stats.summary();
    EXPECT_EQ(r.catalog.stars().size(), 2u);
    EXPECT_EQ(r.catalog.stars()[1].name, "Sirius");  // the CR is not part of the name
    // 06h45m60.00s, as 12 lines of the real file write a carry: 06h46m00s.
    EXPECT_NEAR(r.catalog.stars()[0].raDeg, raDeg(6, 46, 0.0), 1e-9);
    const std::string expected[] = {
        ":3: line has 40 characters; a KStars star line has at least 60",
        ":4: RA '254508.92' out of range",
        ":5: RA '066x08.92' is not hhmmss.ss",
        ":6: Dec '*164258.0' is not sddmmss.s",
        ":7: Dec '-914258.0' out of range",
        ":8: parallax 'abcdefg' is not a number >= 0",
        ":9: magnitude 'xx.xx' is not a plausible number",
        ":10: columns out of place",
        ":11: line longer than 4096 characters",
        ":12: RA '064560.50' out of range",
    };
    ASSERT_EQ(stats.rejections.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_TRUE(contains(stats.rejections[i], path + expected[i]))
            << "got:      " << stats.rejections[i] << "\nexpected: " << expected[i];
    }
}

TEST(StarCatalog, BadKStarsTextFilesAreErrors)
{
    const std::string junk = writeFile("junk.dat", "this is not a star\nnor is this\n");
    const StarCatalogLoad r = readKStarsTextCatalog(junk);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, junk + ": none of its 2 lines is a valid star")) << r.error;
    const StarCatalogLoad comments = readKStarsTextCatalog(writeFile("comments.dat", "# a\n#b\n"));
    EXPECT_FALSE(comments.ok);
    EXPECT_TRUE(contains(comments.error, "no star lines")) << comments.error;
    const StarCatalogLoad binary = readKStarsTextCatalog(fixture("kstars-binary/namedstars.dat"));
    EXPECT_FALSE(binary.ok);
    EXPECT_TRUE(contains(binary.error, "binary star data, not the text format")) << binary.error;
}

// ---- KStars binary ------------------------------------------------------------------------

void expectBinaryFixtureStars(const StarCatalogLoad& r)
{
    ASSERT_TRUE(r.ok) << r.error;
    const StarCatalog& c = r.catalog;
    EXPECT_EQ(c.stats().rowsRead, 6u);
    EXPECT_EQ(c.stats().rowsRejected, 0u) << c.stats().summary();
    EXPECT_TRUE(c.stats().warnings.empty()) << c.stats().summary();
    ASSERT_EQ(c.stars().size(), 6u);
    // Names come from starnames.dat in order, skipping the record not flagged as named.
    const char* names[] = {"Rigel", "Sirius", "", "Vega", "Betelgeuse", "Polaris"};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(c.stars()[i].name, names[i]) << i;
    const Star& sirius = c.stars()[1];
    EXPECT_EQ(sirius.designation, "alp CMa");
    // Raw integers 6752569 (RA, hours * 1e6) and -1671314 (Dec, degrees * 1e5).
    EXPECT_NEAR(sirius.raDeg, 6.752569 * 15.0, 1e-9);
    EXPECT_NEAR(sirius.decDeg, -16.71314, 1e-9);
    EXPECT_NEAR(sirius.parallaxMas, 379.0, 1e-12);  // raw 3790, scale 10
    EXPECT_NEAR(sirius.vMag, -1.44, 1e-12);         // raw -144, scale 100
    EXPECT_NEAR(sirius.bMinusV, 0.0, 1e-12);
    EXPECT_EQ(sirius.spectralType, "A0");
    EXPECT_NEAR(sirius.pmRaCosDecMasPerYr, -546.0, 1e-12);  // raw -5460 and -12231, scale 10
    EXPECT_NEAR(sirius.pmDecMasPerYr, -1223.1, 1e-12);
    const Star& polaris = c.stars()[5];
    EXPECT_EQ(polaris.designation, "alp UMi");
    EXPECT_NEAR(polaris.decDeg, 89.26414, 1e-9);
    EXPECT_NEAR(polaris.vMag, 2.0, 1e-12);
    EXPECT_EQ(polaris.spectralType, "F7");
}

TEST(StarCatalog, ReadsKStarsBinaryStarDataWithNames)
{
    expectBinaryFixtureStars(readKStarsBinaryCatalog(fixture("kstars-binary/namedstars.dat")));
}

TEST(StarCatalog, ReadsBigEndianKStarsBinaryStarData)
{
    // Byte-order marker "KS": the same records written by a big-endian machine.
    expectBinaryFixtureStars(readKStarsBinaryCatalog(fixture("kstars-binary-be/namedstars.dat")));
}

TEST(StarCatalog, BinaryNamesFileIsOptionalButAnExplicitOneMustExist)
{
    const std::string alone =
        writeFile("alone/namedstars.dat", readBytes(fixture("kstars-binary/namedstars.dat")));
    std::filesystem::remove(std::filesystem::path(alone).parent_path() / "starnames.dat");
    const StarCatalogLoad r = readKStarsBinaryCatalog(alone);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.catalog.stars().size(), 6u);
    EXPECT_EQ(r.catalog.stars()[1].name, "");
    ASSERT_EQ(r.catalog.stats().warnings.size(), 1u);
    EXPECT_TRUE(contains(r.catalog.stats().warnings[0], "5 records are flagged as named"));

    const StarCatalogLoad missing = readKStarsBinaryCatalog(alone, fixture("nowhere.dat"));
    EXPECT_FALSE(missing.ok);
    EXPECT_TRUE(contains(missing.error, fixture("nowhere.dat") + ": cannot open"));
}

// Overwrites bytes of a copy of the fixture.
std::string patched(const std::string& original, std::size_t at, const std::string& bytes)
{
    std::string copy = original;
    copy.replace(at, bytes.size(), bytes);
    return copy;
}

std::string le32(std::uint32_t v)
{
    return std::string{char(v & 0xFF), char((v >> 8) & 0xFF), char((v >> 16) & 0xFF),
                       char(v >> 24)};
}

TEST(StarCatalog, HostileBinaryFilesAreErrorsNotCrashes)
{
    const std::string good = readBytes(fixture("kstars-binary/namedstars.dat"));
    ASSERT_GT(good.size(), 500u);
    // Layout of the fixture (real KStars header): 124 text, "SK", version, uint16 nfields = 11,
    // 11 x 16-byte descriptors from byte 129, uint32 index size at 305, entries from 309.
    struct Case {
        const char* name;
        std::string bytes;
        const char* fragment;
    };
    const Case cases[] = {
        {"magic", patched(good, 0, "XStars"), "not KStars binary data"},
        {"marker", patched(good, 124, "XX"), "bad byte-order marker 0x5858"},
        {"version", patched(good, 126, "\x02"), "format version 2 not supported"},
        {"nfields0", patched(good, 127, std::string("\0\0", 2)), "absurd field count 0"},
        {"nfields", patched(good, 127, "\xFF\xFF"), "absurd field count 65535"},
        {"fieldsize", patched(good, 129 + 10, std::string("\0", 1)), "field 'RA' has size 0"},
        {"negsize", patched(good, 129 + 10, "\xFC"), "field 'RA' has size -4"},
        {"noRA", patched(good, 129, "XX"), "lacks one of the fields"},
        {"RAtype", patched(good, 129 + 11, "\x07"), "field 'RA' has type 7"},
        {"scale0", patched(good, 129 + 12, le32(0)), "field 'RA' has type 5, size 4, scale 0"},
        {"index", patched(good, 305, le32(0xFFFFFFFFu)),
         "index of 4294967295 entries does not fit"},
        {"index0", patched(good, 305, le32(0)), "index of 0 entries"},
        {"id", patched(good, 309 + 12, le32(7)), "index entry 1 has id 7"},
        {"count", patched(good, 309 + 8, le32(0x7FFFFFFF)), "index entry 0 claims 2147483647"},
        {"offset", patched(good, 309 + 4, le32(0xFFFFFF00u)), "outside the"},
        {"before", patched(good, 309 + 4, le32(8)), "outside the"},
        {"truncated", good.substr(0, good.size() - 1), "(truncated?)"},
        {"tiny", good.substr(0, 100), "truncated header (100 bytes)"},
        {"empty", std::string(), "file is empty"},
    };
    for (const Case& c : cases) {
        const std::string path = writeFile(std::string("hostile-") + c.name + ".dat", c.bytes);
        const StarCatalogLoad r =
            readKStarsBinaryCatalog(path, fixture("kstars-binary/starnames.dat"));
        EXPECT_FALSE(r.ok) << c.name;
        EXPECT_TRUE(contains(r.error, path)) << c.name << ": " << r.error;
        EXPECT_TRUE(contains(r.error, c.fragment))
            << c.name << ": " << r.error << "\nexpected: " << c.fragment;
    }
    // Overlapping index entries that claim more records than the file holds.
    std::string overlap = good;
    for (int i = 0; i < 4; ++i) {
        overlap.replace(309 + 12 * i + 4, 4, good.substr(309 + 4, 4));  // all at one offset
        overlap.replace(309 + 12 * i + 8, 4, le32(6));
    }
    const StarCatalogLoad o = readKStarsBinaryCatalog(writeFile("hostile-overlap.dat", overlap));
    EXPECT_FALSE(o.ok);
    EXPECT_TRUE(contains(o.error, "index claims 24 records, more than the file can hold"))
        << o.error;
}

TEST(StarCatalog, EveryTruncationOfABinaryFileIsAnError)
{
    const std::string good = readBytes(fixture("kstars-binary/namedstars.dat"));
    const std::string names = fixture("kstars-binary/starnames.dat");
    for (std::size_t n = 0; n < good.size(); ++n) {
        const std::string path = writeFile("truncated.dat", good.substr(0, n));
        const StarCatalogLoad r = readKStarsBinaryCatalog(path, names);
        EXPECT_FALSE(r.ok) << n;
        EXPECT_TRUE(contains(r.error, path)) << n << ": " << r.error;
    }
}

TEST(StarCatalog, BadBinaryRecordsAreRejectedOneByOne)
{
    const std::string good = readBytes(fixture("kstars-binary/namedstars.dat"));
    // The first index entry's offset is the first record (Rigel); put its RA at 30 h and its
    // magnitude (int16 at record byte 24) at 327.67.
    const std::uint32_t first = std::uint32_t((unsigned char)good[313]) |
                                std::uint32_t((unsigned char)good[314]) << 8 |
                                std::uint32_t((unsigned char)good[315]) << 16;
    std::string bad = patched(good, first, le32(30000000));
    bad = patched(bad, first + 32 + 24, "\xFF\x7F");  // Sirius, the second record
    const std::string path = writeFile("bad-records/namedstars.dat", bad);
    const StarCatalogLoad r = readKStarsBinaryCatalog(path, fixture("kstars-binary/starnames.dat"));
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.catalog.stats().rowsRead, 6u);
    EXPECT_EQ(r.catalog.stats().rowsRejected, 2u);
    ASSERT_EQ(r.catalog.stats().rejections.size(), 2u);
    EXPECT_TRUE(
        contains(r.catalog.stats().rejections[0],
                 path + ": record 0 (byte " + std::to_string(first) + "): RA 30 h out of range"))
        << r.catalog.stats().rejections[0];
    EXPECT_TRUE(contains(r.catalog.stats().rejections[1], "record 1"));
    EXPECT_TRUE(contains(r.catalog.stats().rejections[1], "magnitude 327.67 implausible"));
    // Names stay with their records even when a record before them is rejected.
    EXPECT_EQ(r.catalog.stars()[1].name, "Vega");
}

TEST(StarCatalog, RandomlyCorruptedBinaryFilesNeverCrash)
{
    const std::string good = readBytes(fixture("kstars-binary/namedstars.dat"));
    const std::string names = fixture("kstars-binary/starnames.dat");
    std::uint32_t state = 12345;  // a fixed LCG, so a failure reproduces
    auto next = [&] { return state = state * 1664525u + 1013904223u; };
    int loaded = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        std::string bytes = good;
        const int flips = 1 + int(next() % 4);
        for (int k = 0; k < flips; ++k) bytes[next() % bytes.size()] = char(next() >> 24);
        const StarCatalogLoad r = readKStarsBinaryCatalog(writeFile("fuzz.dat", bytes), names);
        if (!r.ok) continue;
        ++loaded;
        for (const Star& s : r.catalog.stars()) {
            // Whatever survives the checks is a star somewhere on the sky.
            EXPECT_TRUE(s.raDeg >= 0.0 && s.raDeg < 360.0) << trial;
            EXPECT_TRUE(s.decDeg >= -90.0 && s.decDeg <= 90.0) << trial;
            EXPECT_TRUE(std::isfinite(glm::length(s.positionPc))) << trial;
        }
    }
    EXPECT_GT(loaded, 0);  // most flips land in records or padding and leave a loadable file
}

// ---- format detection ---------------------------------------------------------------------

TEST(StarCatalog, LoadRecognisesEachFormatByContent)
{
    const StarCatalogLoad csv = loadStarCatalog(fixture("stars-good.csv"));
    ASSERT_TRUE(csv.ok) << csv.error;
    EXPECT_EQ(csv.catalog.stars().size(), 7u);
    const StarCatalogLoad text = loadStarCatalog(fixture("kstars-text-mini.dat"));
    ASSERT_TRUE(text.ok) << text.error;
    EXPECT_EQ(text.catalog.stars().size(), 9u);
    const StarCatalogLoad binary = loadStarCatalog(fixture("kstars-binary/namedstars.dat"));
    ASSERT_TRUE(binary.ok) << binary.error;
    EXPECT_EQ(binary.catalog.stars().size(), 6u);
    EXPECT_EQ(binary.catalog.stars()[1].name, "Sirius");

    const StarCatalogLoad names = loadStarCatalog(fixture("kstars-binary/starnames.dat"));
    EXPECT_FALSE(names.ok);
    EXPECT_TRUE(contains(names.error, "is a KStars star-names file")) << names.error;
    const std::string prose = writeFile("prose.txt", "Dear reader\nthis is a letter\n");
    const StarCatalogLoad unknown = loadStarCatalog(prose);
    EXPECT_FALSE(unknown.ok);
    EXPECT_TRUE(contains(unknown.error, prose + ": not a star catalogue format")) << unknown.error;
    const StarCatalogLoad empty = loadStarCatalog(writeFile("empty.dat", ""));
    EXPECT_FALSE(empty.ok);
    EXPECT_TRUE(contains(empty.error, "file is empty"));
    const StarCatalogLoad missing = loadStarCatalog(fixture("absent.dat"));
    EXPECT_FALSE(missing.ok);
    EXPECT_TRUE(contains(missing.error, fixture("absent.dat") + ": cannot open"));
}

// ---- the real catalogue (after tools/fetch-star-catalog) ----------------------------------

std::string realCatalog(const std::string& name)
{
    return std::string(NEBULA_TESTS_DIR) + "/../catalogs/stars/" + name;
}

TEST(StarCatalog, RealKStarsCatalogueLoadsCompletely)
{
    const std::string path = realCatalog("stars.dat");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "run tools/fetch-star-catalog first";
    const StarCatalogLoad r = loadStarCatalog(path);
    ASSERT_TRUE(r.ok) << r.error;
    const StarCatalog& c = r.catalog;
    // kstars-data 3.6.2 (Debian 12): 125,982 star lines, all well-formed.
    EXPECT_EQ(c.stats().rowsRead, 125982u);
    EXPECT_EQ(c.stats().rowsRejected, 0u) << c.stats().summary();
    EXPECT_EQ(c.stars().size(), 125982u);

    struct Known {
        const char* name;
        double vMag, bv, parallaxMas;
        const char* spectral;
    };
    // Hipparcos (ESA 1997) values as this file has them (V to 0.01, B-V to 0.01, plx to 0.1).
    const Known known[] = {
        {"Sirius", -1.44, 0.01, 379.2, "A0"}, {"Betelgeuse", 0.45, 1.50, 7.6, "M2"},
        {"Vega", 0.03, 0.00, 128.9, "A0"},    {"Polaris", 1.97, 0.64, 7.6, "F7"},
        {"Rigel", 0.18, -0.03, 4.2, "B8"},
    };
    for (const Known& k : known) {
        const Star& s = findOrFail(c, k.name);
        EXPECT_EQ(s.vMag, k.vMag) << k.name;
        EXPECT_EQ(s.bMinusV, k.bv) << k.name;
        EXPECT_EQ(s.parallaxMas, k.parallaxMas) << k.name;
        EXPECT_EQ(s.spectralType, k.spectral) << k.name;
    }
    const Star& sirius = findOrFail(c, "Sirius");
    EXPECT_NEAR(glm::length(sirius.positionPc), 2.637, 0.001);
    // Sirius is the brightest star in the catalogue.
    for (const Star& s : c.stars()) EXPECT_GE(s.vMag, sirius.vMag) << s.name;
    std::size_t atInfinity = 0;
    for (const Star& s : c.stars()) atInfinity += s.atInfinity ? 1 : 0;
    EXPECT_EQ(atInfinity, 1374u);  // lines with parallax 00000.0
}

TEST(StarCatalog, RealKStarsBinaryCataloguesLoad)
{
    const std::string named = realCatalog("namedstars.dat");
    const std::string unnamed = realCatalog("unnamedstars.dat");
    if (!std::filesystem::exists(named) || !std::filesystem::exists(unnamed)) {
        GTEST_SKIP() << "run tools/fetch-star-catalog first";
    }
    const StarCatalogLoad n = loadStarCatalog(named);
    ASSERT_TRUE(n.ok) << n.error;
    EXPECT_EQ(n.catalog.stars().size(), 1615u);  // kstars-data 3.6.2
    EXPECT_EQ(n.catalog.stats().rowsRejected, 0u) << n.catalog.stats().summary();
    EXPECT_TRUE(n.catalog.stats().warnings.empty()) << n.catalog.stats().summary();
    const Star& sirius = findOrFail(n.catalog, "Sirius");
    EXPECT_EQ(sirius.designation, "alp CMa");
    EXPECT_NEAR(sirius.vMag, -1.44, 1e-12);
    const StarCatalogLoad u = loadStarCatalog(unnamed);
    ASSERT_TRUE(u.ok) << u.error;
    EXPECT_EQ(u.catalog.stars().size(), 41249u);
    EXPECT_EQ(u.catalog.stats().rowsRejected, 0u) << u.catalog.stats().summary();
}

}  // namespace
}  // namespace nebula
