#include "app/ViewSession.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <osg/GL>
#include <osgGA/EventQueue>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "app/ExitCodes.h"
#include "app/ExrCamera.h"
#include "app/ImageWriter.h"
#include "app/ViewerEdits.h"
#include "app/ViewerPanelSync.h"
#include "data/TemporaryFiles.h"
#include "render/core/HistogramCache.h"
#include "render/core/HistogramOverlay.h"
#include "scene/DynamicQuality.h"
#include "scene/Navigation.h"
#include "scene/SceneLoader.h"
#include "scene/SceneSaving.h"
#include "scene/SceneText.h"
#include "scene/ViewClock.h"

namespace nebula {

namespace {

// The osgGA key of a script's key name (scene/ViewScript.h checked it).
int osgKeyOf(const std::string& name)
{
    using E = osgGA::GUIEventAdapter;
    static const std::map<std::string, int> named = {
        {"space", E::KEY_Space}, {"escape", E::KEY_Escape},       {"return", E::KEY_Return},
        {"tab", E::KEY_Tab},     {"backspace", E::KEY_BackSpace}, {"f11", E::KEY_F11},
        {"up", E::KEY_Up},       {"down", E::KEY_Down},           {"left", E::KEY_Left},
        {"right", E::KEY_Right}, {"page_up", E::KEY_Page_Up},     {"page_down", E::KEY_Page_Down}};
    if (const auto found = named.find(name); found != named.end()) return found->second;
    return (unsigned char)name[0];
}

// The camera of a played-back path at time t: linear between its rows, held after the last.
CameraSample cameraAt(const std::vector<CameraSample>& path, double t)
{
    size_t i = 0;
    while (i + 1 < path.size() && path[i + 1].timeSeconds <= t) ++i;
    if (i + 1 >= path.size() || t <= path[i].timeSeconds) return path[i];
    const CameraSample &a = path[i], &b = path[i + 1];
    const double u = (t - a.timeSeconds) / (b.timeSeconds - a.timeSeconds);
    CameraSample c = a;
    c.timeSeconds = t;
    c.eye = a.eye + u * (b.eye - a.eye);
    c.forward = glm::normalize(a.forward + u * (b.forward - a.forward));
    c.up = glm::normalize(a.up + u * (b.up - a.up));
    c.fovDegrees = a.fovDegrees + u * (b.fovDegrees - a.fovDegrees);
    return c;
}

// Keys held down, by OSG key symbol.
class KeyState {
public:
    void press(int key) { _down.insert(lowerKey(key)); }
    void release(int key) { _down.erase(lowerKey(key)); }
    bool held(int key) const { return _down.count(key) > 0; }
    void clear() { _down.clear(); }

private:
    static int lowerKey(int key) { return key >= 'A' && key <= 'Z' ? key - 'A' + 'a' : key; }
    std::set<int> _down;
};

const char* modeName(NavigationMode mode)
{
    switch (mode) {
        case NavigationMode::Fly:
            return "fly";
        case NavigationMode::Orbit:
            return "orbit";
        case NavigationMode::GoTo:
            return "go-to";
    }
    return "";
}

std::string formatDistance(double pc)
{
    std::ostringstream s;
    s << std::setprecision(3);
    if (pc >= 0.1)
        s << pc << " pc";
    else
        s << pc * 206264.806 << " au";
    return s.str();
}

}  // namespace

void applyViewSize(const std::string& text, RenderSettings& render, const std::string& option)
{
    std::smatch m;
    if (!std::regex_match(text, m, std::regex(R"((\d{1,5})[xX](\d{1,5}))")))
        throw InputError(option + ": expected WIDTHxHEIGHT such as 1280x720, got '" + text + "'");
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
        throw InputError(option + ": width and height must be in 16..8192, got " + text);
    render.width = w;
    render.height = h;
}

std::unique_ptr<ViewedScene> buildViewedScene(const Scene& scene, std::string text,
                                              const ViewOptions& options)
{
    auto viewed = std::make_unique<ViewedScene>();
    viewed->fileScene = scene;
    viewed->text = std::move(text);
    Scene sized = scene;
    if (!options.size.empty()) applyViewSize(options.size, sized.render);
    viewed->renderer = std::make_unique<SceneRenderer>(sized);
    return viewed;
}

std::unique_ptr<ViewedScene> tryViewedScene(const std::string& text, ViewerPanel& panel,
                                            const ViewOptions& options)
{
    // Read again by the loader, which refuses what a hostile file can be (special files, size).
    const SceneLoadResult loaded = loadSceneFile(options.scenePath);
    std::string why;
    if (!loaded.ok()) {
        for (const SceneError& error : loaded.errors) why += error.format() + "\n";
    } else {
        try {
            std::unique_ptr<ViewedScene> next = buildViewedScene(loaded.scene, text, options);
            panel.clearNotice();
            return next;
        } catch (const std::exception& e) {
            why = std::string(e.what()) + "\n";
        }
    }
    std::cerr << "[view] " << options.scenePath << " does not load:\n" << why;
    panel.showNotice(why + "Fix the file and save it (or press F5): it is loaded again.", true);
    return nullptr;
}

namespace {

bool sameCamera(const FrameView& a, const FrameView& b)
{
    return a.pose.eye == b.pose.eye && a.pose.lookAt == b.pose.lookAt && a.pose.up == b.pose.up &&
           a.fovDegrees == b.fovDegrees;
}

}  // namespace

std::unique_ptr<ViewedScene> runViewSession(ViewedScene& shown, ViewWindow& window,
                                            ViewerPanel& panel, Labels& labels,
                                            SceneFileWatch& watch, ViewProgress& progress,
                                            const ViewOptions& options, const ViewInputs& inputs)
{
    const std::vector<ViewScriptEvent>& script = inputs.script;
    const std::vector<CameraSample>& benchmarkPath = inputs.benchmarkPath;
    const Scene& fileScene = shown.fileScene;
    const std::string& sceneText = shown.text;
    SceneRenderer& renderer = *shown.renderer;
    // Interactive: [lod] carries its state from frame to frame, data streams without waiting.
    renderer.setSequenceMode(false);
    renderer.setExactTime(false);
    // What the panel and the script change, live, and what "save scene" writes.
    auto editsOwner = std::make_unique<LiveSceneEdits>(renderer);
    LiveSceneEdits& edits = *editsOwner;
    // A reloaded scene is seen from where the window was, unless its file's camera changed.
    const FrameView start = renderer.camera().at(0);
    const bool keepCamera = progress.fileCamera && sameCamera(*progress.fileCamera, start);
    Navigator nav(start.pose, start.fovDegrees, navigationTargets(renderer.scene()));
    if (keepCamera) nav.place(progress.camera);
    progress.fileCamera = start;
    if (!options.goTo.empty() && !progress.goToDone) {
        const int target = findTarget(nav.targets(), options.goTo);
        if (target < 0) throw InputError("--goto: no nebula or star named '" + options.goTo + "'");
        nav.goTo(size_t(target));
        progress.goToDone = true;
    }

    // Dynamic resolution (scene/DynamicQuality.h): steps through the casters' uniform, the
    // resolution through OffscreenRenderer::setResolutionScale; impostors keep theirs.
    // The full quality: the scene's, or what the panel set since.
    const RenderSettings& full = edits.edited().render;
    DynamicQuality dynamic(options.targetMs, full.steps);
    auto usesHistogram = [&]() {
        return full.histogramNormalization != HistogramNormalization::Off || full.histogramOverlay;
    };
    FrameQuality applied = dynamic.quality();
    double appliedScale = full.resolutionScale;  // what the renderer was made with
    auto applyQuality = [&](const FrameQuality& q) {
        if (q.steps != applied.steps) {
            RayCastQuality cast;
            cast.steps = q.steps;
            cast.jitter = full.jitter;
            cast.jitterSeed = full.jitterSeed;
            for (const NebulaNode& node : renderer.built().nebulae) node.drawable->setQuality(cast);
        }
        // The histogram sampler keeps the size it was made for: with a histogram in use only
        // the steps change (OffscreenRenderer::setResolutionScale).
        const double scale =
            usesHistogram() ? full.resolutionScale : full.resolutionScale * q.resolutionScale;
        if (scale != appliedScale) renderer.renderer().setResolutionScale(appliedScale = scale);
        applied = q;
    };
    // The panel changed the full quality: the dynamic resolution refines to the new one.
    auto qualityChanged = [&]() {
        dynamic = DynamicQuality(options.targetMs, full.steps);
        applied.steps = -1;
        applied.resolutionScale = -1.0;
        applyQuality(options.fixedQuality ? FrameQuality{1.0, full.steps, true}
                                          : dynamic.quality());
    };
    CameraPose lastPose = nav.pose();
    // Time-evolving nebulae play on the scene clock of the frame shown (Space, [ ], B, , .).
    ViewClock clock(renderer.scene().animation.framesPerSecond);
    const bool evolving = !renderer.playback().empty();
    if (evolving && progress.clockFrame > 0)  // a reload keeps the clock's frame
        clock.advance(progress.clockFrame / renderer.scene().animation.framesPerSecond);
    auto clockLine = [&]() {
        std::ostringstream line;
        line << "clock " << std::setprecision(4)
             << renderer.clockTimeOfFrame(clock.frame()).value_or(0.0) << " Myr (frame "
             << clock.frame() << "), x" << clock.rate() << (clock.playing() ? "" : ", paused");
        return line.str();
    };
    using Clock = std::chrono::steady_clock;
    PanelValues panelValues;
    panelValues.nebula.index =
        renderer.scene().nebulae.empty()
            ? -1
            : std::min(progress.selectedNebula, int(renderer.scene().nebulae.size()) - 1);
    fillPanel(panelValues, edits);
    panelValues.evolving = evolving;
    int lastSelected = nav.selected();
    // A still window draws nothing new: frames are drawn while something changes (and two
    // more after), so a background sweep gets the cores and an idle viewer no CPU. Not for
    // what frames themselves advance: [lod] (fades, refreshes, residency), a streamed star
    // octree, auto exposure.
    int redrawFrames = 2;
    const bool frameDriven =
        renderer.impostors() || renderer.built().starOctree || full.autoExposure;
    int lastDrawnClockFrame = -1;
    int& glErrors = progress.glErrors;  // glGetError after each frame (the quit check)
    bool panelChanges = false;          // made since the last save (a reload saves them)
    LdrImage frame;
    auto logPanel = [&](const std::string& what) {
        if (!what.empty() && !options.quiet) std::cerr << "[view] panel:" << what << "\n";
    };
    auto applyPanelChange = [&](const PanelValues& before) {
        const int stepsBefore = full.steps;
        const double scaleBefore = full.resolutionScale;
        const bool histogramBefore = usesHistogram();
        const std::string changed = applyPanel(before, panelValues, edits);
        logPanel(changed);
        redrawFrames = 2;
        // What a reload would lose (labels and play are the window's, not the scene's).
        if (!changed.empty()) panelChanges = true;
        if (full.steps != stepsBefore || full.resolutionScale != scaleBefore ||
            usesHistogram() != histogramBefore)
            qualityChanged();
        labels.shown = panelValues.labels;
        if (panelValues.playing != before.playing) clock.togglePlay();
    };
    // "Save scene" (Ctrl+S, the panel's button, a script's save): STEM-0001.toml, ...
    const std::filesystem::path scenePath(options.scenePath);
    const std::string saveStem =
        !options.saveStem.empty()
            ? options.saveStem
            : (scenePath.parent_path() / (scenePath.stem().string() + "-view")).string();
    int& saves = progress.saves;
    // Returns the file written.
    auto saveScene = [&]() -> std::string {
        edits.finish();  // what is saved is what the window shows when the light is in
        char number[32];
        std::snprintf(number, sizeof number, "-%04d.toml", ++saves);
        const std::string path = saveStem + number;
        std::filesystem::path folder = std::filesystem::path(path).parent_path();
        if (folder.empty()) folder = ".";
        Scene base = edits.original();
        base.render.width = fileScene.render.width;  // --size is written as the file's size
        base.render.height = fileScene.render.height;
        SavedView view{nav.pose(), nav.fovDegrees(), ""};
        if (evolving)
            view.note = "the scene clock's frame " + std::to_string(clock.frame()) +
                        ": render it with --frames " + std::to_string(clock.frame());
        writeTextAtomically(path,
                            savedSceneText(sceneText, base, edits.edited(), view, folder.string()));
        const SceneLoadResult check = loadSceneFile(path);
        if (!check.ok()) {
            std::cerr << "[view] saved " << path << ", but it does not load:\n";
            for (const SceneError& error : check.errors)
                std::cerr << "  " << error.format() << "\n";
        } else if (!options.quiet) {
            std::cerr << "[view] saved the scene to " << path << "\n";
        }
        panelChanges = false;
        return path;
    };
    size_t& nextScriptEvent = progress.nextScriptEvent;
    double& scriptClock = progress.scriptClock;
    bool scriptWaiting = false;
    // Time to full quality after the camera stops (the benchmark's figure).
    Clock::time_point stoppedAt{};
    bool stopped = false;
    std::vector<double>& toFullMs = progress.toFullMs;

    const Clock::time_point t0 = progress.t0;
    Clock::time_point last = Clock::now(), lastTitle = last;
    std::vector<CameraSample>& recorded = progress.recorded;
    std::vector<double>&frameMs = progress.frameMs, &movingMs = progress.movingMs;
    KeyState keys;
    bool dragging = false, typing = false, quit = false, screenshot = false;
    bool reloadAsked = false;                  // F5
    std::optional<std::string> reloadPending;  // the file's new text, loaded next frame
    float lastX = 0, lastY = 0, pressX = 0, pressY = 0;
    std::string typed;
    int& shots = progress.shots;
    double lastFps = 0.0;
    bool& fullScreen = progress.fullScreen;
    int &windowedX = progress.windowedX, &windowedY = progress.windowedY,
        &windowedW = progress.windowedW, &windowedH = progress.windowedH;
    if (windowedW <= 0) windowedW = window.width, windowedH = window.height;
    // [lod] and residency, for the panel's status.
    auto lodLine = [&]() {
        std::ostringstream line;
        if (const ImpostorManager* lod = renderer.impostors()) {
            const ImpostorManager::FrameCounts& c = lod->lastFrame();
            line << "\n"
                 << c.full << " full, " << c.crossFade << " fading, " << c.impostor << " impostors";
        }
        if (const FullResolutionResidency* residency = renderer.residency())
            line << "\nresident " << std::setprecision(3)
                 << residency->stats().residentBytes / 1048576.0 << " MiB, "
                 << residency->stats().loads << " loads";
        return line.str();
    };
    bool fileBroken = false;  // its last edit does not load (the notice says why)
    auto status = [&](double fps) {
        std::ostringstream title;
        title << "nebula view " << options.scenePath << " | " << modeName(nav.mode());
        if (nav.selected() >= 0) title << " " << nav.targets()[size_t(nav.selected())].name;
        title << " | nearest " << formatDistance(nav.surfaceDistance()) << " | "
              << std::setprecision(3) << fps << " fps";
        if (!applied.full)
            title << " | " << applied.resolutionScale << "x, " << applied.steps << " steps";
        if (evolving) title << " | " << clockLine();
        if (edits.busy()) title << " | re-illuminating";
        if (fileBroken) title << " | " << options.scenePath << " does not load";
        if (typing) title << " | go to: " << typed << "_";
        window.window->setWindowName(title.str());
    };

    // A script event due: keys and the mouse into the window's event queue (handled below as
    // the X server's are), the rest at once.
    auto runScriptEvent = [&](const ViewScriptEvent& event) {
        osgGA::EventQueue& queue = *window.window->getEventQueue();
        const std::vector<double>& v = event.numbers;
        switch (event.action) {
            case ViewScriptAction::Key:
                queue.keyPress(osgKeyOf(event.name));
                queue.keyRelease(osgKeyOf(event.name));
                break;
            case ViewScriptAction::KeyDown:
                queue.keyPress(osgKeyOf(event.name));
                break;
            case ViewScriptAction::KeyUp:
                queue.keyRelease(osgKeyOf(event.name));
                break;
            case ViewScriptAction::Click:
                queue.mouseMotion(float(v[0]), float(v[1]));
                queue.mouseButtonPress(float(v[0]), float(v[1]), 1);
                queue.mouseButtonRelease(float(v[0]), float(v[1]), 1);
                break;
            case ViewScriptAction::Drag:
                queue.mouseMotion(float(v[0]), float(v[1]));
                queue.mouseButtonPress(float(v[0]), float(v[1]), 1);
                for (int k = 1; k <= 8; ++k)
                    queue.mouseMotion(float(v[0] + (v[2] - v[0]) * k / 8.0),
                                      float(v[1] + (v[3] - v[1]) * k / 8.0));
                queue.mouseButtonRelease(float(v[2]), float(v[3]), 1);
                break;
            case ViewScriptAction::Set: {
                const PanelValues before = panelValues;
                setPanelValue(panelValues, event, options.script);
                applyPanelChange(before);
                break;
            }
            case ViewScriptAction::Select:
            case ViewScriptAction::GoTo: {
                const int target = findTarget(nav.targets(), event.name);
                if (target < 0 || (event.action == ViewScriptAction::Select &&
                                   !nav.targets()[size_t(target)].nebula))
                    throw InputError(
                        options.script + ":" + std::to_string(event.line) + ": no " +
                        (event.action == ViewScriptAction::Select ? "nebula" : "nebula or star") +
                        " named " + quoteForMessage(event.name));
                if (event.action == ViewScriptAction::GoTo) {
                    nav.goTo(size_t(target));
                } else {
                    panelValues.nebula.index = target;  // nebulae are the first targets
                    fillPanel(panelValues, edits);
                }
                break;
            }
            case ViewScriptAction::Wait:
                scriptWaiting = true;
                break;
            case ViewScriptAction::Screenshot:
                screenshot = true;
                break;
            case ViewScriptAction::Save:
                saveScene();
                break;
            case ViewScriptAction::Quit:
                quit = true;
                break;
        }
    };

    // What the window keeps for the next scene; this one's sweeps finished, its edits gone.
    auto endSession = [&]() {
        edits.finish();
        for (double seconds : edits.uniformLatencies()) progress.uniformMs.push_back(1e3 * seconds);
        for (double seconds : edits.sweepLatencies()) progress.sweepMs.push_back(1e3 * seconds);
        progress.camera = nav.sample(0.0);
        progress.selectedNebula = std::max(0, panelValues.nebula.index);
        progress.clockFrame = clock.frame();
        editsOwner.reset();
    };

    while (!quit) {
        NavigationInput input;
        if (scriptWaiting && !edits.busy()) scriptWaiting = false;
        // One click or drag a frame: the panel reads the button once a frame, and two
        // clicks in one frame's events would merge. A screenshot ends the frame's events too:
        // it is drawn before what comes after it (a quit due in the same frame, when a slow
        // first frame, e.g. on an empty cache, let the script clock run past both, lost it).
        while (!scriptWaiting && nextScriptEvent < script.size() &&
               script[nextScriptEvent].timeSeconds <= scriptClock) {
            const ViewScriptAction action = script[nextScriptEvent].action;
            runScriptEvent(script[nextScriptEvent++]);
            if (action == ViewScriptAction::Click || action == ViewScriptAction::Drag ||
                action == ViewScriptAction::Screenshot)
                break;
        }
        for (const osg::ref_ptr<osgGA::Event>& event : takeWindowEvents(window)) {
            const osgGA::GUIEventAdapter* ea = event->asGUIEventAdapter();
            if (!ea) continue;
            // The panel first: what it takes (a click on it, typing into a field) is not
            // navigation. H shows and hides it (unless a field is being typed in).
            if (panel.handle(*ea, window.height)) continue;
            if (!typing && ea->getEventType() == osgGA::GUIEventAdapter::KEYDOWN &&
                (ea->getKey() == 'h' || ea->getKey() == 'H')) {
                panel.toggle();
                continue;
            }
            using E = osgGA::GUIEventAdapter;
            switch (ea->getEventType()) {
                case E::KEYDOWN: {
                    const int key = ea->getKey();
                    if (typing) {
                        if (key == E::KEY_Escape)
                            typing = false;
                        else if (key == E::KEY_Return || key == E::KEY_KP_Enter) {
                            typing = false;
                            const int target = findTarget(nav.targets(), typed);
                            if (target >= 0) nav.goTo(size_t(target));
                            if (!options.quiet)
                                std::cerr << "[view] go to '" << typed << "': "
                                          << (target >= 0 ? nav.targets()[size_t(target)].name
                                                          : "not found")
                                          << "\n";
                        } else if (key == E::KEY_Tab)
                            typed = completeTargetName(nav.targets(), typed);
                        else if (key == E::KEY_BackSpace) {
                            if (!typed.empty()) typed.pop_back();
                        } else if (key >= 32 && key < 127)
                            typed += char(key);
                        status(lastFps);
                        break;
                    }
                    // Ctrl+S: save the scene (X11 gives Ctrl+S as 19, or as 's' with the mask).
                    if (key == 19 ||
                        ((key == 's' || key == 'S') && (ea->getModKeyMask() & E::MODKEY_CTRL))) {
                        saveScene();
                        break;
                    }
                    keys.press(key);
                    if (key == E::KEY_Escape)
                        quit = true;
                    else if (key == E::KEY_F5)
                        reloadAsked = true;
                    else if (key == 'n' || key == 'N') {
                        const int next = nav.nextNebula();
                        if (next >= 0) nav.goTo(size_t(next));
                        if (next >= 0 && !options.quiet)
                            std::cerr << "[view] go to " << nav.targets()[size_t(next)].name << " ("
                                      << nav.goToDuration() << " s)\n";
                    } else if (key == 'o' || key == 'O') {
                        if (nav.mode() == NavigationMode::Orbit)
                            nav.fly();
                        else {
                            int target = nav.selected();
                            if (target < 0) {  // the nearest nebula
                                double best = 1e300;
                                for (size_t i = 0; i < nav.targets().size(); ++i)
                                    if (nav.targets()[i].nebula) {
                                        const double d =
                                            glm::length(nav.targets()[i].centre - nav.eye());
                                        if (d < best) best = d, target = int(i);
                                    }
                            }
                            if (target >= 0) nav.orbit(size_t(target));
                        }
                    } else if (key == 'g' || key == 'G') {
                        typing = true;
                        typed.clear();
                        keys.clear();
                    } else if (evolving && (key == ' ' || key == '[' || key == ']' || key == 'b' ||
                                            key == 'B' || key == ',' || key == '.')) {
                        if (key == ' ') clock.togglePlay();
                        if (key == ']') clock.faster();
                        if (key == '[') clock.slower();
                        if (key == 'b' || key == 'B') clock.reverse();
                        if (key == ',') clock.step(-1);
                        if (key == '.') clock.step(+1);
                        if (!options.quiet) std::cerr << "[view] " << clockLine() << "\n";
                        status(lastFps);
                    } else if (key == 'p' || key == 'P')
                        screenshot = true;
                    else if (key == 'l' || key == 'L')
                        labels.shown = !labels.shown;
                    else if (key == E::KEY_F11) {
                        // Full screen: the whole screen without decoration, and back.
                        unsigned int sw = 0, sh = 0;
                        if (osg::GraphicsContext::WindowingSystemInterface* wsi =
                                osg::GraphicsContext::getWindowingSystemInterface())
                            wsi->getScreenResolution(*window.context->getTraits(), sw, sh);
                        fullScreen = !fullScreen && sw > 0 && sh > 0;
                        if (fullScreen) {
                            int x = 0, y = 0, w = 0, h = 0;
                            window.window->getWindowRectangle(x, y, w, h);
                            windowedX = x, windowedY = y, windowedW = w, windowedH = h;
                            window.window->setWindowDecoration(false);
                            window.window->setWindowRectangle(0, 0, int(sw), int(sh));
                        } else {
                            window.window->setWindowDecoration(true);
                            window.window->setWindowRectangle(windowedX, windowedY, windowedW,
                                                              windowedH);
                        }
                    }
                    break;
                }
                case E::KEYUP:
                    keys.release(ea->getKey());
                    break;
                case E::PUSH:
                    if (ea->getButton() == E::LEFT_MOUSE_BUTTON) {
                        dragging = true;
                        lastX = pressX = ea->getX();
                        lastY = pressY = pointerYUp(*ea, window.height);
                    }
                    break;
                case E::RELEASE:
                    if (ea->getButton() == E::LEFT_MOUSE_BUTTON) {
                        dragging = false;
                        // A click (not a drag): go to what is under the pointer. OSG's y is up;
                        // the frame is fitted into the window as present() draws it.
                        if (std::hypot(ea->getX() - pressX,
                                       pointerYUp(*ea, window.height) - pressY) < 3.0f) {
                            const double w = renderer.scene().render.width,
                                         h = renderer.scene().render.height;
                            const double scale = std::min(window.width / w, window.height / h);
                            const double x0 = 0.5 * (window.width - w * scale),
                                         y0 = 0.5 * (window.height - h * scale);
                            const double ndcX = 2.0 * (ea->getX() - x0) / (w * scale) - 1.0;
                            const double ndcY =
                                2.0 * (pointerYUp(*ea, window.height) - y0) / (h * scale) - 1.0;
                            // On the histogram overlay: pick K_min or K_max (the nearer
                            // marker moves where it was clicked; thesis 3.4.3).
                            const PixelRect graph = histogramOverlayRect(int(w), int(h));
                            const int px = int(std::floor(0.5 * (ndcX + 1.0) * w)),
                                      py = int(std::floor(0.5 * (1.0 - ndcY) * h));
                            const HistogramCache& histogram = renderer.renderer().histogramCache();
                            if (full.histogramOverlay && histogram.hasRange() &&
                                graph.contains(px, py)) {
                                const double across = (px + 0.5 - graph.x) / graph.width;
                                const OverlayGraph markers =
                                    histogramOverlayGraph(histogram.histogram(), histogram.range());
                                const PanelValues before = panelValues;
                                const double percent =
                                    percentileAtOverlay(histogram.histogram(), across);
                                if (std::abs(across - markers.markerMin) <
                                    std::abs(across - markers.markerMax))
                                    panelValues.lowPercentile =
                                        std::min(percent, panelValues.highPercentile - 0.01);
                                else
                                    panelValues.highPercentile =
                                        std::max(percent, panelValues.lowPercentile + 0.01);
                                panelValues.lowPercentile =
                                    std::max(0.0, panelValues.lowPercentile);
                                panelValues.highPercentile =
                                    std::min(100.0, panelValues.highPercentile);
                                applyPanelChange(before);
                                break;
                            }
                            const int target = pickTarget(nav.targets(), nav.pose(),
                                                          nav.fovDegrees(), w / h, ndcX, ndcY);
                            if (target >= 0) nav.goTo(size_t(target));
                            if (!options.quiet)
                                std::cerr
                                    << "[view] clicked (" << ndcX << ", " << ndcY << "): "
                                    << (target >= 0 ? "go to " + nav.targets()[size_t(target)].name
                                                    : "nothing")
                                    << "\n";
                        }
                    }
                    break;
                case E::DRAG:
                    if (dragging) {
                        // One pixel of motion turns the view by one pixel's angle. OSG's y is
                        // up.
                        const double degreesPerPixel = nav.fovDegrees() / window.height;
                        input.yawDegrees += (ea->getX() - lastX) * degreesPerPixel;
                        input.pitchDegrees +=
                            (pointerYUp(*ea, window.height) - lastY) * degreesPerPixel;
                        lastX = ea->getX();
                        lastY = pointerYUp(*ea, window.height);
                    }
                    break;
                case E::RESIZE:
                    window.width = std::max(1, ea->getWindowWidth());
                    window.height = std::max(1, ea->getWindowHeight());
                    break;
                case E::CLOSE_WINDOW:
                case E::QUIT_APPLICATION:
                    quit = true;
                    break;
                default:
                    break;
            }
        }
        if (quit) break;
        // The scene file edited elsewhere (or F5): loaded and built the frame after the
        // notice says so, while this scene stays shown; kept unless it loads and builds.
        if (reloadPending) {
            std::unique_ptr<ViewedScene> next = tryViewedScene(*reloadPending, panel, options);
            reloadPending.reset();
            if (next) {
                std::string kept;
                if (panelChanges) kept = saveScene();
                endSession();
                ++progress.reloads;
                const std::string note =
                    "reloaded " + options.scenePath +
                    (kept.empty() ? ""
                                  : "; the panel's changes to the scene before it are in " + kept);
                if (!options.quiet) std::cerr << "[view] " << note << "\n";
                panel.showNotice(note, false, 4.0);
                return next;
            }
            fileBroken = true;
            redrawFrames = std::max(redrawFrames, 2);
        } else if (std::optional<std::string> text =
                       reloadAsked ? std::optional<std::string>(watch.take()) : watch.poll()) {
            reloadPending = std::move(text);
            panel.showNotice("loading " + options.scenePath + " ...", false);
        }
        reloadAsked = false;
        using E = osgGA::GUIEventAdapter;
        auto axis = [&](int plus1, int plus2, int minus1, int minus2) {
            return double(keys.held(plus1) || keys.held(plus2)) -
                   double(keys.held(minus1) || keys.held(minus2));
        };
        input.forward = axis('w', E::KEY_Up, 's', E::KEY_Down);
        input.right = axis('d', E::KEY_Right, 'a', E::KEY_Left);
        input.up = axis('r', E::KEY_Page_Up, 'f', E::KEY_Page_Down);
        input.roll = axis('e', 'e', 'q', 'q');

        const Clock::time_point now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        nav.update(dt, input);
        clock.advance(dt);
        const double t = std::chrono::duration<double>(now - t0).count();
        if (!scriptWaiting) scriptClock += dt;
        if (!benchmarkPath.empty()) {
            // The benchmark's path, then still (the refinement) for at least a second and a
            // half and until the script is played and its sweeps are in, then quit.
            nav.place(cameraAt(benchmarkPath, t));
            if (t > benchmarkPath.back().timeSeconds + 1.5 && nextScriptEvent == script.size() &&
                !scriptWaiting && !edits.busy())
                quit = true;
        }

        const CameraPose pose = nav.pose();
        const bool moving = pose.eye != lastPose.eye ||
                            pose.lookAt - pose.eye != lastPose.lookAt - lastPose.eye ||
                            pose.up != lastPose.up;
        lastPose = pose;
        const FrameQuality qualityBefore = applied;
        if (!options.fixedQuality) {
            FrameQuality q = dynamic.update(frameMs.empty() ? 0.0 : frameMs.back(), moving, t);
            if (screenshot) q = FrameQuality{1.0, full.steps, true};  // screenshots at full quality
            applyQuality(q);
        }

        if (screenshot) edits.finish();  // a screenshot shows the new light, whole
        if (edits.poll()) redrawFrames = 2;
        if (moving || screenshot || frameDriven || applied.steps != qualityBefore.steps ||
            applied.resolutionScale != qualityBefore.resolutionScale ||
            (evolving && clock.frame() != lastDrawnClockFrame))
            redrawFrames = std::max(redrawFrames, 2);
        const bool draw = redrawFrames > 0;
        // The panel edits the nebula last gone to or clicked (it may pick another itself).
        if (nav.selected() != lastSelected) {
            lastSelected = nav.selected();
            if (lastSelected >= 0 && size_t(lastSelected) < renderer.scene().nebulae.size())
                panelValues.nebula.index = lastSelected;
        }
        fillPanel(panelValues, edits);

        const Clock::time_point drawStart = Clock::now();
        if (draw) {
            --redrawFrames;
            // A screenshot is the frame `nebula render` writes: time steps and [lod]'s full
            // resolution waited for, not streamed in later.
            if (screenshot) renderer.setExactTime(true);
            renderer.renderFrame(clock.frame(), nav.pose());
            if (screenshot) renderer.setExactTime(false);
            frame = renderer.renderer().readLdr();
            lastDrawnClockFrame = clock.frame();
        }
        LdrImage shownImage, shownWithLabels;
        panelValues.labels = labels.shown;
        panelValues.playing = clock.playing();
        const PanelValues before = panelValues;
        std::ostringstream panelStatus;
        panelStatus << modeName(nav.mode());
        if (nav.selected() >= 0) panelStatus << " " << nav.targets()[size_t(nav.selected())].name;
        panelStatus << "\nnearest surface " << formatDistance(nav.surfaceDistance()) << "\n"
                    << std::setprecision(3) << lastFps << " fps";
        if (!frameMs.empty()) panelStatus << ", " << frameMs.back() << " ms a frame";
        if (evolving) panelStatus << "\n" << clockLine();
        panelStatus << lodLine();
        if (edits.busy()) panelStatus << "\nre-illuminating...";
        bool panelChanged = false;
        present(frame, window, screenshot ? &shownImage : nullptr,
                screenshot ? &shownWithLabels : nullptr, labels, &nav, [&] {
                    panelChanged =
                        panel.draw(panelValues, panelStatus.str(), window.width, window.height, dt);
                });
        if (panelChanged) {
            // Applied to the next frame, as the scene file's values would be.
            applyPanelChange(before);
            if (panelValues.saveRequested) saveScene();
        }
        if (screenshot) {
            screenshot = false;
            char name[32];
            std::snprintf(name, sizeof name, "-%04d", ++shots);
            const std::string stem = options.screenshotStem + name;
            HdrImage hdr = renderer.renderer().readHdr();
            double aspect = double(full.width) / full.height;
            if (!options.screenshotSize.empty()) {
                // Another size: the scene as edited, built at that size and drawn from the
                // window's camera as `nebula render` draws it (a few seconds: its own set-up).
                Scene sized = edits.edited();
                applyViewSize(options.screenshotSize, sized.render, "--screenshot-size");
                SceneRenderer other(sized);
                other.setExactTime(true);
                other.renderFrame(clock.frame(), nav.pose());
                shownImage = other.renderer().readLdr();
                hdr = other.renderer().readHdr();
                aspect = double(sized.render.width) / sized.render.height;
            }
            writePng(stem + ".png", shownImage, false);
            writePng(stem + "-labels.png", shownWithLabels, false);
            // The HDR frame too, with its camera, as `nebula render` writes an EXR.
            ExrFrameInfo info;
            info.worldToCamera = exrWorldToCamera(nav.pose());
            if (renderer.scene().camera.projection == "perspective")
                info.worldToNdc = exrWorldToNdc(nav.pose(), nav.fovDegrees(), aspect, 0.0);
            info.projection = renderer.scene().camera.projection;
            info.frame = clock.frame();
            info.timeSeconds = t;
            info.framesPerSecond = renderer.scene().animation.framesPerSecond;
            info.clockMyr = renderer.clockTimeOfFrame(clock.frame());
            info.exposureStops = full.exposure;
            info.scene = options.scenePath;
            info.command = "nebula view " + options.scenePath;
            writeExr(stem + ".exr", hdr, &info);
            writeTextAtomically(
                stem + ".csv", cameraPathText({nav.sample(0.0)}, "the camera of " + stem + ".png"));
            if (!options.quiet) std::cerr << "[view] wrote " << stem << ".png\n";
        }
        window.window->swapBuffers();
        for (int k = 0; k < 16 && glGetError() != GL_NO_ERROR; ++k) ++glErrors;
        edits.frameDrawn();
        if (moving) {
            stopped = false;
        } else if (!stopped && !movingMs.empty() && !applied.full) {
            stopped = true;  // the first still frame after moving
            stoppedAt = drawStart;
        }
        if (stopped && applied.full) {
            toFullMs.push_back(1e3 *
                               std::chrono::duration<double>(Clock::now() - stoppedAt).count());
            stopped = false;
        }
        if (!draw) {
            std::this_thread::sleep_for(std::chrono::milliseconds(15));
        } else {
            frameMs.push_back(1e3 *
                              std::chrono::duration<double>(Clock::now() - drawStart).count());
            if (moving) movingMs.push_back(frameMs.back());
        }
        if (!options.record.empty() && (recorded.empty() || t > recorded.back().timeSeconds))
            recorded.push_back(nav.sample(t));
        if (now - lastTitle > std::chrono::milliseconds(500)) {
            status(lastFps = 1e3 / std::max(1e-3, frameMs.back()));
            lastTitle = now;
        }
        if (options.exitAfterSeconds > 0.0 && t >= options.exitAfterSeconds) quit = true;
    }
    endSession();
    return nullptr;
}

}  // namespace nebula
