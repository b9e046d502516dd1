// The reflection/emission keys of [[nebula]]: [nebula.dust], [nebula.emission], [[nebula.star]],
// optics_model, band_exposure and data, read into the structs and refused when wrong.

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "scene/NebulaOptics.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

SceneLoadResult load(const std::string& nebulaBody)
{
    return loadSceneString("[camera]\n[[nebula]]\nname = \"n\"\nsize_pc = 4.0\n" + nebulaBody,
                           "reflection.toml");
}

std::string firstError(const SceneLoadResult& result)
{
    return result.errors.empty() ? "" : result.errors[0].format();
}

TEST(ReflectionKeys, ReadsDustEmissionAndStars)
{
    const SceneLoadResult r = load(
        "band_exposure = [0.5, 0.0, -0.5]\n"
        "[nebula.dust]\ndensity_scale = 3.0\nalbedo = 0.7\ng_per_band = [0.4, 0.5, 0.6]\n"
        "r_v = 5.0\nmultiple_scattering = true\n"
        "[nebula.emission]\nhalpha_strength = 2.0\noiii_color = [0.0, 1.0, 1.0]\n"
        "[[nebula.star]]\nname = \"a\"\noffset_pc = [1.0, 0.0, -1.0]\ntemperature_k = 30000.0\n"
        "luminosity_lsun = 5e4\n"
        "[[nebula.star]]\nname = \"b\"\nvisible = false\n");
    ASSERT_TRUE(r.errors.empty()) << firstError(r);
    const NebulaSettings& n = r.scene.nebulae.at(0);
    EXPECT_EQ(n.opticsModel, OpticsModel::ReflectionEmission);
    EXPECT_EQ(n.dust.densityScale, 3.0);
    EXPECT_EQ(n.dust.albedo, 0.7);
    ASSERT_TRUE(n.dust.gPerBand.has_value());
    EXPECT_EQ(*n.dust.gPerBand, glm::dvec3(0.4, 0.5, 0.6));
    EXPECT_TRUE(n.dust.multipleScattering);
    EXPECT_EQ(n.emission.haStrength, 2.0);
    EXPECT_EQ(n.emission.o3Color, glm::dvec3(0.0, 1.0, 1.0));
    ASSERT_EQ(n.stars.size(), 2u);
    EXPECT_EQ(n.stars[0].temperatureK, 30000.0);
    EXPECT_FALSE(n.stars[1].visible);
    const ReflectionEmissionOptics o = reflectionOptics(n);
    EXPECT_EQ(o.g, glm::dvec3(0.4, 0.5, 0.6));
    EXPECT_EQ(o.bandExposure, glm::dvec3(0.5, 0.0, -0.5));
    // Offsets are parsecs from the centre along the nebula's axes: 1 pc of a 4 pc cube.
    EXPECT_EQ(starPositionTex(n, n.stars[0]), glm::dvec3(0.75, 0.5, 0.25));
}

TEST(ReflectionKeys, AGeneratedNebulaWithoutStarsIsLitFromItsCentre)
{
    const SceneLoadResult r = load("");
    ASSERT_TRUE(r.errors.empty()) << firstError(r);
    const std::vector<IlluminatingStar> stars = illuminatingStars(r.scene.nebulae[0]);
    ASSERT_EQ(stars.size(), 1u);
    EXPECT_EQ(stars[0].positionTex, glm::dvec3(0.5));
    EXPECT_NEAR(stars[0].luminosityRgb.g, 1e4, 1e-6);  // V band = luminosity
}

TEST(ReflectionKeys, StarExtinctionFollowsTheModel)
{
    const SceneLoadResult r = load("[nebula.dust]\ndensity_scale = 3.0\nalbedo = 0.6\n");
    ASSERT_TRUE(r.errors.empty()) << firstError(r);
    const VolumeExtinction e = volumeExtinction(r.scene.nebulae[0]);
    EXPECT_DOUBLE_EQ(e.densityScale, 5.0);  // tau_opt = tau_sct / a
    EXPECT_NEAR(e.ratio.b, 1.3245, 1e-3);   // A_B / A_V at R_V = 3.1
    const SceneLoadResult ea = load(
        "optics_model = \"emission_absorption\"\n[nebula.optics]\n"
        "density_scale = 7.0\n");
    ASSERT_TRUE(ea.errors.empty()) << firstError(ea);
    EXPECT_EQ(volumeExtinction(ea.scene.nebulae[0]).densityScale, 7.0);
}

TEST(ReflectionKeys, RefusesWrongValuesWithTheirPlace)
{
    struct Case {
        std::string body, fragment;
    };
    const Case cases[] = {
        {"[nebula.dust]\nalbedo = 1.5\n",
         "reflection.toml:6:10: nebula[0].dust.albedo: expected a number from 0.01 to 1"},
        {"[nebula.dust]\ng = 1.0\n", "nebula[0].dust.g: expected a number from -0.95 to 0.95"},
        {"[nebula.dust]\nr_v = 9.0\n", "nebula[0].dust.r_v"},
        {"optics_model = \"mie\"\n",
         "nebula[0].optics_model: expected one of \"reflection_emission\""},
        {"[[nebula.star]]\ntemperature_k = 100.0\n", "nebula[0].star[0].temperature_k"},
        {"[[nebula.star]]\nluminosity_lsun = 0.0\n", "nebula[0].star[0].luminosity_lsun"},
        {"[nebula.dust]\ndensity = 1.0\n", "nebula[0].dust.density"},
        {"[[nebula.star]]\n[[nebula.star]]\n[[nebula.star]]\n[[nebula.star]]\n[[nebula.star]]\n",
         "expected at most 4 [[nebula.star]] per nebula, got 5"},
    };
    for (const Case& c : cases) {
        const SceneLoadResult r = load(c.body);
        ASSERT_FALSE(r.errors.empty()) << c.body;
        EXPECT_NE(firstError(r).find(c.fragment), std::string::npos)
            << c.body << "\n got: " << firstError(r);
    }
}

}  // namespace
}  // namespace nebula

namespace nebula {
namespace {

TEST(CatalogPlacement, DistanceOverridesTheCataloguesDistance)
{
    // M42 at 414 pc in catalogs/nebulae.csv; at 389 pc (an older estimate) along the same line.
    const std::string base =
        std::string("[catalogs]\nnebulae = \"") + NEBULA_TESTS_DIR +
        "/../catalogs/nebulae.csv\"\n[camera]\n[[nebula]]\ncatalog = \"M42\"\n";
    const SceneLoadResult atCatalogue = loadSceneString(base, "m42.toml");
    const SceneLoadResult nearer = loadSceneString(base + "distance_pc = 389.0\n", "m42.toml");
    ASSERT_TRUE(atCatalogue.errors.empty()) << atCatalogue.errors[0].format();
    ASSERT_TRUE(nearer.errors.empty()) << nearer.errors[0].format();
    const NebulaSettings& a = atCatalogue.scene.nebulae[0];
    const NebulaSettings& b = nearer.scene.nebulae[0];
    EXPECT_NEAR(glm::length(a.position), 414.0, 1e-6);
    EXPECT_NEAR(glm::length(b.position), 389.0, 1e-6);
    EXPECT_NEAR(glm::dot(a.position / 414.0, b.position / 389.0), 1.0, 1e-12);  // same direction
    EXPECT_NEAR(b.sizePc / a.sizePc, 389.0 / 414.0, 1e-9);                      // same angular size
}

}  // namespace
}  // namespace nebula

namespace nebula {
namespace {

TEST(ReflectionKeys, TablesOfTheOtherModelAreRefused)
{
    const SceneLoadResult a = loadSceneString(
        "[camera]\n[[nebula]]\nname = \"n\"\n[nebula.optics]\ndensity_scale = 2.0\n", "m.toml");
    ASSERT_EQ(a.errors.size(), 1u);
    EXPECT_NE(a.errors[0].format().find("m.toml:4:1: nebula[0].optics: expected no [nebula.optics] "
                                        "with optics_model = \"reflection_emission\""),
              std::string::npos)
        << a.errors[0].format();
    const SceneLoadResult b = loadSceneString(
        "[camera]\n[[nebula]]\nname = \"n\"\noptics_model = \"emission_absorption\"\n"
        "[[nebula.star]]\n",
        "m.toml");
    ASSERT_EQ(b.errors.size(), 1u);
    EXPECT_NE(b.errors[0].format().find("expected no [[nebula.star]] with optics_model = "
                                        "\"emission_absorption\""),
              std::string::npos)
        << b.errors[0].format();
}

}  // namespace
}  // namespace nebula
