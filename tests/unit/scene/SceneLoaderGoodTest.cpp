// Valid scene files: every value lands in its struct, defaults fill the rest, and the file's
// folder is kept for relative paths.

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <stdexcept>

#include "SceneTestUtil.h"
#include "data/NebulaCatalog.h"
#include "physics/coordinates.h"
#include "scene/SceneLoader.h"
#include "scene/SceneText.h"

namespace nebula {
namespace {

using test::allErrors;
using test::sceneFixture;

TEST(SceneLoaderGood, FullFileRoundTripsEveryKey)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/full.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const Scene& s = result.scene;

    EXPECT_EQ(s.render.width, 320);
    EXPECT_EQ(s.render.height, 200);
    EXPECT_EQ(s.render.steps, 64);
    EXPECT_DOUBLE_EQ(s.render.exposure, -1.5);
    EXPECT_EQ(s.render.toneMap, ToneMap::Reinhard);
    EXPECT_FALSE(s.render.jitter);
    EXPECT_EQ(s.render.jitterSeed, 4294967295u);
    EXPECT_EQ(s.render.background, glm::dvec3(0.01, 0.02, 0.03));

    EXPECT_EQ(s.camera.position, glm::dvec3(1.0, -40.0, 2.5));
    EXPECT_EQ(s.camera.lookAt, glm::dvec3(0.5, 0.0, 1.0));
    EXPECT_EQ(s.camera.up, glm::dvec3(0.0, 0.0, 2.0));
    EXPECT_DOUBLE_EQ(s.camera.fovDegrees, 60.0);

    EXPECT_EQ(s.animation.frames, 24);
    EXPECT_DOUBLE_EQ(s.animation.orbitDegrees, 90.0);

    ASSERT_EQ(s.nebulae.size(), 2u);
    const NebulaSettings& n = s.nebulae[0];
    EXPECT_EQ(n.name, "orion");
    EXPECT_EQ(n.position, glm::dvec3(3.0, 4.0, 5.0));
    EXPECT_EQ(n.rotationDegrees, glm::dvec3(10.0, 20.0, 30.0));
    EXPECT_DOUBLE_EQ(n.sizePc, 12.5);

    const GeneratorParams& g = n.generator;
    EXPECT_EQ(g.seed, 42u);
    EXPECT_EQ(g.resolution, 64);
    EXPECT_EQ(g.octaves, 4);
    EXPECT_DOUBLE_EQ(g.baseFrequency, 3.0);
    EXPECT_DOUBLE_EQ(g.turbulence, 0.25);
    EXPECT_DOUBLE_EQ(g.cavityRadius, 0.1);
    EXPECT_DOUBLE_EQ(g.shellRadius, 0.3);
    EXPECT_DOUBLE_EQ(g.shellThickness, 0.05);
    EXPECT_DOUBLE_EQ(g.shellDensity, 2.0);
    EXPECT_DOUBLE_EQ(g.emissionStrength, 0.5);

    const EmissionAbsorption& o = n.optics;
    EXPECT_DOUBLE_EQ(o.densityScale, 8.0);
    EXPECT_EQ(o.extinctionRatio, glm::dvec3(1.3, 1.0, 0.75));
    EXPECT_EQ(o.dustColor, glm::dvec3(0.1, 0.09, 0.08));
    EXPECT_EQ(o.emissionColor, glm::dvec3(0.9, 0.3, 0.4));
    EXPECT_DOUBLE_EQ(o.emissionStrength, 5.0);

    // The second nebula sets only two keys; the rest must be the struct defaults.
    const NebulaSettings& r = s.nebulae[1];
    const NebulaSettings defaults;
    EXPECT_EQ(r.name, "rosette");
    EXPECT_EQ(r.position, glm::dvec3(-20.0, 0.0, 0.0));
    EXPECT_DOUBLE_EQ(r.sizePc, defaults.sizePc);
    EXPECT_EQ(r.generator.seed, defaults.generator.seed);
    EXPECT_EQ(r.generator.resolution, defaults.generator.resolution);
    EXPECT_DOUBLE_EQ(r.optics.densityScale, defaults.optics.densityScale);
}

TEST(SceneLoaderGood, MinimalFileTakesAllDefaults)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/minimal.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const Scene& s = result.scene;
    const Scene d;

    EXPECT_EQ(s.render.width, d.render.width);
    EXPECT_EQ(s.render.height, d.render.height);
    EXPECT_EQ(s.render.steps, d.render.steps);
    EXPECT_EQ(s.render.exposure, d.render.exposure);
    EXPECT_EQ(s.render.toneMap, d.render.toneMap);
    EXPECT_EQ(s.render.jitter, d.render.jitter);
    EXPECT_EQ(s.render.jitterSeed, d.render.jitterSeed);
    EXPECT_EQ(s.render.background, d.render.background);
    EXPECT_EQ(s.camera.position, d.camera.position);
    EXPECT_EQ(s.camera.lookAt, d.camera.lookAt);
    EXPECT_EQ(s.camera.up, d.camera.up);
    EXPECT_EQ(s.camera.fovDegrees, d.camera.fovDegrees);
    EXPECT_EQ(s.animation.frames, d.animation.frames);
    EXPECT_EQ(s.animation.orbitDegrees, d.animation.orbitDegrees);
    EXPECT_TRUE(s.nebulae.empty());
}

TEST(SceneLoaderGood, InlineTablesAndDottedKeysAreAccepted)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/inline_tables.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const Scene& s = result.scene;
    EXPECT_EQ(s.render.width, 64);
    EXPECT_EQ(s.render.height, 48);
    EXPECT_EQ(s.camera.position, glm::dvec3(0.0, -10.0, 0.0));
    EXPECT_DOUBLE_EQ(s.camera.fovDegrees, 30.0);
    ASSERT_EQ(s.nebulae.size(), 2u);
    EXPECT_EQ(s.nebulae[0].name, "a");
    EXPECT_DOUBLE_EQ(s.nebulae[0].sizePc, 2.0);
    EXPECT_EQ(s.nebulae[0].generator.seed, 5u);
    EXPECT_EQ(s.nebulae[0].generator.resolution, 16);
    EXPECT_EQ(s.nebulae[1].name, "b");
    EXPECT_DOUBLE_EQ(s.nebulae[1].optics.densityScale, 0.5);
}

TEST(SceneLoaderGood, FileKeepsItsPathAndFolder)
{
    // A relative path stays relative: later data-file keys resolve against the folder the user
    // named, from wherever they run.
    const std::string path = sceneFixture("good/minimal.toml");
    const SceneLoadResult result = loadSceneFile(path);
    ASSERT_TRUE(result.ok()) << allErrors(result);
    EXPECT_EQ(result.scene.sourcePath, path);
    EXPECT_EQ(result.scene.baseDirectory, sceneFixture("good"));
}

TEST(SceneLoaderGood, StringKeepsTheGivenBaseDirectory)
{
    const SceneLoadResult fromText = loadSceneString("[camera]\n", "inline", "scenes/sub");
    ASSERT_TRUE(fromText.ok()) << allErrors(fromText);
    EXPECT_EQ(fromText.scene.sourcePath, "inline");
    EXPECT_EQ(fromText.scene.baseDirectory, "scenes/sub");

    EXPECT_EQ(loadSceneString("[camera]\n", "inline").scene.baseDirectory, ".");
}

TEST(SceneLoaderGood, IntegersAreAcceptedForNumbers)
{
    const SceneLoadResult result = loadSceneString(
        "[render]\nexposure = 2\n[camera]\nfov_deg = 90\nposition = [0, -5, 0]\n", "ints.toml");
    ASSERT_TRUE(result.ok()) << allErrors(result);
    EXPECT_DOUBLE_EQ(result.scene.render.exposure, 2.0);
    EXPECT_DOUBLE_EQ(result.scene.camera.fovDegrees, 90.0);
    EXPECT_EQ(result.scene.camera.position, glm::dvec3(0.0, -5.0, 0.0));
}

TEST(SceneLoaderGood, BoundsAreInclusiveWhereTheSchemaSaysSo)
{
    const SceneLoadResult result = loadSceneString(
        "[render]\nwidth = 16\nheight = 16384\nsteps = 4096\njitter_seed = 0\n"
        "[camera]\nfov_deg = 179\n"
        "[[nebula]]\nname = \"n\"\nsize_pc = 100000\n"
        "[nebula.generator]\nresolution = 512\ncavity_radius = 0\nshell_radius = 0.5\n",
        "edges.toml");
    EXPECT_TRUE(result.ok()) << allErrors(result);
}

TEST(SceneLoaderGood, DescribeSceneSummarisesTheScene)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/full.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const std::string text = describeScene(result.scene);
    EXPECT_NE(text.find("good/full.toml"), std::string::npos) << text;
    EXPECT_NE(text.find("320 x 200 px"), std::string::npos) << text;
    EXPECT_NE(text.find("64 ray steps"), std::string::npos) << text;
    EXPECT_NE(text.find("-1.5 stops, tone map reinhard"), std::string::npos) << text;
    EXPECT_NE(text.find("position (1, -40, 2.5) pc"), std::string::npos) << text;
    EXPECT_NE(text.find("fov 60 deg"), std::string::npos) << text;
    EXPECT_NE(text.find("24 frames, orbit 90 deg"), std::string::npos) << text;
    EXPECT_NE(text.find("nebulae: 2"), std::string::npos) << text;
    EXPECT_NE(text.find("orion: position (3, 4, 5) pc, size 12.5 pc, generator seed 42 "
                        "resolution 64^3, emission_absorption, density_scale 8"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("rosette:"), std::string::npos) << text;
}

TEST(SceneLoaderGood, DescribeSceneSaysWhenThereAreNoNebulae)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/minimal.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const std::string text = describeScene(result.scene);
    EXPECT_NE(text.find("nebulae: none"), std::string::npos) << text;
    // Default camera: 30 pc from the origin it looks at.
    EXPECT_NE(text.find("30 pc from look_at"), std::string::npos) << text;
    EXPECT_NE(text.find("1 frame\n"), std::string::npos) << text;
}

TEST(SceneLoaderGood, StarsTableAndStarEntries)
{
    const std::string path = sceneFixture("good/stars.toml");
    const SceneLoadResult result = loadSceneFile(path);
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const Scene& s = result.scene;
    EXPECT_TRUE(s.stars.present);
    EXPECT_TRUE(s.stars.enabled);  // default when the table is there
    EXPECT_EQ(s.stars.catalog, "../../stars/stars-good.csv");
    EXPECT_DOUBLE_EQ(s.stars.magLimit, 6.5);
    EXPECT_DOUBLE_EQ(s.stars.brightness, 1.5);
    ASSERT_EQ(s.starList.size(), 2u);
    EXPECT_EQ(s.starList[0].name, "central");
    EXPECT_EQ(s.starList[0].position, glm::dvec3(1.0, 2.0, 3.0));
    EXPECT_DOUBLE_EQ(s.starList[0].absMag, -4.5);
    EXPECT_DOUBLE_EQ(s.starList[0].bv, -0.3);
    EXPECT_EQ(s.starList[1].name, "");
    EXPECT_DOUBLE_EQ(s.starList[1].bv, kDefaultStarBv);  // default: the Sun's colour
}

TEST(SceneLoaderGood, NoStarsTableMeansNoCatalogue)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/minimal.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    EXPECT_FALSE(result.scene.stars.present);
    EXPECT_TRUE(result.scene.starList.empty());
}

// The repository's nebula catalogue, read directly: what the loader must agree with.
const CatalogNebula& catalogEntry(const std::string& id)
{
    static const NebulaCatalogLoad load =
        loadNebulaCatalog(std::string(NEBULA_TESTS_DIR) + "/../catalogs/nebulae.csv");
    const CatalogNebula* found = load.ok ? load.catalog.find(id) : nullptr;
    if (!found) throw std::runtime_error("catalogue entry missing: " + id);
    return *found;
}

TEST(SceneLoaderSky, CatalogueNebulaLandsAtTheCataloguePosition)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/sky_placement.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const Scene& s = result.scene;
    ASSERT_EQ(s.nebulae.size(), 4u);
    const CatalogNebula& m42 = catalogEntry("M42");
    // Both sides compute the same double expression; 1e-9 pc (~3e4 km) only absorbs rounding.
    EXPECT_LT(glm::length(s.nebulae[0].position - m42.positionPc()), 1e-9);
    EXPECT_EQ(s.nebulae[0].name, "Orion Nebula");  // the catalogue's name when none is given
    EXPECT_EQ(s.nebulae[0].catalog, "M42");
    // Size from the major angular size: 2 d tan(theta / 2), 90' at 414 pc = 10.84 pc.
    // 1e-12 relative: the same formula evaluated twice.
    EXPECT_NEAR(s.nebulae[0].sizePc, physicalSizePc(90.0, 414.0), 1e-12 * m42.majorSizePc());
    EXPECT_NEAR(s.nebulae[0].sizePc, 10.839, 1e-3);  // independent check, to the 3 digits shown

    // An explicit size_pc wins over the catalogue's; the explicit name is kept.
    EXPECT_EQ(s.nebulae[1].name, "flame, sized by hand");
    EXPECT_DOUBLE_EQ(s.nebulae[1].sizePc, 2.5);
    EXPECT_LT(glm::length(s.nebulae[1].position - catalogEntry("NGC 2024").positionPc()), 1e-9);

    // look_at_catalog looks at the catalogue position (same expression: rounding only).
    EXPECT_LT(glm::length(s.camera.lookAt - m42.positionPc()), 1e-9);
}

TEST(SceneLoaderSky, RaDecStringsAndDegreesAgree)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("good/sky_placement.toml"));
    ASSERT_TRUE(result.ok()) << allErrors(result);
    const NebulaSettings& strings = result.scene.nebulae[2];
    const NebulaSettings& degrees = result.scene.nebulae[3];
    // "05h35m18s" = 83.825 deg and "-05d23m24s" = -5.39 deg exactly in decimal; parsing sums
    // fields in binary, so allow a few ulps of an angle (1e-12 deg) times 414 pc.
    EXPECT_NEAR(*strings.sky.raDeg, 83.825, 1e-12);
    EXPECT_NEAR(*strings.sky.decDeg, -5.39, 1e-12);
    EXPECT_LT(glm::length(strings.position - degrees.position), 1e-9);
    EXPECT_NEAR(glm::length(degrees.position), 414.0, 1e-9);  // rounding of 414 * unit vector
    // The camera used the same strings at 100 pc: on the same line of sight.
    const glm::dvec3 camera = result.scene.camera.position;
    EXPECT_NEAR(glm::length(camera), 100.0, 1e-9);
    EXPECT_LT(glm::length(glm::normalize(camera) - glm::normalize(degrees.position)), 1e-12);
}

TEST(SceneLoaderSky, GalacticAndEquatorialGiveTheSamePoint)
{
    const Galactic g = equatorialToGalactic({83.825, -5.39});
    const std::string text = "[camera]\ngalactic_l_deg = " + formatNumber(g.lDeg) +
                             "\ngalactic_b_deg = " + formatNumber(g.bDeg) +
                             "\ndistance_pc = 414.0\nlook_at = [0.0, 0.0, 0.0]\n"
                             "[[nebula]]\nname = \"eq\"\nra = 83.825\ndec = -5.39\n"
                             "distance_pc = 414.0\n"
                             "[[nebula]]\nname = \"gal\"\ngalactic_l_deg = " +
                             formatNumber(g.lDeg) + "\ngalactic_b_deg = " + formatNumber(g.bDeg) +
                             "\ndistance_pc = 414.0\n";
    const SceneLoadResult result = loadSceneString(text, "galactic.toml");
    ASSERT_TRUE(result.ok()) << text << allErrors(result);
    const glm::dvec3 eq = result.scene.nebulae[0].position;
    const glm::dvec3 gal = result.scene.nebulae[1].position;
    // Two rotations (there and back) in double: ~1e-15 relative, 1e-6 pc is far above that and
    // far below anything visible (a nebula is parsecs across).
    EXPECT_LT(glm::length(eq - gal), 1e-6);
    EXPECT_LT(glm::length(result.scene.camera.position - eq), 1e-6);
}

TEST(SceneLoaderSky, NameIsRequiredWithoutCatalogue)
{
    const SceneLoadResult result = loadSceneString(
        "[camera]\n[[nebula]]\nra = 10.0\ndec = 0.0\ndistance_pc = 5.0\n", "x.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_NE(result.errors[0].message.find("missing required key 'name'"), std::string::npos);
}

TEST(SceneLoaderSky, CatalogueNamesMustStayUnique)
{
    const SceneLoadResult result = loadSceneString(
        "[camera]\n[[nebula]]\ncatalog = \"M42\"\n[[nebula]]\nname = \"Orion Nebula\"\n",
        "dup.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].keyPath, "nebula[1].name");
    EXPECT_NE(result.errors[0].message.find("already the name of nebula[0] at line 3"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderSky, CameraSkyPositionIsCheckedAgainstLookAt)
{
    // The look_at == position rule must see the resolved position, not the default one.
    const SceneLoadResult result = loadSceneString(
        "[camera]\nra = 0.0\ndec = 0.0\ndistance_pc = 2.0\nlook_at = [2.0, 0.0, 0.0]\n",
        "cam.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_NE(result.errors[0].message.find("expected look_at to differ from position"),
              std::string::npos)
        << allErrors(result);
}

}  // namespace
}  // namespace nebula
