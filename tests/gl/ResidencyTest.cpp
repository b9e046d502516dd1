// Full-resolution data under [lod] (render/lod/FullResolutionResidency.h): far nebulae never put
// their finest level on the GPU, a nebula that comes near gets it in the background and then
// draws exactly what the scene without deferral draws, and the budget holds while the camera
// visits one nebula after another (the least recently needed dropped, its GL textures freed).
// 64^3 generated nebulae with a 32^3 impostor level at 96^2 keep each test to seconds.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <osg/ContextData>
#include <osg/Texture>
#include <sstream>
#include <string>

#include "ReflectionTestSupport.h"
#include "render/lod/FullResolutionResidency.h"
#include "render/stream/IlluminationUpdater.h"
#include "scene/NebulaOptics.h"

namespace nebula::test {
namespace {

constexpr int kImage = 96;
constexpr double kFovDeg = 30.0;
constexpr int kResolution = 64;
// Between the nebulae, along x: from 40 pc of one the others are < 3 px, below the preload size.
constexpr double kSpacingPc = 1000.0;

// `count` nebulae of 10 pc in a row along x, each its own volume (seed) so that none shares
// another's textures; emission-absorption, or reflection/emission lit by two stars (star depths
// and the resolution-dependent uniforms swap too). No jitter: frames differ only by their data.
std::string sceneText(int count, const std::string& optics, const std::string& lodTable,
                      const std::string& dustExtra = "")
{
    std::ostringstream s;
    s << "[render]\nwidth = " << kImage << "\nheight = " << kImage
      << "\nsteps = 64\njitter = false\nbackground = [0.05, 0.05, 0.05]\n"
         "[camera]\nposition = [0.0, -2000.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = "
      << kFovDeg << "\n";
    for (int i = 0; i < count; ++i) {
        s << "[[nebula]]\nname = \"cloud " << i << "\"\nposition = [" << i * kSpacingPc
          << ", 0.0, 0.0]\nsize_pc = 10.0\noptics_model = \"" << optics << "\"\n"
          << "[nebula.generator]\nseed = " << 11 + i << "\nresolution = " << kResolution << "\n";
        if (optics == "emission_absorption") {
            s << "[nebula.optics]\ndensity_scale = 3.0\nemission_strength = 3.0\n";
        } else {
            s << "[nebula.dust]\ndensity_scale = 3.0\n"
              << dustExtra << "[[nebula.star]]\noffset_pc = [0.0, 0.0, 0.0]\n"
              << "[[nebula.star]]\noffset_pc = [3.0, -2.0, 1.0]\ntemperature_k = 6000.0\n";
        }
    }
    s << lodTable;
    return s.str();
}

const std::string kLod = "[lod]\nimpostor_below_px = 24.0\nfade_px = 8.0\nimpostor_level = 32\n";

HdrImage renderFrom(SceneRenderer& renderer, const glm::dvec3& eye, const glm::dvec3& at)
{
    CameraPose pose;
    pose.eye = eye;
    pose.lookAt = at;
    renderer.renderer().setCamera(pose, kFovDeg);
    renderer.renderer().renderFrame();
    return renderer.readFrame().hdr;
}

// The camera 40 pc in front of nebula i: it fills a third of the image, drawn in full.
HdrImage renderNear(SceneRenderer& renderer, int i)
{
    const glm::dvec3 centre(i * kSpacingPc, 0.0, 0.0);
    return renderFrom(renderer, centre + glm::dvec3(0.0, -40.0, 0.0), centre);
}

size_t texturePoolBytes()
{
    return osg::get<osg::TextureObjectManager>(0)->getCurrTexturePoolSize();
}

size_t fullBytesOf(const std::string& optics)
{
    const bool reflection = optics != "emission_absorption";
    return FullResolutionResidency::fullBytes(kResolution, reflection ? 4 : 2, reflection,
                                              preferredVolumeTextureFormat());
}

// Streaming frames at the nebula until its full resolution is resident (the background thread
// runs at nice 19: give it time, as real frames of tens of ms would); the frames drawn. A failure
// is added when that takes longer than kWaitTimeout.
int streamUntilResident(SceneRenderer& renderer, int nebula)
{
    int frames = 0;
    waitUntil(
        "nebula " + std::to_string(nebula) + "'s full resolution is resident",
        [&] { return renderer.residency()->resident(size_t(nebula)); },
        [&] {
            renderNear(renderer, nebula);
            ++frames;
        },
        std::chrono::milliseconds(10));
    return frames;
}

TEST(Residency, FarNebulaeHoldOnlyTheirImpostorLevelOnTheGpu)
{
    ASSERT_TRUE(haveGlContext());
    const std::string optics = "emission_absorption";
    SceneRenderer renderer(sceneFromText(sceneText(4, optics, kLod)), testTableSource());
    ASSERT_NE(renderer.residency(), nullptr);
    renderer.setExactTime(false);
    // From 8 kpc every nebula is a few pixels: impostors, nothing requested.
    for (int frame = 0; frame < 5; ++frame)
        renderFrom(renderer, {1500.0, -8000.0, 0.0}, {1500.0, 0.0, 0.0});
    const size_t far = texturePoolBytes();
    EXPECT_EQ(renderer.residency()->stats().loads, 0);
    EXPECT_EQ(renderer.residency()->stats().residentBytes, 0u);
    for (size_t i = 0; i < 4; ++i)
        EXPECT_EQ(renderer.built().nebulae[i].drawable->volumeTexture(),
                  renderer.built().nebulae[i].coarse.volume.get());

    // Near nebula 2: its finest level alone comes onto the GPU.
    streamUntilResident(renderer, 2);
    ASSERT_TRUE(renderer.residency()->resident(2));
    for (int frame = 0; frame < 3; ++frame) renderNear(renderer, 2);
    const size_t near = texturePoolBytes();
    EXPECT_EQ(renderer.residency()->stats().loads, 1);
    EXPECT_EQ(renderer.residency()->stats().residentBytes, fullBytesOf(optics));
    // OSG's count of allocated texture bytes grew by the one finest level and nothing else (the
    // impostors made from close by are the size of those made from far). OSG sizes a texture
    // by its own table of formats (it counts this RG32F texture as 1 MiB where the GL holds 2),
    // so the growth is compared with OSG's figure for that texture.
    const osg::Texture::TextureObject* finest =
        renderer.built().nebulae[2].drawable->volumeTexture()->getTextureObject(0);
    ASSERT_NE(finest, nullptr);
    EXPECT_EQ(near - far, finest->size());
    std::cout << "[ RESIDENCY ] far: " << far << " texture bytes (OSG's count); one nebula near: +"
              << near - far << " (its finest level: " << fullBytesOf(optics) << " B on the GPU)\n";
}

// Loaded in the background and swapped in, the full resolution draws what the same scene
// without [lod] draws (the same textures and program); before that the frame shows the
// impostor level ray-cast, not nothing.
void expectResidentEqualsEager(const std::string& optics, const std::string& dustExtra = "")
{
    ASSERT_TRUE(haveGlContext());
    SceneRenderer eager(sceneFromText(sceneText(1, optics, "", dustExtra)), testTableSource());
    const HdrImage reference = renderNear(eager, 0);

    SceneRenderer renderer(sceneFromText(sceneText(1, optics, kLod, dustExtra)), testTableSource());
    ASSERT_NE(renderer.residency(), nullptr);
    renderer.setExactTime(false);
    const HdrImage first = renderNear(renderer, 0);
    const int frames = streamUntilResident(renderer, 0);
    ASSERT_TRUE(renderer.residency()->resident(0));
    const HdrImage resident = renderNear(renderer, 0);
    const double residentError = peakRelativeRmse(resident, reference);
    const double coarseError = peakRelativeRmse(first, reference);
    // Same texels, same program, same camera: only rounding in the GL pipeline could differ.
    EXPECT_LE(residentError, 1e-6);
    // The first frame drew the 32^3 level: close (it is the same cloud) but visibly coarser.
    EXPECT_GT(coarseError, 1e-3);
    EXPECT_LT(coarseError, 0.2);
    EXPECT_GE(renderer.residency()->stats().coarseFrames, 1);
    std::cout << "[ RESIDENCY ] " << optics << ": resident after " << frames
              << " streamed frames; vs eager: resident " << residentError << ", impostor level "
              << coarseError << "\n";
}

TEST(Residency, ResidentEmissionAbsorptionDrawsWhatTheEagerSceneDraws)
{
    expectResidentEqualsEager("emission_absorption");
}

TEST(Residency, ResidentReflectionDrawsWhatTheEagerSceneDraws)
{
    expectResidentEqualsEager("reflection_emission");
}

// The multiple-scattering passes take their levels from the finest resolution, not from what
// the deferred drawable shows when they are made.
TEST(Residency, ResidentMultipleScatteringDrawsWhatTheEagerSceneDraws)
{
    expectResidentEqualsEager("reflection_emission", "multiple_scattering = true\n");
}

// Visiting four nebulae in turn with room for one: never over budget, the earlier ones
// dropped and their GL textures freed, each drawn from its full resolution while visited
// (offline frames load what they draw before drawing it).
TEST(Residency, TheBudgetHoldsWhileTheCameraVisitsOneNebulaAfterAnother)
{
    ASSERT_TRUE(haveGlContext());
    const std::string optics = "reflection_emission";
    const size_t full = fullBytesOf(optics);
    const double budgetMib = 1.5 * double(full) / (1024.0 * 1024.0);
    std::ostringstream lod;
    lod << kLod << "full_resolution_budget_mib = " << budgetMib << "\n";
    SceneRenderer renderer(sceneFromText(sceneText(4, optics, lod.str())), testTableSource());
    ASSERT_NE(renderer.residency(), nullptr);
    const FullResolutionResidency& residency = *renderer.residency();
    size_t poolAtFirst = 0;
    for (int visit = 0; visit < 8; ++visit) {
        const int i = visit % 4;
        for (int frame = 0; frame < 3; ++frame) {
            renderNear(renderer, i);
            EXPECT_TRUE(residency.resident(size_t(i))) << "visit " << visit;
            EXPECT_LE(residency.stats().residentBytes, residency.budgetBytes());
        }
        if (visit == 0) poolAtFirst = texturePoolBytes();
    }
    EXPECT_LE(residency.stats().peakResidentBytes, residency.budgetBytes());
    EXPECT_EQ(residency.stats().resident, 1);
    EXPECT_EQ(residency.stats().loads, 8);
    EXPECT_EQ(residency.stats().drops, 7);
    EXPECT_EQ(residency.stats().coarseFrames, 0);
    // Dropped textures are deleted, not kept: the pool holds one finest level as at the first
    // visit (impostors of the other nebulae, 64^2 each, may have been made meanwhile).
    const size_t impostorImages = 4 * 2 * 64 * 64 * 4 * 2;
    EXPECT_LE(texturePoolBytes(), poolAtFirst + impostorImages);
    std::cout << "[ RESIDENCY ] 8 visits, budget " << residency.budgetBytes() << " B: peak "
              << residency.stats().peakResidentBytes << " B, " << residency.stats().drops
              << " drops; pool " << poolAtFirst << " -> " << texturePoolBytes() << " B\n";
}

// Interactive physics under [lod] (IlluminationUpdater with the deferred links): a star moved
// while the nebula is an impostor re-makes the impostor from the new light, and once the
// camera comes near the full resolution shows it too; moved while resident, the finest level
// is replaced at once. Each frame equals the one of a scene built with the star there.
TEST(Residency, AMovedStarReachesTheImpostorAndTheFullResolution)
{
    ASSERT_TRUE(haveGlContext());
    const std::string optics = "reflection_emission";
    Scene scene = sceneFromText(sceneText(1, optics, kLod));
    // The updater moves the light, not the stars' sprites: leave those out of the images.
    for (NebulaStarSettings& star : scene.nebulae[0].stars) star.visible = false;
    SceneRenderer renderer(scene, testTableSource());
    ASSERT_NE(renderer.residency(), nullptr);
    // ~14 px across: an impostor (below 24 px), not drawn in full, so not loaded (offline frames
    // load only what they draw in full).
    const glm::dvec3 farEye(0.0, -200.0, 0.0), centre(0.0);
    const HdrImage farBefore = renderFrom(renderer, farEye, centre);

    NebulaNode& node = const_cast<NebulaNode&>(renderer.built().nebulae[0]);
    IlluminationUpdater updater(node, reflectionOptics(scene.nebulae[0]),
                                illuminatingStars(scene.nebulae[0]), scene.nebulae[0].sizePc,
                                preferredVolumeTextureFormat(), testTableSource());
    updater.setDeferredLight(renderer.deferredLight(0));
    auto moveStarTo = [&](const glm::dvec3& offset) {
        Scene moved = scene;
        moved.nebulae[0].stars[0].offsetPc = offset;
        EXPECT_TRUE(updater.request(reflectionOptics(moved.nebulae[0]),
                                    illuminatingStars(moved.nebulae[0])));
        updater.finish();
        return moved;
    };

    // Far: the impostor is re-made from the new light, the finest level still absent.
    const Scene moved = moveStarTo({3.0, -3.0, 2.0});
    const HdrImage farAfter = renderFrom(renderer, farEye, centre);
    SceneRenderer movedFromStart(moved, testTableSource());
    const HdrImage farReference = renderFrom(movedFromStart, farEye, centre);
    EXPECT_GT(peakRelativeRmse(farBefore, farReference), 1e-3);  // the star really moved
    EXPECT_LE(peakRelativeRmse(farAfter, farReference), 1e-6);
    EXPECT_FALSE(renderer.residency()->resident(0));

    // Near (offline frames load what they draw): the finest level with the new light.
    Scene eagerScene = moved;
    eagerScene.lod = LodSettings{};
    SceneRenderer eager(eagerScene, testTableSource());
    EXPECT_LE(peakRelativeRmse(renderNear(renderer, 0), renderNear(eager, 0)), 1e-6);
    ASSERT_TRUE(renderer.residency()->resident(0));

    // Moved again while resident: replaced at once.
    Scene again = moveStarTo({-2.0, 1.0, -3.0});
    again.lod = LodSettings{};
    SceneRenderer eagerAgain(again, testTableSource());
    EXPECT_LE(peakRelativeRmse(renderNear(renderer, 0), renderNear(eagerAgain, 0)), 1e-6);
    EXPECT_TRUE(renderer.residency()->resident(0));
}

// A budget of 0 never loads: nebulae drawn in full ray-cast their impostor level.
TEST(Residency, AZeroBudgetDrawsTheImpostorLevel)
{
    ASSERT_TRUE(haveGlContext());
    const std::string lod = kLod + "full_resolution_budget_mib = 0\n";
    SceneRenderer renderer(sceneFromText(sceneText(1, "emission_absorption", lod)),
                           testTableSource());
    ASSERT_NE(renderer.residency(), nullptr);
    const HdrImage image = renderNear(renderer, 0);
    EXPECT_FALSE(renderer.residency()->resident(0));
    EXPECT_EQ(renderer.residency()->stats().loads, 0);
    EXPECT_GE(renderer.residency()->stats().coarseFrames, 1);
    double sum = 0.0;
    for (float v : image.rgba) sum += v;
    EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace nebula::test
