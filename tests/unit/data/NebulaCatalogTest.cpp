// NebulaCatalog: the curated catalogs/nebulae.csv, lookups by any identifier, positions and
// physical sizes, and bad rows and files.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <set>
#include <string>

#include "data/NebulaCatalog.h"
#include "physics/coordinates.h"

namespace nebula {
namespace {

std::string realCatalogPath() { return std::string(NEBULA_TESTS_DIR) + "/../catalogs/nebulae.csv"; }

std::string fixture(const std::string& name)
{
    return std::string(NEBULA_TESTS_DIR) + "/data/nebulae/" + name;
}

std::string writeFile(const std::string& name, const std::string& bytes)
{
    const std::string path = std::string(NEBULA_TEST_OUTPUT_DIR) + "/nebulae-" + name;
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}

bool contains(const std::string& text, const std::string& fragment)
{
    return text.find(fragment) != std::string::npos;
}

const NebulaCatalog& realCatalog()
{
    static const NebulaCatalogLoad load = loadNebulaCatalog(realCatalogPath());
    return load.catalog;
}

TEST(NebulaCatalog, TheCuratedCatalogueLoadsCleanly)
{
    const NebulaCatalogLoad r = loadNebulaCatalog(realCatalogPath());
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.catalog.stats().rowsRejected, 0u) << r.catalog.stats().summary();
    EXPECT_GE(r.catalog.nebulae().size(), 30u);
    EXPECT_EQ(r.catalog.nebulae().size(), r.catalog.stats().rowsRead);
    std::set<NebulaType> types;
    for (const CatalogNebula& n : r.catalog.nebulae()) {
        types.insert(n.type);
        EXPECT_FALSE(n.distanceSource.empty()) << n.name;
        EXPECT_GT(n.distancePc, 0.0) << n.name;
        EXPECT_GT(n.majorArcmin, 0.0) << n.name;
        EXPECT_LE(n.minorArcmin, n.majorArcmin) << n.name;
        EXPECT_EQ(n.ids.front(), n.name);
    }
    // Emission, reflection, dark, planetary nebulae and supernova remnants are all there.
    EXPECT_EQ(types.size(), 5u);
}

TEST(NebulaCatalog, FindsByAnyIdentifierIgnoringCaseAndSpaces)
{
    const NebulaCatalog& c = realCatalog();
    const CatalogNebula* m42 = c.find("M42");
    ASSERT_NE(m42, nullptr);
    EXPECT_EQ(m42->name, "Orion Nebula");
    for (const char* id :
         {"m42", "M 42", "NGC1976", "ngc 1976", "Orion Nebula", "ORION  NEBULA", " orionnebula "}) {
        EXPECT_EQ(c.find(id), m42) << id;
    }
    EXPECT_EQ(m42->type, NebulaType::Emission);
    ASSERT_NE(c.find("M43"), nullptr);
    EXPECT_NE(c.find("M43"), m42);
    EXPECT_EQ(c.find("De Mairan's Nebula"), c.find("NGC 1982"));
    ASSERT_NE(c.find("B33"), nullptr);
    EXPECT_EQ(c.find("horsehead nebula"), c.find("Barnard 33"));
    EXPECT_EQ(c.find("B33")->type, NebulaType::Dark);
    EXPECT_EQ(c.find("NGC 6960")->type, NebulaType::SupernovaRemnant);
    EXPECT_EQ(c.find("M57")->type, NebulaType::Planetary);
    EXPECT_EQ(c.find("IC 2118")->type, NebulaType::Reflection);
    EXPECT_EQ(c.find("M999"), nullptr);
    EXPECT_EQ(c.find(""), nullptr);
}

TEST(NebulaCatalog, OrionNebulaSitsWhereItsRaDecAndDistancePutIt)
{
    const CatalogNebula* m42 = realCatalog().find("M42");
    ASSERT_NE(m42, nullptr);
    EXPECT_EQ(m42->distancePc, 414.0);  // Menten et al. 2007
    // 414 pc toward RA 83.8221, Dec -5.3911 (d cos(dec) cos(ra), d cos(dec) sin(ra), d sin(dec),
    // evaluated separately). 1 pc is 0.25 % in distance or 0.14 deg in direction: a wrong axis,
    // sign, unit or distance is far outside it.
    const glm::dvec3 expected(44.3559, 409.7751, -38.8968);
    EXPECT_LT(glm::length(m42->positionPc() - expected), 1.0);
    // The Galactic view of the same point: Orion is 19.4 deg below the plane, toward l = 209.
    const Galactic g = equatorialToGalactic({m42->raDeg, m42->decDeg});
    EXPECT_NEAR(g.lDeg, 209.01, 0.02);  // SIMBAD, to the 0.01 deg it gives
    EXPECT_NEAR(g.bDeg, -19.38, 0.02);
}

TEST(NebulaCatalog, PhysicalSizeFromAngularSizeAndDistance)
{
    // 2 d tan(theta / 2): M42's 90' at 414 pc is 10.84 pc (evaluated separately).
    const CatalogNebula* m42 = realCatalog().find("M42");
    ASSERT_NE(m42, nullptr);
    EXPECT_NEAR(m42->majorSizePc(), 10.8391, 1e-4);
    EXPECT_NEAR(m42->minorSizePc(), physicalSizePc(60.0, 414.0), 1e-12);
    // 90 degrees across at distance d spans exactly 2 d; 1' at 1 kpc is 0.2909 pc.
    EXPECT_NEAR(physicalSizePc(5400.0, 100.0), 200.0, 1e-9);
    EXPECT_NEAR(physicalSizePc(1.0, 1000.0), 0.290888, 1e-6);
    EXPECT_EQ(physicalSizePc(0.0, 1000.0), 0.0);
}

TEST(NebulaCatalog, DefaultSceneNeighbourhoodHasLiteratureDistances)
{
    const NebulaCatalog& c = realCatalog();
    struct Case {
        const char* id;
        double minPc, maxPc;
    };
    // Ranges from the literature (catalogs/README.md): the reference catalogue had zeros for
    // several of these and 380 pc for the Cat's Paw, so these catch a regression to it.
    const Case cases[] = {
        {"M42", 385, 420},
        {"M43", 385, 420},
        {"M78", 380, 440},
        {"Flame Nebula", 350, 450},
        {"Horsehead Nebula", 350, 450},
        {"Witch Head Nebula", 200, 300},
        {"Merope Nebula", 130, 140},
        {"Crab Nebula", 1500, 2500},
        {"M57", 700, 900},
        {"Helix Nebula", 190, 220},
        {"M27", 370, 420},
        {"Carina Nebula", 2200, 2400},
        {"Cat's Paw Nebula", 1200, 1800},
        {"Tarantula Nebula", 49000, 51000},
        {"Veil Nebula", 700, 760},
    };
    for (const Case& k : cases) {
        const CatalogNebula* n = c.find(k.id);
        ASSERT_NE(n, nullptr) << k.id;
        EXPECT_GE(n->distancePc, k.minPc) << k.id;
        EXPECT_LE(n->distancePc, k.maxPc) << k.id;
        EXPECT_NEAR(glm::length(n->positionPc()), n->distancePc, 1e-9 * n->distancePc) << k.id;
    }
}

TEST(NebulaCatalog, BadRowsAreReportedWithLineNumbers)
{
    const std::string path = fixture("bad-rows.csv");
    const NebulaCatalogLoad r = loadNebulaCatalog(path);
    ASSERT_TRUE(r.ok) << r.error;
    const CatalogLoadStats& stats = r.catalog.stats();
    EXPECT_EQ(stats.rowsRead, 13u);
    EXPECT_EQ(stats.rowsRejected, 11u) << stats.summary();
    ASSERT_EQ(r.catalog.nebulae().size(), 2u);
    ASSERT_EQ(stats.rejections.size(), kMaxReportedRejections);  // 11 bad: the first 10 spelled out
    const std::string expected[] = {
        ":4: type 'hii' is not one of emission, reflection, dark, planetary, supernova_remnant",
        ":5: right ascension \"25h\": hours must be 0-23, got 25",
        ":6: declination \"-95\": must be within -90..+90 degrees",
        ":7: distance_pc 0 is out of range",
        ":8: distance_pc 'far' is not a number",
        ":9: distance_source is empty",
        ":10: minor_arcmin 20 is larger than major_arcmin 10",
        ":11: major_arcmin 0 is out of range",
        ":12: identifier 'good one' is already used by Good (line 3)",
        ":13: has 4 fields, the header 9",
    };
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_TRUE(contains(stats.rejections[i], path + expected[i]))
            << "got:      " << stats.rejections[i] << "\nexpected: " << expected[i];
    }
    EXPECT_TRUE(contains(stats.summary(), "and 1 more"));  // line 14: the empty name
    // The last row: sexagesimal position, minor size left empty means round.
    const CatalogNebula* round = r.catalog.find("R1");
    ASSERT_NE(round, nullptr);
    EXPECT_NEAR(round->raDeg, (5 + 35 / 60.0 + 17.3 / 3600.0) * 15.0, 1e-9);
    EXPECT_NEAR(round->decDeg, -(5 + 23 / 60.0 + 28 / 3600.0), 1e-9);
    EXPECT_EQ(round->minorArcmin, 12.0);
    EXPECT_EQ(round->line, 15u);
    // A rejected row leaves none of its identifiers behind.
    EXPECT_EQ(r.catalog.find("B9"), nullptr);
    EXPECT_EQ(r.catalog.find("good one"), r.catalog.find("G1"));
}

TEST(NebulaCatalog, BadFilesAreClearErrorsNamingTheFile)
{
    struct Case {
        std::string path, fragment;
    };
    const Case cases[] = {
        {fixture("missing.csv"), "cannot open (No such file or directory)"},
        {writeFile("empty.csv", ""), "file is empty"},
        {writeFile("comments.csv", "# nothing\n\n"), "has no header line"},
        {fixture("bad-header.csv"), ":1: unknown column 'ra'"},
        {writeFile("lacking.csv", "name,ids,type,ra_deg,dec_deg,distance_pc,major_arcmin\n"),
         "header lacks column 'distance_source'"},
        {writeFile("header-only.csv",
                   "name,ids,type,ra_deg,dec_deg,distance_pc,distance_source,major_arcmin\n"),
         "no valid nebula rows"},
        {writeFile("all-bad.csv",
                   "name,ids,type,ra_deg,dec_deg,distance_pc,distance_source,major_arcmin\n"
                   "X,X,gas,1,1,1,S,1\n"),
         "no valid nebula rows; first: "},
        {writeFile("nul.csv", std::string("name\0", 5)), "NUL bytes"},
        {std::string(NEBULA_TEST_OUTPUT_DIR), "is a directory"},
    };
    for (const Case& k : cases) {
        const NebulaCatalogLoad r = loadNebulaCatalog(k.path);
        EXPECT_FALSE(r.ok) << k.path;
        EXPECT_TRUE(contains(r.error, k.path)) << r.error;
        EXPECT_TRUE(contains(r.error, k.fragment)) << r.error << "\nexpected: " << k.fragment;
    }
}

TEST(NebulaCatalog, TypeNamesRoundTrip)
{
    for (NebulaType t : {NebulaType::Emission, NebulaType::Reflection, NebulaType::Dark,
                         NebulaType::Planetary, NebulaType::SupernovaRemnant}) {
        NebulaType parsed = NebulaType::Emission;
        ASSERT_TRUE(parseNebulaType(nebulaTypeName(t), parsed)) << nebulaTypeName(t);
        EXPECT_EQ(parsed, t);
    }
    NebulaType untouched = NebulaType::Dark;
    EXPECT_TRUE(parseNebulaType("Reflection", untouched));  // any case
    EXPECT_FALSE(parseNebulaType("HII", untouched));
    EXPECT_FALSE(parseNebulaType("", untouched));
    EXPECT_EQ(untouched, NebulaType::Reflection);
}

}  // namespace
}  // namespace nebula
