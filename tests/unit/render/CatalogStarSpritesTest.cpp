// The star that lights a nebula is the star drawn in the sky (issue 20): in the shipped Orion
// scenes each [[nebula.star]] that names a catalogue star has exactly one sprite, the
// catalogue's, at the place and brightness of its light; no scene sprite doubles it. Reads the
// real catalogue the scenes name (tools/fetch-stellarium-data).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <glm/geometric.hpp>

#include "physics/photometry_stars.h"
#include "render/core/SceneGraphBuilder.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

struct ShippedScene {
    const char* file;  // relative to the repository
    int catalogueStars;
};

void PrintTo(const ShippedScene& scene, std::ostream* out) { *out << scene.file; }

class CatalogStarSprites : public ::testing::TestWithParam<ShippedScene> {};

TEST_P(CatalogStarSprites, EachIlluminatingCatalogueStarIsOneSpriteWhereItsLightIs)
{
    const std::string repo = std::string(NEBULA_TESTS_DIR) + "/..";
    if (!std::filesystem::is_directory(repo + "/catalogs/stellarium/stars"))
        GTEST_SKIP() << "catalogs/stellarium/stars missing: run tools/fetch-stellarium-data";
    const SceneLoadResult loaded = loadSceneFile(repo + "/" + GetParam().file);
    ASSERT_TRUE(loaded.ok()) << loaded.errors.front().format();
    const Scene& scene = loaded.scene;
    const std::vector<StarSprite> catalogue = catalogStarSprites(scene);
    const std::vector<StarSprite> own = sceneStarSprites(scene);
    int checked = 0;
    for (const NebulaSettings& nebula : scene.nebulae)
        for (const NebulaStarSettings& star : nebula.stars) {
            const glm::dvec3 light(worldFromTexture(nebula) *
                                   glm::dvec4(starPositionTex(nebula, star), 1.0));
            auto near = [&](const StarSprite& s) {
                return glm::length(s.positionPc - light) < 1e-6;
            };
            const long inCatalogue = std::count_if(catalogue.begin(), catalogue.end(), near);
            const long inScene = std::count_if(own.begin(), own.end(), near);
            if (star.catalogIndex < 0) {
                EXPECT_EQ(inCatalogue, 0) << star.name;
                continue;
            }
            EXPECT_EQ(inCatalogue, 1) << star.name << " lighting " << nebula.name;
            EXPECT_EQ(inScene, 0) << star.name << " lighting " << nebula.name;
            const auto sprite = std::find_if(catalogue.begin(), catalogue.end(), near);
            if (sprite == catalogue.end()) continue;
            // 1e-6 mag: the same number through two paths.
            EXPECT_NEAR(sprite->absMag, absoluteMagnitudeFromLuminosity(star.luminosityLsun), 1e-6)
                << star.name;
            const glm::dvec3 colour = blackbodyLinearSrgb(star.temperatureK);
            EXPECT_LT(glm::length(sprite->colour - colour), 1e-12) << star.name;
            ++checked;
        }
    EXPECT_EQ(checked, GetParam().catalogueStars);
}

INSTANTIATE_TEST_SUITE_P(
    Orion, CatalogStarSprites,
    ::testing::Values(ShippedScene{"scenes/default.toml",
                                   1},  // theta1 Ori C lighting M42
                                        // theta1 Ori C, NU Ori, sigma Ori twice, Rigel
                      ShippedScene{"scenes/orion_generated.toml", 5}),
    [](const auto& info) {
        return std::string(info.index == 0 ? "DefaultScene" : "GeneratedOrion");
    });

}  // namespace
}  // namespace nebula
