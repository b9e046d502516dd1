// `nebula view SCENE`: the scene in an X11 window (osgViewer's GraphicsWindowX11, GLX), on the
// same SceneRenderer as `nebula render`: the window's GL context is made current and the
// SceneRenderer's OffscreenRenderer draws into its FBO textures in it exactly as it does in the
// EGL context of `render` (scene graph, impostors, residency, stars, Milky Way, post pass); the
// tone-mapped frame is then copied into the window. So the window shows, pixel for pixel, what
// `render` writes for the same camera (tests/viewer checks it under Xvfb).
//
// Navigation is scene/Navigation.h (pure math; go-to is a FlightPath FlyTo, i.e. ZoomPanPath).
// Keys: W/S A/D R/F and the arrows fly (or, orbiting, zoom, turn and rise), Q/E roll, left-drag
// looks (orbiting: turns about the centre), N flies to the next nebula, O orbits the selected or
// nearest nebula (again: back to flying), a click flies to what is under the pointer, G types a
// name (Tab completes, Return flies there, Escape cancels), L toggles the labels, F11 full screen,
// P writes a screenshot of the window (the frame, before the labels are drawn over it), Escape
// quits.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <osg/GL>
#include <osg/GLExtensions>
#include <osg/GraphicsContext>
#include <osgGA/EventQueue>
#include <osgGA/GUIEventAdapter>
#include <osgViewer/GraphicsWindow>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "app/ViewerPanel.h"
#include "data/TemporaryFiles.h"
#include "physics/tone_mapping.h"
#include "render/core/SceneRenderer.h"
#include "scene/CameraPathFile.h"
#include "scene/DynamicQuality.h"
#include "scene/Navigation.h"
#include "scene/SceneLoader.h"
#include "scene/SceneSchema.h"
#include "scene/ViewClock.h"

// Last: Xlib's macros (Success, None, Status, ...) would break the headers above.
#include <GL/glx.h>

#include <osgViewer/api/X11/GraphicsWindowX11>

namespace nebula {

namespace {

struct ViewOptions {
    std::string scenePath;
    std::string size;                     // "WxH", empty: the scene's
    std::string record;                   // per-frame camera CSV written at exit
    std::string screenshotStem = "view";  // P writes STEM-0001.png (+ STEM-0001.csv, its camera)
    double exitAfterSeconds = 0.0;        // > 0: quit after that long (benchmarks, tests)
    std::string goTo;                     // fly to this target at start
    double targetMs = 80.0;               // dynamic resolution: the frame time held while moving
    bool fixedQuality = false;            // no dynamic resolution
    bool noLabels = false;
    bool vsync = true;
    bool quiet = false;
    bool panel = false;  // --panel: open with the panel shown
};

void applySize(const std::string& text, RenderSettings& render)
{
    std::smatch m;
    if (!std::regex_match(text, m, std::regex(R"((\d{1,5})[xX](\d{1,5}))")))
        throw InputError("--size: expected WIDTHxHEIGHT such as 1280x720, got '" + text + "'");
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
        throw InputError("--size: width and height must be in 16..8192, got " + text);
    render.width = w;
    render.height = h;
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

// The window: osgViewer's X11 GraphicsWindow, its GL context current on this thread for good.
struct Window {
    osg::ref_ptr<osg::GraphicsContext> context;
    osgViewer::GraphicsWindow* window = nullptr;
    int width = 0, height = 0;
};

Window openWindow(int width, int height, const std::string& title, bool vsync, std::string& error)
{
    Window w;
    osg::ref_ptr<osg::GraphicsContext::Traits> traits = new osg::GraphicsContext::Traits;
    traits->readDISPLAY();
    traits->setUndefinedScreenDetailsToDefaultScreen();
    traits->x = 40;
    traits->y = 40;
    traits->width = width;
    traits->height = height;
    traits->windowDecoration = true;
    traits->doubleBuffer = true;
    traits->supportsResize = true;
    traits->windowName = title;
    traits->vsync = vsync;
    traits->alpha = 0;  // a 24-bit Xvfb screen has no alpha visual
    traits->depth = 0;  // the scene draws into its own FBO; the window only shows the result
    w.context = osg::GraphicsContext::createGraphicsContext(traits.get());
    w.window = dynamic_cast<osgViewer::GraphicsWindow*>(w.context.get());
    if (!w.context || !w.window || !w.context->realize() || !w.context->makeCurrent()) {
        error = "cannot open a " + std::to_string(width) + "x" + std::to_string(height) +
                " GLX window on display '" + traits->displayName() +
                "' (no GLX visual with double buffering?)";
        w.context = nullptr;
        w.window = nullptr;
        return w;
    }
    w.width = width;
    w.height = height;
    return w;
}

// The window's back buffer as it is now (what the next swap shows), top row first.
LdrImage readWindow(const Window& window)
{
    LdrImage image;
    image.width = window.width;
    image.height = window.height;
    std::vector<uint8_t> bottomUp(size_t(image.width) * image.height * 4);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    image.rgba.resize(bottomUp.size());
    const size_t row = size_t(image.width) * 4;
    for (int y = 0; y < image.height; ++y)
        std::copy_n(bottomUp.begin() + size_t(image.height - 1 - y) * row, row,
                    image.rgba.begin() + size_t(y) * row);
    for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
}

// Copies the frame (top row first) into the window's back buffer, scaled to fit, behind OSG's
// back: everything touched is restored, so the SceneRenderer's osg::State stays true.
// Nebula names at their screen positions (X11's "fixed" font through glXUseXFont), drawn over
// the frame after any screenshot is taken. A label fades in as the nebula grows from 0.3 to 1
// degree of angular radius and out as it fills the view (30 to 60 degrees).
struct Labels {
    GLuint lists = 0;  // display lists of characters 0..127; 0: no font
    bool shown = true;
};

Labels makeLabels(const Window& window)
{
    Labels labels;
    auto* x11 = dynamic_cast<osgViewer::GraphicsWindowX11*>(window.window);
    if (!x11 || !x11->getDisplay()) return labels;
    XFontStruct* font = XLoadQueryFont(x11->getDisplay(), "fixed");
    if (!font) return labels;
    labels.lists = glGenLists(128);
    glXUseXFont(font->fid, 0, 128, labels.lists);
    XFreeFont(x11->getDisplay(), font);
    return labels;
}

double labelAlpha(double radiusPc, double distancePc)
{
    const double a = glm::degrees(std::atan2(radiusPc, distancePc));
    auto ramp = [](double x, double x0, double x1) {
        return std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
    };
    return ramp(a, 0.3, 1.0) * (1.0 - ramp(a, 30.0, 60.0));
}

void drawLabels(const Labels& labels, const Navigator& nav, double aspect, double x0, double y0,
                double w, double h, const Window& window)
{
    if (!labels.lists || !labels.shown) return;
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glListBase(labels.lists);
    for (const NavigationTarget& t : nav.targets()) {
        if (!t.nebula) continue;
        const double alpha = labelAlpha(t.radiusPc, glm::length(t.centre - nav.eye()));
        const std::optional<glm::dvec2> at =
            projectToView(t.centre, nav.pose(), nav.fovDegrees(), aspect);
        if (alpha <= 0.0 || !at || std::abs(at->x) > 1.0 || std::abs(at->y) > 1.0) continue;
        const double px = x0 + 0.5 * (at->x + 1.0) * w, py = y0 + 0.5 * (at->y + 1.0) * h;
        glColor4f(0.85f, 0.92f, 1.0f, float(alpha));
        glRasterPos2d(2.0 * (px + 4.0) / window.width - 1.0,
                      2.0 * (py + 4.0) / window.height - 1.0);
        std::string text;
        for (char c : t.name) text += (c > 0 && c < 127) ? c : '?';
        glCallLists(GLsizei(text.size()), GL_UNSIGNED_BYTE, text.data());
    }
}

// With `capture`, also reads the window back into it (a screenshot of what the swap shows), and
// with `captureWithLabels` once more after the labels are drawn.
void present(const LdrImage& frame, const Window& window, osg::State& sceneState, LdrImage* capture,
             LdrImage* captureWithLabels, const Labels& labels, const Navigator& nav,
             const std::function<void()>& drawPanel)
{
    osg::GLExtensions* gl = osg::GLExtensions::Get(sceneState.getContextID(), true);
    std::vector<uint8_t> bottomUp(frame.rgba.size());
    const size_t row = size_t(frame.width) * 4;
    for (int y = 0; y < frame.height; ++y)
        std::copy_n(frame.rgba.begin() + size_t(frame.height - 1 - y) * row, row,
                    bottomUp.begin() + size_t(y) * row);
    // What OSG believes is bound, put back afterwards: it does not re-check what it applied.
    GLint drawFbo = 0, readFbo = 0, program = 0, activeTexture = 0, unpackBuffer = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFbo);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &readFbo);
    glGetIntegerv(GL_CURRENT_PROGRAM, &program);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &activeTexture);
    glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpackBuffer);
    gl->glBindFramebuffer(GL_FRAMEBUFFER_EXT, 0);
    gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER_ARB, 0);
    gl->glUseProgram(0);
    gl->glActiveTexture(GL_TEXTURE0);
    glPushAttrib(GL_ALL_ATTRIB_BITS);
    glPushClientAttrib(GL_CLIENT_PIXEL_STORE_BIT);
    for (GLenum cap :
         {GL_TEXTURE_1D, GL_TEXTURE_2D, GL_TEXTURE_3D, GL_DEPTH_TEST, GL_BLEND, GL_SCISSOR_TEST,
          GL_STENCIL_TEST, GL_ALPHA_TEST, GL_LIGHTING, GL_FOG, GL_CULL_FACE, GL_FRAMEBUFFER_SRGB})
        glDisable(cap);
    glDrawBuffer(GL_BACK);
    glViewport(0, 0, window.width, window.height);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glPushMatrix();
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    glLoadIdentity();
    // Fit, keeping the aspect ratio, centred (exactly 1:1 at the scene's size).
    const double scale =
        std::min(double(window.width) / frame.width, double(window.height) / frame.height);
    const double w = frame.width * scale, h = frame.height * scale;
    const double x0 = 0.5 * (window.width - w), y0 = 0.5 * (window.height - h);
    glRasterPos2d(2.0 * x0 / window.width - 1.0, 2.0 * y0 / window.height - 1.0);
    glPixelZoom(float(scale), float(scale));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glDrawPixels(frame.width, frame.height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    glPixelZoom(1.0f, 1.0f);
    if (capture) *capture = readWindow(window);
    drawLabels(labels, nav, double(frame.width) / frame.height, x0, y0, w, h, window);
    // The panel's client-side vertex arrays need no buffer object or vertex array bound.
    GLint arrayBuffer = 0, elementBuffer = 0, vertexArray = 0;
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &arrayBuffer);
    glGetIntegerv(GL_ELEMENT_ARRAY_BUFFER_BINDING, &elementBuffer);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vertexArray);
    gl->glBindVertexArray(0);
    gl->glBindBuffer(GL_ARRAY_BUFFER_ARB, 0);
    gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER_ARB, 0);
    glPushClientAttrib(GL_CLIENT_VERTEX_ARRAY_BIT);
    drawPanel();
    glPopClientAttrib();
    if (captureWithLabels) *captureWithLabels = readWindow(window);  // what the window shows
    gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER_ARB, GLuint(elementBuffer));
    gl->glBindBuffer(GL_ARRAY_BUFFER_ARB, GLuint(arrayBuffer));
    gl->glBindVertexArray(GLuint(vertexArray));
    glMatrixMode(GL_PROJECTION);
    glPopMatrix();
    glMatrixMode(GL_MODELVIEW);
    glPopMatrix();
    glPopClientAttrib();
    glPopAttrib();
    gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER_EXT, GLuint(drawFbo));
    gl->glBindFramebuffer(GL_READ_FRAMEBUFFER_EXT, GLuint(readFbo));
    gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER_ARB, GLuint(unpackBuffer));
    gl->glUseProgram(GLuint(program));
    gl->glActiveTexture(GLenum(activeTexture));
}

// The pointer's y in window pixels from the bottom, as the frame's NDC count it: X11's event
// queue counts y down from the top (Y_INCREASING_DOWNWARDS), which the code below must not
// take for up.
float pointerYUp(const osgGA::GUIEventAdapter& ea, int windowHeight)
{
    const float y = ea.getY() - ea.getYmin();
    return ea.getMouseYOrientation() == osgGA::GUIEventAdapter::Y_INCREASING_UPWARDS
               ? y
               : float(windowHeight) - y;
}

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

int runView(const ViewOptions& options)
{
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) {
        std::cerr << "nebula view: no X display (DISPLAY is not set): use `nebula render`, or run "
                     "under xvfb-run\n";
        return kExitBadInput;
    }
    SceneLoadResult loaded = loadSceneFile(options.scenePath);
    if (!loaded.ok()) {
        for (const SceneError& error : loaded.errors) std::cerr << error.format() << "\n";
        return kExitBadInput;
    }
    Scene& scene = loaded.scene;
    try {
        if (!options.size.empty()) applySize(options.size, scene.render);
        if (!options.record.empty()) {
            const std::filesystem::path parent =
                std::filesystem::path(options.record).parent_path();
            if (!parent.empty() && !std::filesystem::is_directory(parent))
                throw InputError("--record: folder " + parent.string() + " does not exist");
        }
        std::string error;
        Window window = openWindow(scene.render.width, scene.render.height,
                                   "nebula view " + options.scenePath, options.vsync, error);
        if (!window.window) {
            std::cerr << "nebula view: " << error << "\n";
            return kExitBadInput;
        }
        if (!options.quiet)
            std::cerr << "[view] OpenGL: " << (const char*)glGetString(GL_RENDERER) << ", window "
                      << window.width << "x" << window.height << "\n";

        SceneRenderer renderer(scene);
        // Interactive: [lod] carries its state from frame to frame, data streams without waiting.
        renderer.setSequenceMode(false);
        renderer.setExactTime(false);
        const FrameView start = renderer.camera().at(0);
        Navigator nav(start.pose, start.fovDegrees, navigationTargets(renderer.scene()));
        if (!options.goTo.empty()) {
            const int target = findTarget(nav.targets(), options.goTo);
            if (target < 0)
                throw InputError("--goto: no nebula or star named '" + options.goTo + "'");
            nav.goTo(size_t(target));
        }
        osg::State& sceneState =
            *renderer.renderer().viewer()->getCamera()->getGraphicsContext()->getState();

        // Dynamic resolution (scene/DynamicQuality.h): steps through the casters' uniform, the
        // resolution through OffscreenRenderer::setResolutionScale; impostors keep theirs.
        const RenderSettings& full = renderer.scene().render;
        DynamicQuality dynamic(options.targetMs, full.steps);
        const bool usesHistogram =
            full.histogramNormalization != HistogramNormalization::Off || full.histogramOverlay;
        FrameQuality applied = dynamic.quality();
        auto applyQuality = [&](const FrameQuality& q) {
            if (q.steps != applied.steps) {
                RayCastQuality cast;
                cast.steps = q.steps;
                cast.jitter = full.jitter;
                cast.jitterSeed = full.jitterSeed;
                for (const NebulaNode& node : renderer.built().nebulae)
                    node.drawable->setQuality(cast);
            }
            // The histogram sampler keeps the size it was made for: with a histogram in use only
            // the steps change (OffscreenRenderer::setResolutionScale).
            if (q.resolutionScale != applied.resolutionScale && !usesHistogram)
                renderer.renderer().setResolutionScale(full.resolutionScale * q.resolutionScale);
            applied = q;
        };
        CameraPose lastPose = nav.pose();
        // Time-evolving nebulae play on the scene clock of the frame shown (Space, [ ], B, , .).
        ViewClock clock(renderer.scene().animation.framesPerSecond);
        const bool evolving = !renderer.playback().empty();
        auto clockLine = [&]() {
            std::ostringstream line;
            line << "clock " << std::setprecision(4)
                 << renderer.clockTimeOfFrame(clock.frame()).value_or(0.0) << " Myr (frame "
                 << clock.frame() << "), x" << clock.rate() << (clock.playing() ? "" : ", paused");
            return line.str();
        };
        Labels labels = makeLabels(window);
        labels.shown = !options.noLabels;
        ViewerPanel panel;
        PanelValues panelValues;
        panelValues.exposureStops = float(renderer.scene().render.exposure);
        for (size_t i = 0; i < toneMapChoices().size(); ++i) {
            ToneMap op = ToneMap::Aces;
            if (parseToneMap(toneMapChoices()[i], op) && op == renderer.scene().render.toneMap)
                panelValues.toneMap = int(i);
        }
        panelValues.opacity = float(renderer.scene().render.opacity);
        panelValues.evolving = evolving;
        if (options.panel) panel.toggle();

        using Clock = std::chrono::steady_clock;
        const Clock::time_point t0 = Clock::now();
        Clock::time_point last = t0, lastTitle = t0;
        std::vector<CameraSample> recorded;
        std::vector<double> frameMs, movingMs;
        KeyState keys;
        bool dragging = false, typing = false, quit = false, screenshot = false;
        float lastX = 0, lastY = 0, pressX = 0, pressY = 0;
        std::string typed;
        int shots = 0;
        double lastFps = 0.0;
        bool fullScreen = false;
        int windowedX = 40, windowedY = 40, windowedW = window.width, windowedH = window.height;
        auto status = [&](double fps) {
            std::ostringstream title;
            title << "nebula view " << options.scenePath << " | " << modeName(nav.mode());
            if (nav.selected() >= 0) title << " " << nav.targets()[size_t(nav.selected())].name;
            title << " | nearest " << formatDistance(nav.surfaceDistance()) << " | "
                  << std::setprecision(3) << fps << " fps";
            if (!applied.full)
                title << " | " << applied.resolutionScale << "x, " << applied.steps << " steps";
            if (evolving) title << " | " << clockLine();
            if (typing) title << " | go to: " << typed << "_";
            window.window->setWindowName(title.str());
        };

        while (!quit) {
            NavigationInput input;
            window.window->checkEvents();
            osgGA::EventQueue::Events events;
            window.window->getEventQueue()->takeEvents(events);
            for (const osg::ref_ptr<osgGA::Event>& event : events) {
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
                        keys.press(key);
                        if (key == E::KEY_Escape)
                            quit = true;
                        else if (key == 'n' || key == 'N') {
                            const int next = nav.nextNebula();
                            if (next >= 0) nav.goTo(size_t(next));
                            if (next >= 0 && !options.quiet)
                                std::cerr << "[view] go to " << nav.targets()[size_t(next)].name
                                          << " (" << nav.goToDuration() << " s)\n";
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
                        } else if (evolving &&
                                   (key == ' ' || key == '[' || key == ']' || key == 'b' ||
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
                                const int target = pickTarget(nav.targets(), nav.pose(),
                                                              nav.fovDegrees(), w / h, ndcX, ndcY);
                                if (target >= 0) nav.goTo(size_t(target));
                                if (!options.quiet)
                                    std::cerr
                                        << "[view] clicked (" << ndcX << ", " << ndcY << "): "
                                        << (target >= 0
                                                ? "go to " + nav.targets()[size_t(target)].name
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

            const CameraPose pose = nav.pose();
            const bool moving = pose.eye != lastPose.eye ||
                                pose.lookAt - pose.eye != lastPose.lookAt - lastPose.eye ||
                                pose.up != lastPose.up;
            lastPose = pose;
            if (!options.fixedQuality) {
                FrameQuality q = dynamic.update(frameMs.empty() ? 0.0 : frameMs.back(), moving, t);
                if (screenshot)
                    q = FrameQuality{1.0, full.steps, true};  // screenshots at full quality
                applyQuality(q);
            }

            const Clock::time_point drawStart = Clock::now();
            renderer.renderFrame(clock.frame(), nav.pose());
            const LdrImage frame = renderer.renderer().readLdr();
            LdrImage shown, shownWithLabels;
            panelValues.labels = labels.shown;
            panelValues.playing = clock.playing();
            const PanelValues before = panelValues;
            std::ostringstream panelStatus;
            panelStatus << modeName(nav.mode());
            if (nav.selected() >= 0)
                panelStatus << " " << nav.targets()[size_t(nav.selected())].name;
            panelStatus << "\nnearest surface " << formatDistance(nav.surfaceDistance()) << "\n"
                        << std::setprecision(3) << lastFps << " fps";
            if (evolving) panelStatus << "\n" << clockLine();
            bool panelChanged = false;
            present(frame, window, sceneState, screenshot ? &shown : nullptr,
                    screenshot ? &shownWithLabels : nullptr, labels, nav, [&] {
                        panelChanged = panel.draw(panelValues, panelStatus.str(), window.width,
                                                  window.height, dt);
                    });
            if (panelChanged) {
                // Applied to the next frame, as the scene file's values would be.
                if (panelValues.exposureStops != before.exposureStops)
                    renderer.setExposure(panelValues.exposureStops);
                if (panelValues.toneMap != before.toneMap) {
                    ToneMap op = renderer.scene().render.toneMap;
                    parseToneMap(toneMapChoices()[size_t(panelValues.toneMap)], op);
                    renderer.setToneMap(op);
                }
                if (panelValues.opacity != before.opacity) renderer.setOpacity(panelValues.opacity);
                labels.shown = panelValues.labels;
                if (panelValues.playing != before.playing) clock.togglePlay();
                if (!options.quiet)
                    std::cerr << "[view] panel: exposure " << panelValues.exposureStops
                              << " stops, tone curve "
                              << toneMapChoices()[size_t(panelValues.toneMap)] << ", opacity "
                              << panelValues.opacity << "\n";
            }
            if (screenshot) {
                screenshot = false;
                char name[32];
                std::snprintf(name, sizeof name, "-%04d", ++shots);
                const std::string stem = options.screenshotStem + name;
                writePng(stem + ".png", shown, false);
                writePng(stem + "-labels.png", shownWithLabels, false);
                writeTextAtomically(
                    stem + ".csv",
                    cameraPathText({nav.sample(0.0)}, "the camera of " + stem + ".png"));
                if (!options.quiet) std::cerr << "[view] wrote " << stem << ".png\n";
            }
            window.window->swapBuffers();
            frameMs.push_back(1e3 *
                              std::chrono::duration<double>(Clock::now() - drawStart).count());
            if (moving) movingMs.push_back(frameMs.back());
            if (!options.record.empty() && (recorded.empty() || t > recorded.back().timeSeconds))
                recorded.push_back(nav.sample(t));
            if (now - lastTitle > std::chrono::milliseconds(500)) {
                status(lastFps = 1e3 / std::max(1e-3, frameMs.back()));
                lastTitle = now;
            }
            if (options.exitAfterSeconds > 0.0 && t >= options.exitAfterSeconds) quit = true;
        }

        if (!options.record.empty()) {
            if (recorded.empty()) recorded.push_back(nav.sample(0.0));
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
            std::cerr << "[view] " << ms.size() << " " << what << " at " << scene.render.width
                      << "x" << scene.render.height << ": median " << median << " ms ("
                      << 1e3 / median << " fps), p95 " << p95 << " ms, worst " << ms.back()
                      << " ms\n";
        };
        if (!options.quiet) {
            summary(frameMs, "frames");
            summary(movingMs, "frames moving");
        }
        window.context->releaseContext();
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
        "the panel (H)");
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
           "(what the window shows: with the labels and the panel) and STEM-0001.csv (its camera)")
        ->capture_default_str();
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
    cmd->add_flag("--no-labels", options->noLabels,
                  "Start with the nebula labels hidden (L toggles them)");
    cmd->add_flag("--fixed-quality", options->fixedQuality,
                  "No dynamic resolution: always the scene's quality");
    cmd->add_flag("!--no-vsync", options->vsync, "Do not wait for the display's refresh");
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");
    cmd->callback([options, &exitCode] { exitCode = runView(*options); });
}

}  // namespace nebula
