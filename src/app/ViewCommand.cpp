// `nebula view SCENE`: the scene in an X11 window (app/ViewWindow.h: osgViewer's
// GraphicsWindowX11, GLX), on the same SceneRenderer as `nebula render`: the window's GL context
// is made current and the SceneRenderer's OffscreenRenderer draws into its FBO textures in it
// exactly as it does in the EGL context of `render` (scene graph, impostors, residency, stars,
// Milky Way, post pass); the tone-mapped frame is then copied into the window. So the window
// shows, pixel for pixel, what `render` writes for the same camera (tests/viewer checks it under
// Xvfb).
//
// The interactive loop is app/ViewSession.h, one session per scene: the scene file is watched
// (scene/SceneFileWatch.h) and an edit saved elsewhere (or F5) is loaded into the same window,
// from the same camera; an edit that does not load keeps the scene shown and says why in the
// window. A scene file that does not load at start opens the window with the errors, and the
// scene appears when the file is fixed.
//
// Navigation is scene/Navigation.h (pure math; go-to is a FlightPath FlyTo, i.e. ZoomPanPath).
// Keys: W/S A/D R/F and the arrows fly (or, orbiting, zoom, turn and rise), Q/E roll, left-drag
// looks (orbiting: turns about the centre), N flies to the next nebula, O orbits the selected or
// nearest nebula (again: back to flying), a click flies to what is under the pointer, G types a
// name (Tab completes, Return flies there, Escape cancels), L toggles the labels, F11 full screen,
// P writes a screenshot of the window (the frame, before the labels are drawn over it), H shows
// the panel (app/ViewerPanel.h), Ctrl+S saves the scene (scene/SceneSaving.h), F5 loads the scene
// file again, Escape quits. --script plays timed input (scene/ViewScript.h), --benchmark flies a
// camera file and prints figures.

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <osg/GL>
#include <osg/GLObjects>
#include <osgGA/EventQueue>
#include <thread>
#include <vector>

#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ViewSession.h"
#include "app/ViewWindow.h"
#include "app/ViewerPanel.h"
#include "data/TemporaryFiles.h"
#include "scene/CameraPathFile.h"
#include "scene/SceneLoader.h"

namespace nebula {

namespace {

// No scene yet (its file did not load at start): the window shows why until the file is fixed,
// then returns its scene; null when the window is closed first.
std::unique_ptr<ViewedScene> waitForScene(ViewWindow& window, ViewerPanel& panel,
                                          SceneFileWatch& watch, const ViewOptions& options)
{
    const bool panelShown = panel.shown();  // nothing to edit yet
    if (panelShown) panel.toggle();
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    std::unique_ptr<ViewedScene> scene;
    bool quit = false;
    while (!scene && !quit) {
        bool again = false;
        for (const osg::ref_ptr<osgGA::Event>& event : takeWindowEvents(window)) {
            const osgGA::GUIEventAdapter* ea = event->asGUIEventAdapter();
            if (!ea) continue;
            using E = osgGA::GUIEventAdapter;
            if (ea->getEventType() == E::KEYDOWN && ea->getKey() == E::KEY_Escape) quit = true;
            if (ea->getEventType() == E::KEYDOWN && ea->getKey() == E::KEY_F5) again = true;
            if (ea->getEventType() == E::CLOSE_WINDOW || ea->getEventType() == E::QUIT_APPLICATION)
                quit = true;
            if (ea->getEventType() == E::RESIZE) {
                window.width = std::max(1, ea->getWindowWidth());
                window.height = std::max(1, ea->getWindowHeight());
            }
        }
        if (std::optional<std::string> text =
                again ? std::optional<std::string>(watch.take()) : watch.poll())
            scene = tryViewedScene(*text, panel, options);
        LdrImage black;
        black.width = window.width;
        black.height = window.height;
        black.rgba.assign(size_t(black.width) * black.height * 4, 0);
        const auto now = std::chrono::steady_clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        PanelValues none;
        present(black, window, nullptr, nullptr, Labels{}, nullptr,
                [&] { panel.draw(none, "", window.width, window.height, dt); });
        window.window->swapBuffers();
        if (options.exitAfterSeconds > 0.0 &&
            std::chrono::duration<double>(now - t0).count() >= options.exitAfterSeconds)
            quit = true;
        if (!scene && !quit) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (panelShown) panel.toggle();
    return scene;
}

int runView(const ViewOptions& options)
{
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) {
        std::cerr << "nebula view: no X display (DISPLAY is not set): use `nebula render`, or run "
                     "under xvfb-run\n";
        return kExitBadInput;
    }
    // A file that cannot be read at all is refused at once; one that reads but does not load
    // opens the window with its errors (a scene being written is fixed there), except under
    // --script or --benchmark.
    // The watch first, so that an edit made while the scene is set up is seen as one.
    SceneFileWatch watch(options.scenePath, "");
    const std::string text = watch.take();
    SceneLoadResult loaded = loadSceneFile(options.scenePath);
    // Scripts and benchmarks are automation: nobody is there to fix the file.
    const bool unreadable =
        !loaded.ok() &&
        (!std::filesystem::is_regular_file(options.scenePath) ||
         (loaded.errors.front().line == 0 && loaded.errors.front().keyPath.empty()));
    if (!loaded.ok()) {
        for (const SceneError& error : loaded.errors) std::cerr << error.format() << "\n";
        if (unreadable || !options.script.empty() || !options.benchmark.empty())
            return kExitBadInput;
    }
    try {
        // Checked whole before the window opens.
        ViewInputs inputs;
        if (!options.script.empty()) inputs.script = readViewScript(options.script);
        if (!options.benchmark.empty()) {
            CameraPathReadResult path = readCameraPathFile(options.benchmark);
            if (!path.ok()) throw InputError("--benchmark: " + path.error);
            inputs.benchmarkPath = std::move(path.samples);
        }
        RenderSettings size = loaded.ok() ? loaded.scene.render : RenderSettings{};
        if (!options.size.empty()) applyViewSize(options.size, size);
        if (!options.screenshotSize.empty()) {
            RenderSettings checked;
            applyViewSize(options.screenshotSize, checked,
                          "--screenshot-size");  // before the window
        }
        if (!options.record.empty()) {
            const std::filesystem::path parent =
                std::filesystem::path(options.record).parent_path();
            if (!parent.empty() && !std::filesystem::is_directory(parent))
                throw InputError("--record: folder " + parent.string() + " does not exist");
        }
        std::string error;
        ViewWindow window = openViewWindow(
            size.width, size.height, "nebula view " + options.scenePath, options.vsync, error);
        if (!window.window) {
            std::cerr << "nebula view: " << error << "\n";
            return kExitBadInput;
        }
        if (!options.quiet)
            std::cerr << "[view] OpenGL: " << (const char*)glGetString(GL_RENDERER) << ", window "
                      << window.width << "x" << window.height << "\n";
        ViewerPanel panel;
        if (options.panel) panel.toggle();
        Labels labels = makeLabels(window);
        labels.shown = !options.noLabels;
        ViewProgress progress;

        // The scene shown, and the next one each time the file is edited; owned here so that
        // each is destroyed with the window's context still current, and the GL objects it made
        // counted as released (the quit check below).
        std::unique_ptr<ViewedScene> shown;
        if (loaded.ok()) {
            shown = buildViewedScene(loaded.scene, text, options);
        } else {
            std::string why;
            for (const SceneError& e : loaded.errors) why += e.format() + "\n";
            panel.showNotice(why + "Fix the file and save it (or press F5): it is loaded then.",
                             true);
            shown = waitForScene(window, panel, watch, options);
        }
        const bool everShown = shown != nullptr;
        int width = 0, height = 0;
        while (shown) {
            width = shown->renderer->scene().render.width;
            height = shown->renderer->scene().render.height;
            std::unique_ptr<ViewedScene> next =
                runViewSession(*shown, window, panel, labels, watch, progress, options, inputs);
            shown.reset();  // its GL objects released before the next one makes its own
            shown = std::move(next);
        }

        if (!options.record.empty() && everShown) {
            std::vector<CameraSample>& recorded = progress.recorded;
            if (recorded.empty()) recorded.push_back(progress.camera);
            writeTextAtomically(
                options.record,
                cameraPathText(recorded, "recorded by nebula view " + options.scenePath));
            if (!options.quiet)
                std::cerr << "[view] recorded " << recorded.size() << " camera(s) to "
                          << options.record << "\n";
        }
        auto summary = [&](std::vector<double> ms, const char* what) {
            if (ms.empty()) return;
            std::sort(ms.begin(), ms.end());
            const double median = ms[ms.size() / 2];
            const double p95 = ms[std::min(ms.size() - 1, size_t(0.95 * ms.size()))];
            std::cerr << "[view] " << ms.size() << " " << what << " at " << width << "x" << height
                      << ": median " << median << " ms (" << 1e3 / median << " fps), p95 " << p95
                      << " ms, worst " << ms.back() << " ms\n";
        };
        if (!options.quiet) {
            summary(progress.frameMs, "frames");
            summary(progress.movingMs, "frames moving");
            auto figures = [](std::vector<double> values, const char* what) {
                if (values.empty()) return;
                std::sort(values.begin(), values.end());
                std::cerr << "[view] " << values.size() << " " << what << ": median "
                          << values[values.size() / 2] << " ms, worst " << values.back() << " ms\n";
            };
            figures(progress.uniformMs, "panel changes applied at once, to the frame showing them");
            figures(progress.sweepMs, "re-illuminations, from the change to the frame showing it");
            figures(progress.toFullMs, "stops of the camera, to the first full-quality frame");
            if (progress.reloads > 0)
                std::cerr << "[view] the scene file was loaded again " << progress.reloads
                          << " time(s)\n";
        }
        // Quit cleanly: every GL object the scenes made released with them, no GL error on the
        // way.
        panel.releaseGl();
        osg::flushAllDeletedGLObjects(window.contextId());
        const LiveGlObjects left = liveGlObjects(window);
        int& glErrors = progress.glErrors;
        for (int k = 0; k < 16 && glGetError() != GL_NO_ERROR; ++k) ++glErrors;
        if (!options.quiet || glErrors > 0 || left.total() > 0)
            std::cerr << "[view] quit: " << glErrors << " GL errors in " << progress.frameMs.size()
                      << " frames; GL objects left: " << left.textures << " textures, "
                      << left.buffers << " buffers, " << left.framebuffers << " framebuffers, "
                      << left.programs << " programs, " << left.shaders << " shaders\n";
        window.context->releaseContext();
        if (!everShown) {
            std::cerr << "nebula view: " << options.scenePath
                      << " never loaded (the window was closed first)\n";
            return kExitBadInput;
        }
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula view: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const SceneDataError& e) {
        std::cerr << "nebula view: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "nebula view: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addViewCommand(CLI::App& app, int& exitCode)
{
    auto options = std::make_shared<ViewOptions>();
    CLI::App* cmd = app.add_subcommand(
        "view",
        "Explore a scene in an X11 window: fly (WASD, arrows, R/F, Q/E, mouse drag), orbit (O), "
        "go to the next nebula (N), a clicked one or a named one (G, Tab completes), "
        "labels (L), full screen (F11), screenshot (P), quit (Esc); time-evolving nebulae: "
        "play/pause (Space), slower/faster ([ ]), reverse (B), a frame back/forward (, .); "
        "the panel (H), save the scene (Ctrl+S)");
    cmd->add_option("scene", options->scenePath, "Scene file (TOML); see docs/scene-reference.md")
        ->required();
    cmd->add_option("--size", options->size,
                    "Window and image size WIDTHxHEIGHT, overriding [render]");
    cmd->add_option(
        "--record", options->record,
        "At exit, write the camera of every frame flown to this CSV file (the per-frame "
        "camera format of `nebula flight export`, for [flight] camera_file)");
    cmd->add_option(
           "--screenshot", options->screenshotStem,
           "P writes STEM-0001.png (the window's pixels before the labels), STEM-0001-labels.png "
           "(what the window shows: with the labels and the panel), STEM-0001.exr (the HDR "
           "frame, with its camera) and STEM-0001.csv (its camera)")
        ->capture_default_str();
    cmd->add_option("--screenshot-size", options->screenshotSize,
                    "WIDTHxHEIGHT: P renders STEM-000N.png and .exr at this size (the scene as "
                    "edited, from the window's camera, as `nebula render` would), not the "
                    "window's frame; STEM-000N-labels.png stays what the window shows");
    cmd->add_option("--goto", options->goTo,
                    "Fly to this nebula or star (name or catalogue id) at start");
    cmd->add_option("--exit-after", options->exitAfterSeconds,
                    "Quit after this many seconds (benchmarks, tests)");
    cmd->add_option("--target-ms", options->targetMs,
                    "Dynamic resolution: the frame time to hold while moving (resolution and steps "
                    "drop; full quality once still)")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 10000.0));
    cmd->add_flag("--panel", options->panel,
                  "Open with the panel shown (H shows and hides it): exposure, tone curve, "
                  "opacity, labels, the scene clock");
    cmd->add_option("--script", options->script,
                    "Timed input events (keys, clicks, drags, panel values, screenshots, saves): "
                    "one per line, `SECONDS ACTION ARGS`, see docs/viewer.md");
    cmd->add_option("--save-scene", options->saveStem,
                    "Ctrl+S (or the panel's button) writes the scene as it is now to "
                    "STEM-0001.toml, ... (default: beside the scene file, NAME-view-0001.toml)");
    cmd->add_option("--benchmark", options->benchmark,
                    "Fly this per-frame camera file (`nebula flight export`, or --record), hold "
                    "still (1.5 s at least, until a --script is played and its sweeps are in), "
                    "quit, and print the frame times, the panel-change latencies and the time "
                    "to full quality");
    cmd->add_flag("--no-labels", options->noLabels,
                  "Start with the nebula labels hidden (L toggles them)");
    cmd->add_flag("--fixed-quality", options->fixedQuality,
                  "No dynamic resolution: always the scene's quality");
    cmd->add_flag("!--no-vsync", options->vsync, "Do not wait for the display's refresh");
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");
    cmd->callback([options, &exitCode] { exitCode = runView(*options); });
}

}  // namespace nebula
