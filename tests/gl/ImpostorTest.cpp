// Impostors against the full ray cast they stand for: the same nebula at the switch size, a
// dolly-in through the whole fade (no frame-to-frame change at a switch larger than its
// neighbours'), and the refresh rule carried out by the real cull traversal. Emission-
// absorption optics and 96^2 images keep each test to a few seconds on llvmpipe.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "ReflectionTestSupport.h"
#include "render/lod/ImpostorManager.h"
#include "scene/ImpostorPolicy.h"

namespace nebula::test {
namespace {

constexpr int kImage = 96;
constexpr double kFovDeg = 30.0;

// One generated emission-absorption nebula before a dim grey background (so that a wrong
// transmittance shows), no jitter (frames must differ only by what the camera does).
std::string sceneText(const std::string& lodTable)
{
    std::ostringstream s;
    s << "[render]\nwidth = " << kImage << "\nheight = " << kImage
      << "\nsteps = 64\njitter = false\nbackground = [0.05, 0.05, 0.05]\n"
         "[camera]\nposition = [0.0, -200.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = "
      << kFovDeg
      << "\n[[nebula]]\nname = \"cloud\"\nsize_pc = 10.0\noptics_model = \"emission_absorption\"\n"
         "[nebula.generator]\nseed = 5\nresolution = 64\n"
         "[nebula.optics]\ndensity_scale = 3.0\nemission_strength = 3.0\n"
      << lodTable;
    return s.str();
}

double focalPx() { return 0.5 * kImage / std::tan(0.5 * kFovDeg * 3.14159265358979323846 / 180.0); }

// The distance at which a sphere of `radius` projects to sizePx (projectedDiameterPx inverted).
double distanceForSize(double sizePx, double radius)
{
    const double t = sizePx / (2.0 * focalPx());
    return radius * std::sqrt(1.0 + 1.0 / (t * t));
}

HdrImage renderAt(SceneRenderer& renderer, double distance, double azimuthDeg = 0.0)
{
    const double a = azimuthDeg * 3.14159265358979323846 / 180.0;
    CameraPose pose;
    pose.eye = distance * glm::dvec3(std::sin(a), -std::cos(a), 0.0);
    renderer.renderer().setCamera(pose, kFovDeg);
    renderer.renderer().renderFrame();
    return renderer.readFrame().hdr;
}

// The occupied radius the manager works with.
double nebulaRadius(const std::string& lodTable)
{
    SceneRenderer probe(sceneFromText(sceneText(lodTable)), testTableSource());
    EXPECT_NE(probe.impostors(), nullptr);
    return probe.impostors() ? probe.impostors()->nebula(0).radius : 1.0;
}

TEST(Impostor, MatchesTheFullRayCastAtTheSwitchSize)
{
    ASSERT_TRUE(haveGlContext());
    const std::string lod = "[lod]\n";  // defaults: all impostor below 48 px
    const double radius = nebulaRadius(lod);
    const double distance = distanceForSize(LodSettings{}.impostorBelowPx, radius);

    SceneRenderer withLod(sceneFromText(sceneText(lod)), testTableSource());
    const HdrImage impostor = renderAt(withLod, distance);
    ASSERT_EQ(withLod.impostors()->lastFrame().impostor, 1);
    SceneRenderer full(sceneFromText(sceneText("")), testTableSource());
    const HdrImage reference = renderAt(full, distance);

    const double rmse = peakRelativeRmse(impostor, reference);
    // The scale of a misplaced impostor: the full image against itself one pixel to the side.
    HdrImage shifted = reference;
    for (int y = 0; y < kImage; ++y)
        for (int x = 1; x < kImage; ++x)
            for (int c = 0; c < 4; ++c)
                shifted.rgba[(size_t(y) * kImage + x) * 4 + c] =
                    reference.rgba[(size_t(y) * kImage + x - 1) * 4 + c];
    const double shiftRmse = peakRelativeRmse(shifted, reference);
    std::printf(
        "[ImpostorTest] impostor vs full at %.1f px (%.1f pc): RMSE %.4f of the peak "
        "(a 1 px shift of the full: %.4f)\n",
        LodSettings{}.impostorBelowPx, distance, rmse, shiftRmse);
    // Measured 0.0100 on llvmpipe: the 32^3 level's blur against 64^3 and the 64^2 image
    // resampled onto ~48 px. 2 % leaves room for other GPUs' filtering and fails a misplaced,
    // mis-sized or wrongly composited impostor; it must also stay below a 1 px shift.
    EXPECT_LT(rmse, 0.02);
    EXPECT_LT(rmse, shiftRmse);
    EXPECT_GT(rmse, 0.0);  // really two different renders
}

TEST(Impostor, CrossFadeMatchesTheFullRayCastMidway)
{
    ASSERT_TRUE(haveGlContext());
    const std::string lod = "[lod]\n";
    const LodSettings defaults;
    const double radius = nebulaRadius(lod);
    // A first frame takes the unshifted curve: w = 1/2 halfway through the fade.
    const double distance =
        distanceForSize(defaults.impostorBelowPx + 0.5 * defaults.fadePx, radius);
    SceneRenderer withLod(sceneFromText(sceneText(lod)), testTableSource());
    const HdrImage faded = renderAt(withLod, distance);
    ASSERT_EQ(withLod.impostors()->lastFrame().crossFade, 1);
    SceneRenderer full(sceneFromText(sceneText("")), testTableSource());
    const HdrImage reference = renderAt(full, distance);
    const double rmse = peakRelativeRmse(faded, reference);
    std::printf("[ImpostorTest] cross-fade w = 1/2 vs full: RMSE %.4f of the peak\n", rmse);
    // Measured 0.0060: half the impostor's error (the test above), the transmittance being the
    // full's. 1.5 % is the impostor's own bound scaled by 3/4; a missing or doubled half of
    // the mix (the quad not drawn, the blend colour ignored) costs 2.5 % or more.
    EXPECT_LT(rmse, 0.015);
}

struct DollyFrame {
    double weight = 0.0;
    HdrImage image;
};

std::vector<DollyFrame> dolly(const std::string& lod, double radius, int frames, double fromPx,
                              double toPx)
{
    SceneRenderer renderer(sceneFromText(sceneText(lod)), testTableSource());
    std::vector<DollyFrame> out;
    for (int f = 0; f < frames; ++f) {
        const double size = fromPx + (toPx - fromPx) * f / (frames - 1);
        DollyFrame frame;
        frame.image = renderAt(renderer, distanceForSize(size, radius));
        const osg::Camera* camera = renderer.renderer().viewer()->getCamera();
        frame.weight = renderer.impostors()->weights(camera).at(0);
        out.push_back(std::move(frame));
    }
    return out;
}

// Largest excess of a switch frame's change over the larger of its neighbours' changes.
// change[k] = RMSE(frame k, frame k - 1); a switch is a frame whose mode differs from the last.
double worstPopExcess(const std::vector<DollyFrame>& frames, int& switches)
{
    std::vector<double> change(frames.size(), 0.0);
    for (size_t k = 1; k < frames.size(); ++k)
        change[k] = peakRelativeRmse(frames[k].image, frames[k - 1].image);
    if (std::getenv("NEBULA_IMPOSTOR_TRACE"))
        for (size_t k = 1; k < frames.size(); ++k)
            std::printf("[ImpostorTest]   frame %zu: w %.3f change %.4f\n", k, frames[k].weight,
                        change[k]);
    double worst = -1e9;
    switches = 0;
    for (size_t k = 2; k + 1 < frames.size(); ++k) {
        if (lodModeOf(frames[k].weight) == lodModeOf(frames[k - 1].weight)) continue;
        ++switches;
        const double neighbours = std::max(change[k - 1], change[k + 1]);
        std::printf(
            "[ImpostorTest]   switch at frame %zu (w %.2f -> %.2f): change %.4f, "
            "neighbours %.4f\n",
            k, frames[k - 1].weight, frames[k].weight, change[k], neighbours);
        worst = std::max(worst, change[k] - neighbours);
    }
    return worst;
}

TEST(Impostor, DollyThroughTheFadeHasNoPop)
{
    ASSERT_TRUE(haveGlContext());
    const std::string lod =
        "[lod]\nimpostor_below_px = 40.0\nfade_px = 24.0\nhysteresis_px = 4.0\n";
    const double radius = nebulaRadius(lod);
    // 30 -> 80 px in 26 frames (2 px a frame): all impostor, the fade (44 .. 68 px growing),
    // all full.
    const std::vector<DollyFrame> frames = dolly(lod, radius, 26, 30.0, 80.0);
    ASSERT_EQ(frames.front().weight, 1.0);
    ASSERT_EQ(frames.back().weight, 0.0);
    int switches = 0;
    const double excess = worstPopExcess(frames, switches);
    std::printf("[ImpostorTest] cross-fade: worst switch change above its neighbours %.4f\n",
                excess);
    EXPECT_EQ(switches, 2);  // impostor -> cross-fade -> full
    // The nebula grows by 2 px a frame, which changes the image by 0.5-0.9 % of its peak a
    // frame; measured excess at the switches 0.0001. A switch may add 0.003: the transmittance
    // step at the fade's start (ImpostorManager.h) on the 0.05 background, and the impostor's
    // 1 % error spread over the fade's 12 frames. The hard switch below exceeds it (0.0082).
    EXPECT_LT(excess, 0.003);

    // The control: a hard switch (no fade) at the same place pops by the impostor's whole
    // error at once, which the bound above must catch.
    const std::vector<DollyFrame> hard =
        dolly("[lod]\nimpostor_below_px = 56.0\nfade_px = 0.0\nhysteresis_px = 0.0\n", radius, 26,
              30.0, 80.0);
    int hardSwitches = 0;
    const double hardExcess = worstPopExcess(hard, hardSwitches);
    std::printf("[ImpostorTest] hard switch: change above its neighbours %.4f\n", hardExcess);
    EXPECT_EQ(hardSwitches, 1);
    EXPECT_GT(hardExcess, 0.003);
}

TEST(Impostor, OrbitRefreshesInTheCullTraversalAtTheAngle)
{
    ASSERT_TRUE(haveGlContext());
    const std::string lod = "[lod]\nimpostor_below_px = 1000.0\n";  // an impostor at any size
    SceneRenderer renderer(sceneFromText(sceneText(lod)), testTableSource());
    // 0.3 deg a frame about the nebula at a constant distance: captures at 0, 4, 8 (1.2 deg > 1).
    std::vector<int> captures;
    for (int f = 0; f <= 9; ++f) {
        renderAt(renderer, 100.0, 0.3 * f);
        if (renderer.impostors()->lastFrame().captures) captures.push_back(f);
        EXPECT_EQ(renderer.impostors()->lastFrame().impostor, 1) << "frame " << f;
    }
    EXPECT_EQ(captures, (std::vector<int>{0, 4, 8}));
}

}  // namespace
}  // namespace nebula::test
