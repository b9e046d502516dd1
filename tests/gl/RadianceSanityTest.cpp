// No negative or NaN radiance ever reaches the HDR image (what the EXR holds and what the post
// pass reads), in every optics mode and in the default scene: radiance is a sum of
// non-negative sources times transmittances, and a negative or NaN value is a bug (a table
// read half-way once made multiple scattering negative at the rims).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "scene/SceneLoader.h"

namespace nebula::test {
namespace {

void expectPhysicalRadiance(const HdrImage& image, const std::string& what)
{
    size_t bad = 0, lit = 0;
    for (size_t i = 0; i < image.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        const float v = image.rgba[i];
        bad += !std::isfinite(v) || v < 0.0f;
        lit += v > 0.0f;
    }
    EXPECT_EQ(bad, 0u) << what << ": negative or non-finite radiance values";
    EXPECT_GT(lit, 0u) << what << ": nothing drawn, so nothing was checked";
}

std::string generatedScene(const std::string& nebulaKeys, const std::string& dust,
                           const std::string& render = "")
{
    return "[render]\nwidth = 48\nheight = 32\nsteps = 48\n" + render +
           "[camera]\nposition = [2.0, -9.0, 1.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 40.0\n"
           "[[nebula]]\nname = \"cloud\"\nsize_pc = 5.0\n" +
           nebulaKeys + "[nebula.generator]\nseed = 5\nresolution = 32\n" + dust;
}

const char* kStars =
    "[[nebula.star]]\noffset_pc = [0.4, 0.0, 0.3]\ntemperature_k = 30000.0\nluminosity_lsun = "
    "5000.0\n"
    "[[nebula.star]]\noffset_pc = [-4.0, 1.0, 0.0]\ntemperature_k = 4000.0\nluminosity_lsun = "
    "800.0\n";

TEST(RadianceSanity, EveryOpticsModeGivesFiniteNonNegativeRadiance)
{
    ASSERT_TRUE(haveGlContext());
    struct Case {
        const char* name;
        std::string text;
    };
    const Case cases[] = {
        {"emission_absorption", generatedScene("optics_model = \"emission_absorption\"\n", "")},
        {"single scattering",
         generatedScene("", std::string("[nebula.dust]\ndensity_scale = 6.0\n") + kStars)},
        {"multiple scattering",
         generatedScene(
             "", std::string("[nebula.dust]\ndensity_scale = 6.0\nmultiple_scattering = true\n") +
                     kStars)},
        {"multiple scattering, bright dust, per-band g",
         generatedScene("",
                        std::string("[nebula.dust]\ndensity_scale = 12.0\nalbedo = 0.95\n"
                                    "g_per_band = [0.5, 0.6, 0.7]\nmultiple_scattering = true\n") +
                            kStars)},
        {"multiple scattering, backward-scattering dust, R_V 5, emission",
         generatedScene("", std::string("[nebula.dust]\ndensity_scale = 3.0\ng = -0.3\nr_v = 5.0\n"
                                        "multiple_scattering = true\n[nebula.emission]\n"
                                        "halpha_strength = 20.0\noiii_strength = 5.0\n") +
                                kStars)},
        {"multiple scattering, opacity 0.3",
         generatedScene(
             "",
             std::string("[nebula.dust]\ndensity_scale = 6.0\nmultiple_scattering = true\n") +
                 kStars,
             "opacity = 0.3\n")},
    };
    for (const Case& c : cases) expectPhysicalRadiance(renderHdr(sceneFromText(c.text)), c.name);
}

// The shipped default scene (tools/render-default), small and with fewer steps, as it is
// (single scattering) and with multiple scattering on every nebula.
TEST(RadianceSanity, TheDefaultSceneGivesFiniteNonNegativeRadiance)
{
    ASSERT_TRUE(haveGlContext());
    SceneLoadResult loaded =
        loadSceneFile(std::string(NEBULA_TESTS_DIR) + "/../scenes/default.toml");
    ASSERT_TRUE(loaded.ok());
    Scene scene = loaded.scene;
    scene.render.width = 96;
    scene.render.height = 54;
    scene.render.steps = 48;
    expectPhysicalRadiance(renderHdr(scene), "default scene");
    for (NebulaSettings& nebula : scene.nebulae) nebula.dust.multipleScattering = true;
    expectPhysicalRadiance(renderHdr(scene), "default scene, multiple scattering");
}

}  // namespace
}  // namespace nebula::test
