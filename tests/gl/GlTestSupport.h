#pragma once
// Shared by the GL-tier tests: one headless EGL context for the whole run, image comparison
// metrics, the reference-image protocol (candidate and diff written on failure;
// NEBULA_UPDATE_REFERENCES=1 rewrites references, which a commit must then justify, and skips
// the comparison), and waiting for background threads.

#include <chrono>
#include <functional>
#include <string>

#include "render/core/FrameImages.h"
#include "scene/Scene.h"

namespace nebula::test {

// Aborts the test (GTEST_SKIP is not used: a missing context is a failure) if none exists.
bool haveGlContext();
// Mesa llvmpipe (the CI renderer) filters float textures in full float precision; hardware
// GPUs use reduced-precision filter weights, which some tolerances must allow for.
bool isLlvmpipe();

Scene loadTestScene(const std::string& relativePath);  // relative to tests/; asserts it loads

struct ImageDifference {
    double rmse = 0.0;          // over all RGB channels, in 8-bit units
    int maxAbs = 0;             // largest channel difference, 8-bit units
    double fractionOver = 0.0;  // fraction of pixels with any channel differing by > maxAbsAllowed
};

ImageDifference compareLdr(const LdrImage& a, const LdrImage& b, int perPixelThreshold);

// With NEBULA_UPDATE_REFERENCES set: writes `candidate` as tests/reference/<name>.png, prints
// "references rewritten" and returns true; the caller then reports the test as skipped
// (GTEST_SKIP), not passed, since nothing was compared. Without it: returns false.
bool rewriteReferenceIfAsked(const std::string& name, const LdrImage& candidate);

// Compares `candidate` with tests/reference/<name>.png. On mismatch writes
// <output>/<name>.candidate.png and <name>.diff.png. Returns the difference; `referenceFound`
// false when the reference is missing. Never writes the reference (rewriteReferenceIfAsked does).
ImageDifference compareWithReference(const std::string& name, const LdrImage& candidate,
                                     int perPixelThreshold, bool& referenceFound);

std::string outputPath(const std::string& fileName);

// Runs the `nebula` executable with `arguments` (already quoted for the shell) as a user would,
// appending its output to `logPath`, which is printed when it fails; returns its exit status.
int runNebulaLogged(const std::string& logPath, const std::string& arguments);

// The tolerances of the scene reference images (SceneImageTest, FlightImageTest), in 8-bit sRGB
// levels. The references were made with Mesa llvmpipe on this project's CI machine kind;
// llvmpipe is deterministic there, but its JIT may fuse multiply-adds differently on another x86
// CPU, moving float results by ~1e-7 relative per step. Over ~200 compounding segments and a
// steep sRGB curve near black that stays well below one level on average and a few levels at
// worst, so:
//  - RMSE <= 0.75 level: any real change (a step rule, a missed half of the volume, wrong
//    blending order, a camera path off by a pixel) moves whole regions by many levels and the
//    RMSE by > 2;
//  - at most 0.5 % of pixels may differ by more than 3 levels (isolated edge pixels where a ray
//    just grazes the cube), and no pixel by more than 24.
struct SceneReferenceTolerance {
    static constexpr double kMaxRmse = 0.75;
    static constexpr int kPerPixelLevels = 3;
    static constexpr double kMaxFractionOver = 0.005;
    static constexpr int kMaxAbs = 24;
};

// Compares `image` with tests/reference/<name>.png under SceneReferenceTolerance (gtest
// expectations, named), or rewrites the reference when asked (rewriteReferenceIfAsked): then
// returns true and the caller skips.
bool expectMatchesSceneReference(const std::string& name, const LdrImage& image);

// Waiting for the renderer's background threads (time-step prefetch, full-resolution loads),
// which run at nice 19: on a loaded machine they may get no CPU for seconds, so a wait is
// bounded by wall time, generously, never by a count of frames or tries.
constexpr std::chrono::seconds kWaitTimeout{60};

// Until `done()` holds: calls `step()` (typically a frame, which moves uploads on and takes in
// what is prepared; may be empty) and sleeps `pause` (the CPU a real frame's wait would leave
// the worker), then checks again. Returns true once `done()` holds (at once if it already does);
// after `timeout` adds a failure saying how long it waited for `what` and returns false.
bool waitUntil(const std::string& what, const std::function<bool()>& done,
               const std::function<void()>& step, std::chrono::milliseconds pause,
               std::chrono::milliseconds timeout = kWaitTimeout);

// RMSE over every RGB value of two HDR images, relative to the largest value of `reference`.
double peakRelativeRmse(const HdrImage& a, const HdrImage& reference);

}  // namespace nebula::test
