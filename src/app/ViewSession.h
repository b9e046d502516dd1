#pragma once
// One scene in the window of `nebula view`: the interactive loop (events, navigation, dynamic
// resolution, the panel, scripts, screenshots, save scene) from the scene's set-up until quit,
// or until the scene file was edited and its new scene is built, which the next session shows
// (ViewCommand runs them one after another in the same window). An edit that does not load or
// does not build leaves the scene shown as it is and says why in the window.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/ViewWindow.h"
#include "app/ViewerPanel.h"
#include "render/core/SceneRenderer.h"
#include "scene/CameraPath.h"
#include "scene/CameraPathFile.h"
#include "scene/SceneFileWatch.h"
#include "scene/ViewScript.h"

namespace nebula {

struct ViewOptions {
    std::string scenePath;
    std::string size;                     // "WxH", empty: the scene's
    std::string record;                   // per-frame camera CSV written at exit
    std::string screenshotStem = "view";  // P writes STEM-0001.png (+ STEM-0001.csv, its camera)
    std::string screenshotSize;     // "WxH": screenshots rendered at that size; "": the frame's
    double exitAfterSeconds = 0.0;  // > 0: quit after that long (benchmarks, tests)
    std::string goTo;               // fly to this target at start
    double targetMs = 80.0;         // dynamic resolution: the frame time held while moving
    bool fixedQuality = false;      // no dynamic resolution
    bool noLabels = false;
    bool vsync = true;
    bool quiet = false;
    bool panel = false;     // --panel: open with the panel shown
    std::string script;     // --script: timed input events (scene/ViewScript.h)
    std::string saveStem;   // Ctrl+S writes STEM-0001.toml; "" = beside the scene, NAME-view
    std::string benchmark;  // --benchmark: a per-frame camera file flown, then figures
};

// The input read before the window opens.
struct ViewInputs {
    std::vector<ViewScriptEvent> script;
    std::vector<CameraSample> benchmarkPath;
};

// The scene shown: as its file says it, the file's text (what "save scene" rewrites), and the
// renderer made from it at the window's size.
struct ViewedScene {
    Scene fileScene;
    std::string text;
    std::unique_ptr<SceneRenderer> renderer;
};

// --size WxH into `render` (16..8192 each); InputError naming `option` otherwise.
void applyViewSize(const std::string& text, RenderSettings& render,
                   const std::string& option = "--size");

// Makes the renderer (with --size applied) in the window's current context. Throws what
// SceneRenderer throws (SceneDataError for data that cannot be used).
std::unique_ptr<ViewedScene> buildViewedScene(const Scene& scene, std::string text,
                                              const ViewOptions& options);

// What the window keeps from one scene to the next.
struct ViewProgress {
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    // Where the camera is, and the file's camera it started from: a reload keeps the window's
    // camera unless the file's camera is what was edited.
    std::optional<FrameView> fileCamera;
    CameraSample camera;  // the window's, exactly (eye, forward, up, fov)
    int selectedNebula = 0;
    int clockFrame = 0;
    bool goToDone = false;  // --goto is flown once
    bool fullScreen = false;
    int windowedX = 40, windowedY = 40, windowedW = 0, windowedH = 0;
    int shots = 0, saves = 0, glErrors = 0, reloads = 0;
    size_t nextScriptEvent = 0;
    double scriptClock = 0.0;
    std::vector<CameraSample> recorded;
    // The benchmark's figures (ms): every frame, those while moving, camera stops to full
    // quality, panel changes to the frame showing them (uniforms; re-illuminations).
    std::vector<double> frameMs, movingMs, toFullMs, uniformMs, sweepMs;
};

// Runs the session; returns the next scene when the file was edited and reloaded, null at quit.
std::unique_ptr<ViewedScene> runViewSession(ViewedScene& shown, ViewWindow& window,
                                            ViewerPanel& panel, Labels& labels,
                                            SceneFileWatch& watch, ViewProgress& progress,
                                            const ViewOptions& options, const ViewInputs& inputs);

// Tries the scene file's text as the next scene: loaded and built, or null with the errors
// shown in the window and on stderr.
std::unique_ptr<ViewedScene> tryViewedScene(const std::string& text, ViewerPanel& panel,
                                            const ViewOptions& options);

}  // namespace nebula
