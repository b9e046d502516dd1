// The viewer's "save scene" (scene/SceneSaving.h): the scene file rewritten with the window's
// camera and the values changed on the panel loads again to exactly those values, keeps every
// value it did not change (derived ones stay derived), and still finds its files from another
// folder.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "SceneTestUtil.h"
#include "scene/NebulaOptics.h"
#include "scene/SceneSaving.h"

namespace nebula::test {
namespace {

const char* kScene = R"(# a comment that is not kept
[render]
width = 64
height = 48
exposure = -3.5
[camera]
position = [3.0, -18.0, 2.0]
look_at = [0.0, 0.0, 0.0]
[[flight.key]]
time_s = 0.0
look_at_name = "lit"
[[flight.key]]
time_s = 4.0
near = "lit"
near_distance_radii = 3.0
near_direction = [0.0, -1.0, 0.0]

[[nebula]]
name = "lit"
size_pc = 10.0
[nebula.generator]
seed = 17
resolution = 16
[nebula.dust]
density_scale = 5.0
g_per_band = [0.5, 0.6, 0.7]
[[nebula.star]]
offset_pc = [0.5, -0.3, 0.2]
temperature_k = 30000.0
[[nebula.star]]
offset_pc = [-4.0, 2.0, 1.0]

[[nebula]]
name = "other \"quoted\""
position = [20.0, 0.0, 0.0]
size_pc = 4.0
)";

Scene loaded(const std::string& text, const std::string& base = ".")
{
    SceneLoadResult r = loadSceneString(text, "saved.toml", base);
    EXPECT_TRUE(r.ok()) << allErrors(r) << text;
    return r.scene;
}

TEST(SceneSaving, TheSavedFileLoadsToTheEditedValuesAndTheWindowsCamera)
{
    const Scene original = loaded(kScene);
    Scene edited = original;
    edited.render.exposure = -2.25;
    edited.render.toneMap = ToneMap::Reinhard;
    edited.render.opacity = 0.7;
    edited.render.steps = 48;
    edited.nebulae[0].dust.albedo = 0.45;  // 0.45 is not a short binary fraction: exact text
    edited.nebulae[0].dust.g = 0.3;
    edited.nebulae[0].emission.haStrength = 12.5;
    edited.nebulae[0].emission.o3Color = {0.1, 0.9, 0.8};
    edited.nebulae[0].stars[1].luminosityLsun = 3.3e4;
    edited.nebulae[0].stars[1].offsetPc = {-3.0, 1.0 / 3.0, 1.0};
    SavedView view;
    view.pose.eye = {1.0 / 7.0, -15.123456789, 2.5};
    view.pose.lookAt = {0.2, 0.0, -0.1};
    view.pose.up = {0.0, 0.1, 1.0};
    view.fovDegrees = 33.3;
    view.note = "frame 0";
    const std::string text = savedSceneText(kScene, original, edited, view, ".");
    const Scene back = loaded(text);

    EXPECT_EQ(back.render.exposure, -2.25);
    EXPECT_EQ(back.render.toneMap, ToneMap::Reinhard);
    EXPECT_EQ(back.render.opacity, 0.7);
    EXPECT_EQ(back.render.steps, 48);
    EXPECT_EQ(back.render.width, 64);
    EXPECT_EQ(back.camera.position, view.pose.eye);  // bit for bit: shortest exact numbers
    EXPECT_EQ(back.camera.lookAt, view.pose.lookAt);
    EXPECT_EQ(back.camera.up, view.pose.up);
    EXPECT_EQ(back.camera.fovDegrees, 33.3);
    EXPECT_FALSE(back.flight.present()) << "a flight would move the saved camera";
    const NebulaSettings& n = back.nebulae[0];
    EXPECT_EQ(n.dust.albedo, 0.45);
    EXPECT_EQ(n.dust.g, 0.3);
    EXPECT_FALSE(n.dust.gPerBand) << "a new g replaces the per-band values";
    EXPECT_EQ(n.dust.densityScale, 5.0);
    EXPECT_EQ(n.emission.haStrength, 12.5);
    EXPECT_EQ(n.emission.o3Color, glm::dvec3(0.1, 0.9, 0.8));
    ASSERT_EQ(n.stars.size(), 2u);
    EXPECT_EQ(n.stars[0].temperatureK, 30000.0);
    EXPECT_EQ(n.stars[1].luminosityLsun, 3.3e4);
    EXPECT_EQ(n.stars[1].offsetPc, glm::dvec3(-3.0, 1.0 / 3.0, 1.0));
    EXPECT_EQ(back.nebulae[1].name, "other \"quoted\"");
    EXPECT_NE(text.find("# Saved by nebula view from saved.toml.\n# frame 0\n"), std::string::npos);
}

TEST(SceneSaving, UnchangedValuesAreNotWrittenSoDerivedOnesStayDerived)
{
    const Scene original = loaded(kScene);
    SavedView view;
    view.pose.eye = original.camera.position;
    view.pose.lookAt = original.camera.lookAt;
    const std::string text = savedSceneText(kScene, original, original, view, ".");
    // The star without a temperature keeps the default (no temperature_k written for it), the
    // per-band g stays per band, H-alpha keeps its implicit default.
    EXPECT_EQ(text.find("temperature_k = 20000"), std::string::npos) << text;
    EXPECT_NE(text.find("g_per_band = [0.5, 0.6, 0.7]"), std::string::npos) << text;
    EXPECT_EQ(text.find("halpha_strength"), std::string::npos) << text;
    EXPECT_EQ(text.find("exposure = -3.5"), text.find("exposure")) << text;
    const Scene back = loaded(text);
    EXPECT_EQ(back.nebulae[0].stars[1].temperatureK, original.nebulae[0].stars[1].temperatureK);
    EXPECT_EQ(back.nebulae[0].dust.gPerBand, original.nebulae[0].dust.gPerBand);
}

// The second nebula has no [[nebula.star]]: the panel edits its default star, which the edited
// scene holds as a star of its own (LiveSceneEdits); saved, it is a [[nebula.star]] that loads
// to the same star. Multiple scattering switched on is written as its key.
TEST(SceneSaving, AnEditedDefaultStarIsWrittenAsANebulaStar)
{
    const Scene original = loaded(kScene);
    ASSERT_TRUE(original.nebulae[1].stars.empty());
    ASSERT_TRUE(original.nebulae[1].defaultStar);
    Scene edited = original;
    NebulaSettings& other = edited.nebulae[1];
    other.stars = effectiveIlluminatingStars(other);
    ASSERT_EQ(other.stars.size(), 1u);
    other.stars[0].offsetPc = {1.0, -0.5, 0.25};
    other.stars[0].luminosityLsun = 6.0e4;
    other.dust.multipleScattering = true;
    SavedView view;
    view.pose.eye = original.camera.position;
    view.pose.lookAt = original.camera.lookAt;
    const Scene back = loaded(savedSceneText(kScene, original, edited, view, "."));
    ASSERT_EQ(back.nebulae[1].stars.size(), 1u);
    const std::vector<NebulaStarSettings> stars = effectiveIlluminatingStars(back.nebulae[1]);
    ASSERT_EQ(stars.size(), 1u);
    EXPECT_EQ(stars[0].offsetPc, glm::dvec3(1.0, -0.5, 0.25));
    EXPECT_EQ(stars[0].luminosityLsun, 6.0e4);
    EXPECT_EQ(stars[0].temperatureK,
              effectiveIlluminatingStars(original.nebulae[1])[0].temperatureK);
    EXPECT_TRUE(stars[0].visible);
    EXPECT_TRUE(back.nebulae[1].dust.multipleScattering);
    EXPECT_FALSE(back.nebulae[0].dust.multipleScattering);
    EXPECT_EQ(back.nebulae[0].stars.size(), 2u);  // the first nebula's stars as they were
}

TEST(SceneSaving, PathsResolveFromAnotherFolder)
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(testing::TempDir()) / "scene-saving-paths";
    fs::create_directories(dir / "scenes" / "data");
    fs::create_directories(dir / "elsewhere");
    fs::copy_file(std::string(NEBULA_TESTS_DIR) + "/data/stars/stars-good.csv",
                  dir / "scenes" / "data" / "stars.csv", fs::copy_options::overwrite_existing);
    const std::string text = std::string(kScene) + "[stars]\ncatalog = \"data/stars.csv\"\n";
    const Scene original = loaded(text, (dir / "scenes").string());
    SavedView view;
    const std::string same =
        savedSceneText(text, original, original, view, (dir / "scenes").string());
    EXPECT_NE(same.find("catalog = \"data/stars.csv\""), std::string::npos) << same;
    const std::string moved =
        savedSceneText(text, original, original, view, (dir / "elsewhere").string());
    EXPECT_NE(moved.find("catalog = \"" + (dir / "scenes" / "data" / "stars.csv").string() + "\""),
              std::string::npos)
        << moved;
}

}  // namespace
}  // namespace nebula::test
