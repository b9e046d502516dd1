// [render] auto_exposure (issue 16; scene/AutoExposure.h) through `nebula render` as a user runs
// it: a flight from a dim nebula to a bright one, then a hold.
//   - the PNG frames (which the exposure reaches; the EXRs are linear) are the same bitwise
//     whichever range a process renders: the adaptation is a function of the flight;
//   - after the arrival the exposure closes in on the key without ringing and settles there,
//     where the fixed exposure leaves the bright view stops over it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>
#include <vector>

#include "GlTestSupport.h"
#include "app/ImageWriter.h"
#include "scene/AutoExposure.h"

namespace nebula::test {
namespace {

namespace fs = std::filesystem;
constexpr int kFrames = 24;  // 1.5 s at 16 frames/s

fs::path workFolder()
{
    static const fs::path folder = [] {
        const fs::path f = outputPath("auto-exposure");
        fs::remove_all(f);
        fs::create_directories(f);
        return f;
    }();
    return folder;
}

int runNebula(const std::string& arguments)
{
    return runNebulaLogged((workFolder() / "nebula.log").string(), arguments);
}

// Surface brightness does not change with distance, so the flight trucks sideways from a dim
// nebula to its neighbour, a hundred times brighter (6.6 stops), each filling the view from
// 8 pc, by 0.5 s, and holds there for 1 s: four adaptation times of 0.25 s.
std::string flightScene(bool autoExposure)
{
    std::ostringstream s;
    s << "[render]\nwidth = 48\nheight = 48\nsteps = 48\njitter = false\n"
      << (autoExposure ? "auto_exposure = true\nauto_exposure_seconds = 0.25\n" : "")
      << "[camera]\nposition = [0.0, -8.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 40.0\n"
         "[animation]\nframes_per_second = 16.0\n";
    for (const auto& [name, x, emission] :
         {std::tuple{"dim", 0.0, 0.05}, std::tuple{"bright", 6.5, 5.0}})
        s << "[[nebula]]\nname = \"" << name << "\"\nposition = [" << x
          << ", 0.0, 0.0]\nsize_pc = 6.0\n"
          << "optics_model = \"emission_absorption\"\n[nebula.generator]\nseed = 5\nresolution = "
             "32\n"
          << "[nebula.optics]\nemission_strength = " << emission << "\ndensity_scale = 0.01\n";
    s << "[flight]\n"
         "[[flight.key]]\ntime_s = 0.0\nposition = [0.0, -8.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\n"
         "[[flight.key]]\ntime_s = 0.5\nposition = [6.5, -8.0, 0.0]\nlook_at = [6.5, 0.0, 0.0]\n"
         "[[flight.key]]\ntime_s = 1.4375\nposition = [6.5, -7.9, 0.0]\nlook_at = [6.5, 0.0, "
         "0.0]\n";
    return s.str();
}

// exposure_stops of --frame-stats, by frame.
std::vector<double> exposures(const fs::path& csv)
{
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<double> e(kFrames, std::nan(""));
    while (std::getline(in, line)) {
        int frame = 0;
        double a, b, d, stops;
        int c;
        if (std::sscanf(line.c_str(), "%d,%lf,%lf,%d,%lf,%lf", &frame, &a, &b, &c, &d, &stops) ==
                6 &&
            frame >= 0 && frame < kFrames)
            e[size_t(frame)] = stops;
    }
    return e;
}

std::string frameFile(const fs::path& folder, const char* stem, int f, const char* ext)
{
    char name[64];
    std::snprintf(name, sizeof name, "%s_%04d.%s", stem, f, ext);
    return (folder / name).string();
}

TEST(AutoExposureImage, FramesAreTheSameWhateverTheRangeAndTheViewIsExposedToTheKey)
{
    ASSERT_TRUE(haveGlContext());
    const fs::path autoScene = workFolder() / "auto.toml", fixedScene = workFolder() / "fixed.toml";
    std::ofstream(autoScene) << flightScene(true);
    std::ofstream(fixedScene) << flightScene(false);
    const std::string common =
        "render '" + autoScene.string() + "' --format png,exr --quiet --out '";
    ASSERT_EQ(runNebula(common + (workFolder() / "all").string() + "' --frame-stats '" +
                        (workFolder() / "all.csv").string() + "'"),
              0);
    ASSERT_EQ(
        runNebula(common + (workFolder() / "late").string() + "' --frames 13-15 --frame-stats '" +
                  (workFolder() / "late.csv").string() + "'"),
        0);
    ASSERT_EQ(runNebula("render '" + fixedScene.string() + "' --format png,exr --quiet --out '" +
                        (workFolder() / "fixed").string() + "'"),
              0);

    // Bitwise: the probes frames 13-15 read are rendered in that process as in the whole run.
    const std::vector<double> all = exposures(workFolder() / "all.csv");
    const std::vector<double> late = exposures(workFolder() / "late.csv");
    for (int f = 13; f <= 15; ++f) {
        EXPECT_EQ(all[size_t(f)], late[size_t(f)]) << "frame " << f;
        const LdrImage a = readPng(frameFile(workFolder() / "all", "auto", f, "png"));
        const LdrImage b = readPng(frameFile(workFolder() / "late", "auto", f, "png"));
        ASSERT_EQ(a.rgba.size(), b.rgba.size());
        EXPECT_TRUE(a.rgba == b.rgba) << "frame " << f << " differs between 0-23 and 13-15";
    }

    // Exposed brightness (the measure plus the exposure applied) per frame.
    const double key = std::log2(0.18);
    double previousDeviation = 1e9, autoEnd = 0.0, fixedEnd = 0.0, fixedStart = 0.0;
    for (int f = 0; f < kFrames; ++f) {
        const std::optional<double> measured =
            frameLog2Luminance(readExr(frameFile(workFolder() / "all", "auto", f, "exr")));
        const std::optional<double> fixed =
            frameLog2Luminance(readExr(frameFile(workFolder() / "fixed", "fixed", f, "exr")));
        ASSERT_TRUE(measured && fixed) << "frame " << f;
        const double exposed = *measured + all[size_t(f)];
        std::printf(
            "[AutoExposureImage] frame %2d: brightness %+.2f stops, exposure %+.2f, exposed %+.2f "
            "(key %+.2f); fixed exposure: exposed %+.2f\n",
            f, *measured, all[size_t(f)], exposed, key, *fixed);
        // From the arrival (0.5 s, frame 8) on, the view is still: the adaptation closes in on
        // the key without ringing (0.03 stops: the held view still drifts by the last 0.1 pc).
        const double deviation = std::abs(exposed - key);
        if (f >= 8) EXPECT_LE(deviation, previousDeviation + 0.03) << "frame " << f;
        previousDeviation = deviation;
        autoEnd = exposed;
        fixedEnd = *fixed;
        if (f == 0) fixedStart = *fixed;
    }
    // Held for four adaptation times (ages past three are outside the window): settled on the
    // key. 0.25 stops: the 4 % by which the window's normalisation over-weights the newest
    // probes, of the 6.6-stop step (measured: 0.01).
    EXPECT_NEAR(autoEnd, key, 0.25);
    // No fixed exposure suits both ends: they are 6.6 stops apart (measured with the scene's
    // 0 stops: 8.8 stops under the key at the start, 1.8 at the end).
    EXPECT_GT(fixedEnd - fixedStart, 5.0);
}

}  // namespace
}  // namespace nebula::test
