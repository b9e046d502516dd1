// Interactive physics: a moved star or changed dust is swept again in the background while
// frames keep drawing the old light, then swapped in; the result equals a scene built from
// scratch with the new settings. Luminosity changes apply at once.

#include <gtest/gtest.h>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "render/stream/IlluminationUpdater.h"
#include "scene/NebulaOptics.h"

namespace nebula::test {
namespace {

// multipleScattering: with the transport solve, which must follow too.
std::string sceneText(bool multipleScattering)
{
    return std::string(
               "[render]\nwidth = 48\nheight = 32\nsteps = 64\njitter = false\n"
               "[camera]\nposition = [0.0, -20.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 35.0\n"
               "[[nebula]]\nname = \"n\"\nsize_pc = 10.0\n[nebula.generator]\nseed = 5\nresolution "
               "= 64\n"
               "[nebula.dust]\ndensity_scale = 5.0\nmultiple_scattering = ") +
           (multipleScattering ? "true" : "false") +
           "\n[[nebula.star]]\noffset_pc = [0.0, 0.0, 0.0]\nvisible = false\n";
}

// The updater of the scene's first nebula, as it was built.
IlluminationUpdater updaterOf(const SceneRenderer& renderer, const Scene& scene)
{
    NebulaNode& node = const_cast<NebulaNode&>(renderer.built().nebulae[0]);
    return IlluminationUpdater(node, reflectionOptics(scene.nebulae[0]),
                               illuminatingStars(scene.nebulae[0]), scene.nebulae[0].sizePc,
                               preferredVolumeTextureFormat(), testTableSource());
}

double maxDifference(const HdrImage& a, const HdrImage& b)
{
    double worst = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, double(std::fabs(a.rgba[i] - b.rgba[i])));
    return worst;
}

void expectMovedStarIsSweptInTheBackgroundAndSwappedIn(bool multipleScattering)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = sceneFromText(sceneText(multipleScattering));
    SceneRenderer renderer(scene, testTableSource());
    const HdrImage before = renderer.render(0).hdr;

    Scene moved = scene;
    moved.nebulae[0].stars[0].offsetPc = {2.0, -1.5, 1.0};
    IlluminationUpdater updater = updaterOf(renderer, scene);
    EXPECT_TRUE(
        updater.request(reflectionOptics(moved.nebulae[0]), illuminatingStars(moved.nebulae[0])));
    // Until poll() swaps it in, frames draw the old light (nothing waits for the sweep).
    EXPECT_EQ(maxDifference(renderer.render(0).hdr, before), 0.0);
    updater.finish();
    EXPECT_FALSE(updater.busy());
    const HdrImage after = renderer.render(0).hdr;
    EXPECT_GT(maxDifference(after, before), 1e-3);  // the star really moved

    const HdrImage fresh = SceneRenderer(moved, testTableSource()).render(0).hdr;
    // The same sweep, textures and uniforms as a scene built with the star there: exact.
    EXPECT_EQ(maxDifference(after, fresh), 0.0);
}

TEST(IlluminationUpdater, MovedStarIsSweptInTheBackgroundAndSwappedIn)
{
    expectMovedStarIsSweptInTheBackgroundAndSwappedIn(false);
}

// The multiple-scattering solve is made again too: exact against a fresh scene (left at the
// old star, pixels differ by up to 16.5 in HDR radiance, measured; a luminosity or dust change
// left out of them: up to 6.2).
TEST(IlluminationUpdater, MovedStarReachesTheMultipleScatteringLevels)
{
    expectMovedStarIsSweptInTheBackgroundAndSwappedIn(true);
}

void expectLuminosityAndDustChangesReachTheImage(bool multipleScattering)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = sceneFromText(sceneText(multipleScattering));
    SceneRenderer renderer(scene, testTableSource());
    IlluminationUpdater updater = updaterOf(renderer, scene);

    Scene brighter = scene;
    brighter.nebulae[0].stars[0].luminosityLsun *= 4.0;
    // No sweep for a luminosity: applied at once.
    EXPECT_FALSE(updater.request(reflectionOptics(brighter.nebulae[0]),
                                 illuminatingStars(brighter.nebulae[0])));
    EXPECT_EQ(maxDifference(renderer.render(0).hdr,
                            SceneRenderer(brighter, testTableSource()).render(0).hdr),
              0.0);

    // Albedo and R_V: a new sweep and new tables; two requests in a row keep only the last.
    Scene dusty = brighter;
    dusty.nebulae[0].dust.albedo = 0.45;
    EXPECT_TRUE(
        updater.request(reflectionOptics(dusty.nebulae[0]), illuminatingStars(dusty.nebulae[0])));
    dusty.nebulae[0].dust.R_V = 5.0;
    EXPECT_TRUE(
        updater.request(reflectionOptics(dusty.nebulae[0]), illuminatingStars(dusty.nebulae[0])));
    updater.finish();
    EXPECT_EQ(maxDifference(renderer.render(0).hdr,
                            SceneRenderer(dusty, testTableSource()).render(0).hdr),
              0.0);
}

TEST(IlluminationUpdater, LuminosityAndDustChangesReachTheImage)
{
    expectLuminosityAndDustChangesReachTheImage(false);
}

TEST(IlluminationUpdater, LuminosityAndDustChangesReachTheMultipleScatteringLevels)
{
    expectLuminosityAndDustChangesReachTheImage(true);
}

// A luminosity change made while a dust sweep runs applies at once, on the dust still drawn,
// and is not lost when the sweep lands: the swept light carries it too (before the fix it was
// queued as a second full sweep, and the frames in between kept the old luminosity).
void expectLuminosityDuringASweepAppliesAtOnce(bool multipleScattering)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = sceneFromText(sceneText(multipleScattering));
    SceneRenderer renderer(scene, testTableSource());
    IlluminationUpdater updater = updaterOf(renderer, scene);
    Scene dusty = scene;
    dusty.nebulae[0].dust.densityScale = 2.5;
    EXPECT_TRUE(
        updater.request(reflectionOptics(dusty.nebulae[0]), illuminatingStars(dusty.nebulae[0])));
    ASSERT_TRUE(updater.busy());  // poll() is never called here: the sweep cannot land early

    Scene brighter = scene;  // the old dust, four times the light
    brighter.nebulae[0].stars[0].luminosityLsun *= 4.0;
    Scene both = dusty;
    both.nebulae[0].stars[0].luminosityLsun *= 4.0;
    EXPECT_FALSE(
        updater.request(reflectionOptics(both.nebulae[0]), illuminatingStars(both.nebulae[0])));
    EXPECT_EQ(maxDifference(renderer.render(0).hdr,
                            SceneRenderer(brighter, testTableSource()).render(0).hdr),
              0.0);
    updater.finish();
    EXPECT_EQ(
        maxDifference(renderer.render(0).hdr, SceneRenderer(both, testTableSource()).render(0).hdr),
        0.0);
}

TEST(IlluminationUpdater, LuminosityDuringASweepAppliesAtOnce)
{
    expectLuminosityDuringASweepAppliesAtOnce(false);
}

TEST(IlluminationUpdater, LuminosityDuringASweepReachesMultipleScatteringAtOnce)
{
    expectLuminosityDuringASweepAppliesAtOnce(true);
}

}  // namespace
}  // namespace nebula::test

namespace nebula::test {
namespace {

// Multiple scattering switched on from a scene built without it: single scattering until the
// solve lands (nothing waits), then exactly a scene built with it; and off again: at once,
// exactly a scene built without it.
TEST(IlluminationUpdater, MultipleScatteringSwitchedOnAndOffEqualsScenesBuiltSo)
{
    ASSERT_TRUE(haveGlContext());
    const Scene single = sceneFromText(sceneText(false));
    const Scene multiple = sceneFromText(sceneText(true));
    SceneRenderer renderer(single, testTableSource());
    const HdrImage before = renderer.render(0).hdr;
    IlluminationUpdater updater = updaterOf(renderer, single);

    EXPECT_TRUE(updater.setMultipleScattering(true));
    EXPECT_FALSE(updater.setMultipleScattering(true));  // already on: nothing new
    EXPECT_EQ(maxDifference(renderer.render(0).hdr, before), 0.0);
    updater.finish();
    const HdrImage on = renderer.render(0).hdr;
    EXPECT_GT(maxDifference(on, before), 1e-3);  // the diffuse light is there
    EXPECT_EQ(maxDifference(on, SceneRenderer(multiple, testTableSource()).render(0).hdr), 0.0);

    EXPECT_FALSE(updater.setMultipleScattering(false));  // at once, no sweep
    EXPECT_EQ(maxDifference(renderer.render(0).hdr, before), 0.0);
}

// Switched on while a sweep for a moved star runs (that sweep started without the solve): the
// light it works for is swept again with the solve, and the result is the scene built so.
TEST(IlluminationUpdater, MultipleScatteringSwitchedOnDuringASweepIsSolvedAfterIt)
{
    ASSERT_TRUE(haveGlContext());
    const Scene single = sceneFromText(sceneText(false));
    Scene moved = sceneFromText(sceneText(true));
    moved.nebulae[0].stars[0].offsetPc = {2.0, -1.5, 1.0};
    SceneRenderer renderer(single, testTableSource());
    IlluminationUpdater updater = updaterOf(renderer, single);
    EXPECT_TRUE(
        updater.request(reflectionOptics(moved.nebulae[0]), illuminatingStars(moved.nebulae[0])));
    EXPECT_TRUE(updater.setMultipleScattering(true));
    updater.finish();
    EXPECT_EQ(maxDifference(renderer.render(0).hdr,
                            SceneRenderer(moved, testTableSource()).render(0).hdr),
              0.0);
}

}  // namespace
}  // namespace nebula::test
