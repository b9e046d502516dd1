// Issue 16: frame N of an image sequence is the same image whichever frames the process drew
// before it, under [lod] too (ImpostorReplay, scene/ImpostorPolicy.h), and the cross-fades that
// the replayed state keeps are still smooth.
//   - through the `nebula` executable as a user runs it: an orbit whose nebulae cross the fade,
//     rendered as frames 0-5 in one process, 3-5 in another and 5 alone: bitwise equal EXRs;
//     again with histogram normalisation on (its range is carried from frame to frame);
//   - in one process, a slow approach through the fade rendered backwards: every frame must be
//     the frame rendered forwards, and the largest change at a mode switch stays within the
//     largest change between ordinary frames.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "app/ImageWriter.h"
#include "render/core/SceneRenderer.h"
#include "scene/ImpostorPolicy.h"

namespace nebula::test {
namespace {

namespace fs = std::filesystem;

fs::path workFolder(const std::string& name)
{
    const fs::path f = outputPath("sequence-determinism-" + name);
    fs::remove_all(f);
    fs::create_directories(f);
    return f;
}

int runNebula(const fs::path& folder, const std::string& arguments)
{
    return runNebulaLogged((folder / "nebula.log").string(), arguments);
}

// An orbit of 60 deg in 6 frames about five nebulae at different distances from the axis, so
// that their sizes change: some cross the fade (24 .. 40 px), one impostor budget a frame with
// a 2 deg refresh angle, so which impostor is re-made from which eye depends on the frames before.
std::string orbitScene(const std::string& renderExtra)
{
    std::ifstream in(std::string(NEBULA_TESTS_DIR) + "/scenes/lod_impostors.toml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    auto replace = [&s](const std::string& from, const std::string& to) {
        const size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) s.replace(at, from.size(), to);
    };
    replace("width = 160\nheight = 96\nsteps = 64",
            "width = 96\nheight = 64\nsteps = 48" + renderExtra);
    replace(
        "[lod]\nimpostor_below_px = 40.0\nfade_px = 16.0",
        "[animation]\nframes = 6\norbit_deg = 60.0\n\n[lod]\nimpostor_below_px = 24.0\n"
        "fade_px = 16.0\nhysteresis_px = 6.0\nrefreshes_per_frame = 1\nrefresh_angle_deg = 2.0");
    return s;
}

struct Difference {
    size_t pixels = 0;       // pixels with any channel different (bitwise)
    double peakShare = 0.0;  // largest difference over the reference's peak
};

Difference compare(const HdrImage& a, const HdrImage& b)
{
    Difference d;
    if (a.width != b.width || a.height != b.height) {
        d.pixels = size_t(-1);
        return d;
    }
    float peak = 0.0f, worst = 0.0f;
    for (size_t p = 0; p < a.rgba.size() / 4; ++p) {
        bool differs = false;
        for (int c = 0; c < 4; ++c) {
            const float x = a.rgba[p * 4 + c], y = b.rgba[p * 4 + c];
            if (c < 3) peak = std::max(peak, std::fabs(y));
            if (std::memcmp(&x, &y, sizeof x) != 0) differs = true;
            if (c < 3) worst = std::max(worst, std::fabs(x - y));
        }
        if (differs) ++d.pixels;
    }
    d.peakShare = peak > 0.0f ? worst / peak : 0.0;
    return d;
}

void expectSameFramesWhateverTheRange(const std::string& name, const std::string& renderExtra)
{
    const fs::path folder = workFolder(name);
    const fs::path scene = folder / "orbit.toml";
    std::ofstream(scene) << orbitScene(renderExtra);
    const std::string common = "render '" + scene.string() + "' --format exr --quiet --out '";
    ASSERT_EQ(runNebula(folder, common + (folder / "all").string() + "'"), 0);
    ASSERT_EQ(runNebula(folder, common + (folder / "late").string() + "' --frames 3-5"), 0);
    ASSERT_EQ(runNebula(folder, common + (folder / "last").string() + "' --frames 5"), 0);
    auto frame = [&](const char* run, int f) {
        char file[32];
        std::snprintf(file, sizeof file, "orbit_%04d.exr", f);
        return readExr((folder / run / file).string());
    };
    for (int f = 3; f <= 5; ++f) {
        const HdrImage whole = frame("all", f);
        ASSERT_GT(whole.width, 0);
        const Difference late = compare(frame("late", f), whole);
        std::printf(
            "[SequenceDeterminismTest] %s frame %d: 3-5 vs 0-5: %zu pixels differ, up to "
            "%.4f of the peak\n",
            name.c_str(), f, late.pixels, late.peakShare);
        // Bitwise: the same executable, scene and machine; any difference is carried state.
        EXPECT_EQ(late.pixels, 0u) << "frame " << f;
        if (f == 5) {
            const Difference last = compare(frame("last", f), whole);
            std::printf(
                "[SequenceDeterminismTest] %s frame 5 alone vs 0-5: %zu pixels differ, up "
                "to %.4f of the peak\n",
                name.c_str(), last.pixels, last.peakShare);
            EXPECT_EQ(last.pixels, 0u);
        }
    }
}

TEST(SequenceDeterminism, LodOrbitFramesDoNotDependOnTheRangeRendered)
{
    ASSERT_TRUE(haveGlContext());
    // The scene really does what the test is about: cross-fades, and more stale impostors than
    // the budget re-makes (so the records depend on the frames before).
    SceneRenderer renderer(sceneFromText(orbitScene("")), testTableSource());
    ASSERT_NE(renderer.impostors(), nullptr);
    int crossFades = 0, impostors = 0, captures = 0;
    for (int f = 0; f < 6; ++f) {
        renderer.renderFrame(f);
        const ImpostorManager::FrameCounts& counts = renderer.impostors()->lastFrame();
        crossFades += counts.crossFade;
        impostors += counts.impostor;
        if (f > 0) captures += counts.captures;
    }
    std::printf(
        "[SequenceDeterminismTest] orbit: %d cross-fading, %d impostor nebula-frames, %d "
        "re-makes after frame 0\n",
        crossFades, impostors, captures);
    EXPECT_GT(crossFades, 0);
    EXPECT_GT(impostors, 0);
    EXPECT_GT(captures, 0);

    expectSameFramesWhateverTheRange("lod", "");
}

TEST(SequenceDeterminism, HistogramNormalisedFramesDoNotDependOnTheRangeRendered)
{
    ASSERT_TRUE(haveGlContext());
    // The normalisation range is kept from the frame that measured it (HistogramCache.h).
    expectSameFramesWhateverTheRange("histogram", "\nhistogram_normalization = \"luminance\"");
}

// --- smooth fades in sequence mode ---

constexpr int kImage = 96;

// One emission-absorption nebula (no jitter, a dim grey background so a wrong transmittance
// shows) on the x axis, 50 pc from the orbit's centre; the camera orbits the centre at 100 pc
// by 30 deg, from 45 deg before the x axis (the nebula 74 pc away, 29 deg off the axis) to 15
// deg before it (52 pc, 14 deg): a slow approach through the fade. A 90 deg field keeps it in view.
std::string approachScene(const std::string& lod, int frames)
{
    std::ostringstream s;
    s << "[render]\nwidth = " << kImage << "\nheight = " << kImage
      << "\nsteps = 64\njitter = false\nbackground = [0.05, 0.05, 0.05]\n"
         "[camera]\nposition = [70.71067811865476, -70.71067811865476, 0.0]\nlook_at = [0.0, 0.0, "
         "0.0]\n"
         "up = [0.0, 0.0, 1.0]\nfov_deg = 90.0\n"
         "[animation]\nframes = "
      << frames << "\norbit_deg = " << 30.0 * frames / (frames - 1) << "\n"
      << "[[nebula]]\nname = \"cloud\"\nposition = [50.0, 0.0, 0.0]\nsize_pc = 40.0\n"
         "optics_model = \"emission_absorption\"\n"
         "[nebula.generator]\nseed = 5\nresolution = 64\n"
         "[nebula.optics]\ndensity_scale = 0.8\nemission_strength = 0.8\n"
      << lod;
    return s.str();
}

struct ApproachFrame {
    double weight = 0.0;
    HdrImage image;
};

// The frames rendered in `order` by one renderer, returned in frame order.
std::vector<ApproachFrame> approach(const std::string& lod, int frames, bool backwards)
{
    SceneRenderer renderer(sceneFromText(approachScene(lod, frames)), testTableSource());
    EXPECT_NE(renderer.impostors(), nullptr);
    std::vector<ApproachFrame> out(static_cast<size_t>(frames));
    for (int k = 0; k < frames; ++k) {
        const int f = backwards ? frames - 1 - k : k;
        renderer.renderFrame(f);
        out[size_t(f)].image = renderer.readFrame().hdr;
        out[size_t(f)].weight =
            renderer.impostors()->weights(renderer.renderer().viewer()->getCamera()).at(0);
    }
    return out;
}

struct FadeFigures {
    int switches = 0;
    double worstSwitch = 0.0;  // largest change (RMSE of the peak) into a frame whose mode differs
    double worstOrdinary = 0.0;  // largest change between frames of the same mode
    // Largest excess of a switch's change over the larger of its neighbours' (ImpostorTest's
    // measure: the camera's own motion changes every frame, a pop only the switch's).
    double worstExcess = -1e9;
};

FadeFigures fadeFigures(const std::vector<ApproachFrame>& frames)
{
    FadeFigures out;
    std::vector<double> changes(frames.size() + 1, 0.0);
    for (size_t k = 1; k < frames.size(); ++k)
        changes[k] = peakRelativeRmse(frames[k].image, frames[k - 1].image);
    for (size_t k = 1; k < frames.size(); ++k) {
        const double change = changes[k];
        const bool isSwitch = lodModeOf(frames[k].weight) != lodModeOf(frames[k - 1].weight);
        if (std::getenv("NEBULA_IMPOSTOR_TRACE"))
            std::printf("[SequenceDeterminismTest]   frame %zu: w %.3f change %.4f%s\n", k,
                        frames[k].weight, change, isSwitch ? " (switch)" : "");
        if (isSwitch) {
            ++out.switches;
            out.worstSwitch = std::max(out.worstSwitch, change);
            out.worstExcess =
                std::max(out.worstExcess, change - std::max(changes[k - 1], changes[k + 1]));
        } else {
            out.worstOrdinary = std::max(out.worstOrdinary, change);
        }
    }
    return out;
}

TEST(SequenceDeterminism, ReplayedFadesStaySmooth)
{
    ASSERT_TRUE(haveGlContext());
    constexpr int kFrames = 30;
    // Growing from ~33 to ~49 px (~0.55 px a frame): all impostor below 36, all full from 46 px
    // (the fade 34 .. 44 shifted by the hysteresis).
    const std::string lod =
        "[lod]\nimpostor_below_px = 34.0\nfade_px = 10.0\nhysteresis_px = 2.0\n";
    const std::vector<ApproachFrame> forwards = approach(lod, kFrames, false);
    const std::vector<ApproachFrame> backwards = approach(lod, kFrames, true);
    for (int f = 0; f < kFrames; ++f) {
        EXPECT_EQ(forwards[size_t(f)].weight, backwards[size_t(f)].weight) << "frame " << f;
        EXPECT_EQ(compare(backwards[size_t(f)].image, forwards[size_t(f)].image).pixels, 0u)
            << "frame " << f;
    }
    ASSERT_EQ(forwards.front().weight, 1.0);
    ASSERT_EQ(forwards.back().weight, 0.0);
    const FadeFigures fade = fadeFigures(backwards);
    std::printf(
        "[SequenceDeterminismTest] fade (rendered backwards): %d switches, largest change "
        "at a switch %.4f, largest between ordinary frames %.4f (RMSE of the peak); worst "
        "switch above its neighbours %.4f\n",
        fade.switches, fade.worstSwitch, fade.worstOrdinary, fade.worstExcess);
    EXPECT_EQ(fade.switches, 2);  // impostor -> cross-fade -> full
    // A switch may add 0.003 to its neighbours' change: the bound of ImpostorTest's dolly, for
    // the same reasons (the transmittance step where the fade meets the impostor on the 0.05
    // background, the impostor's ~1 % error spread over the fade's frames). The hard switch
    // below exceeds it.
    EXPECT_LT(fade.worstExcess, 0.003);
    EXPECT_LT(fade.worstSwitch, fade.worstOrdinary + 0.003);

    // The control: no fade, so the switch pops by the impostor's whole error at once.
    const FadeFigures hard = fadeFigures(approach(
        "[lod]\nimpostor_below_px = 41.0\nfade_px = 0.0\nhysteresis_px = 0.0\n", kFrames, true));
    std::printf(
        "[SequenceDeterminismTest] hard switch: %d switches, change at the switch %.4f, "
        "largest between ordinary frames %.4f, above its neighbours %.4f\n",
        hard.switches, hard.worstSwitch, hard.worstOrdinary, hard.worstExcess);
    EXPECT_EQ(hard.switches, 1);
    EXPECT_GT(hard.worstExcess, 0.003);
}

}  // namespace
}  // namespace nebula::test
