// Rendering tier: the scene files of tests/scenes rendered headless and compared with the
// reference images in tests/reference. Regenerate references (and say why in the commit) with
//   NEBULA_UPDATE_REFERENCES=1 ctest --test-dir build -L gl -R SceneImage
// which rewrites them and reports these tests as skipped (nothing was compared).
// Candidate and amplified diff images of a failing case land in build/tests/output/.

#include <gtest/gtest.h>

#include "GlTestSupport.h"
#include "render/core/SceneRenderer.h"

namespace nebula::test {
namespace {

// Each case is tests/scenes/<name>.toml with its reference tests/reference/<name>.png.
class SceneImage : public ::testing::TestWithParam<const char*> {};

// Tolerances: SceneReferenceTolerance (GlTestSupport.h), and why they are what they are.
TEST_P(SceneImage, MatchesReference)
{
    ASSERT_TRUE(haveGlContext());
    const std::string name = GetParam();
    const Scene scene = loadTestScene("scenes/" + name + ".toml");
    SceneRenderer renderer(scene);
    const FrameImages images = renderer.render(0);
    // Comparing a just-written reference with itself would prove nothing: skipped, not passed.
    if (expectMatchesSceneReference(name, images.ldr))
        GTEST_SKIP() << "references rewritten (NEBULA_UPDATE_REFERENCES): " << name;
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneImage,
                         ::testing::Values("outside", "inside", "grazing", "two_nebulae",
                                           // the product's real paths (reflection/emission optics
                                           // with stars, multiple scattering, star sprites by
                                           // depth before the Milky Way, [lod] impostors): images
                                           // no code of ours computes at test time catch a bug
                                           // the GL path and its CPU mirror share
                                           "reflection", "multiple_scattering", "stars_and_sky",
                                           "lod_impostors"),
                         [](const auto& info) { return std::string(info.param); });

// Issue 17's dome master (128^2) and panorama (256x128) of stars_and_sky. The same tolerances
// hold, for the same reason: the projection adds per-pixel sin/cos/atan/asin, which llvmpipe
// evaluates with the same deterministic code on every run (its JIT's polynomial, a few ulp from
// libm), so on another x86 CPU they move like the rest of the ray's float arithmetic, far
// below a level; a wrong projection (axis, sign, scale, tilt) moves whole regions.
INSTANTIATE_TEST_SUITE_P(Immersive, SceneImage,
                         ::testing::Values("dome_stars_and_sky", "equirect_stars_and_sky"),
                         [](const auto& info) { return std::string(info.param); });

// Issue 17's references of the product itself: the default scene (scenes/default.toml, with the
// star catalogue and Milky Way tools/setup fetches) as a 128^2 dome master and a 256x128
// panorama, and frame 4 of the flight scene (its fly_to, tests/scenes/flight.toml) as a dome
// master. Same tolerances, for the reason given above.
struct ImmersiveCase {
    const char* name;
    const char* scene;  // relative to tests/
    const char* projection;
    int width, height, frame;
};
class ImmersiveSceneImage : public ::testing::TestWithParam<ImmersiveCase> {};

TEST_P(ImmersiveSceneImage, MatchesReference)
{
    ASSERT_TRUE(haveGlContext());
    const ImmersiveCase c = GetParam();
    Scene scene = loadTestScene(c.scene);
    scene.camera.projection = c.projection;
    scene.render.width = c.width;
    scene.render.height = c.height;
    SceneRenderer renderer(scene);
    const FrameImages images = renderer.render(c.frame);
    if (expectMatchesSceneReference(c.name, images.ldr))
        GTEST_SKIP() << "references rewritten (NEBULA_UPDATE_REFERENCES): " << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Product, ImmersiveSceneImage,
    ::testing::Values(
        ImmersiveCase{"default_dome", "../scenes/default.toml", "fisheye", 128, 128, 0},
        ImmersiveCase{"default_equirect", "../scenes/default.toml", "equirectangular", 256, 128, 0},
        ImmersiveCase{"flight_4_dome", "scenes/flight.toml", "fisheye", 128, 128, 4}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace nebula::test
