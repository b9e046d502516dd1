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
// P writes a screenshot of the window (the frame, before the labels are drawn over it), H shows
// the panel (app/ViewerPanel.h), Ctrl+S saves the scene (scene/SceneSaving.h), Escape quits.
// --script plays timed input (scene/ViewScript.h), --benchmark flies a camera file and prints
// figures.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <osg/BufferObject>
#include <osg/ContextData>
#include <osg/GL>
#include <osg/GLExtensions>
#include <osg/GLObjects>
#include <osg/GraphicsContext>
#include <osg/Texture>
#include <osgGA/EventQueue>
#include <osgGA/GUIEventAdapter>
#include <osgViewer/GraphicsWindow>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ExrCamera.h"
#include "app/ImageWriter.h"
#include "app/ViewerEdits.h"
#include "app/ViewerPanel.h"
#include "app/ViewerPanelSync.h"
#include "data/TemporaryFiles.h"
#include "physics/tone_mapping.h"
#include "render/core/HistogramCache.h"
#include "render/core/HistogramOverlay.h"
#include "render/core/SceneRenderer.h"
#include "scene/CameraPathFile.h"
#include "scene/DynamicQuality.h"
#include "scene/Navigation.h"
#include "scene/SceneLoader.h"
#include "scene/SceneSaving.h"
#include "scene/SceneSchema.h"
#include "scene/SceneText.h"
#include "scene/ViewClock.h"
#include "scene/ViewScript.h"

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
    bool panel = false;     // --panel: open with the panel shown
    std::string script;     // --script: timed input events (scene/ViewScript.h)
    std::string saveStem;   // Ctrl+S writes STEM-0001.toml; "" = beside the scene, NAME-view
    std::string benchmark;  // --benchmark: a per-frame camera file flown, then figures
};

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

std::string readWholeFile(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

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

// GL objects alive in the context, by name: the drivers here (Mesa) hand out names counting up
// from 1, so the first 2^16 names of each kind hold every object a session makes.
struct LiveGlObjects {
    int textures = 0, buffers = 0, framebuffers = 0, programs = 0, shaders = 0;
    int total() const { return textures + buffers + framebuffers + programs + shaders; }
};

LiveGlObjects liveGlObjects(osg::State& state)
{
    osg::GLExtensions* gl = osg::GLExtensions::Get(state.getContextID(), true);
    using IsName = GLboolean(GL_APIENTRY*)(GLuint);
    const auto isFramebuffer =
        reinterpret_cast<IsName>(osg::getGLExtensionFuncPtr("glIsFramebuffer"));
    LiveGlObjects live;
    for (GLuint name = 1; name < (1u << 16); ++name) {
        live.textures += glIsTexture(name) == GL_TRUE;
        live.buffers += gl->glIsBuffer(name) == GL_TRUE;
        live.framebuffers += isFramebuffer && isFramebuffer(name) == GL_TRUE;
        live.programs += gl->glIsProgram(name) == GL_TRUE;
        live.shaders += gl->glIsShader(name) == GL_TRUE;
    }
    return live;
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
    const Scene fileScene = scene;  // before --size: what "save scene" compares with
    const std::string sceneText = readWholeFile(options.scenePath);
    try {
        // Checked whole before the window opens.
        const std::vector<ViewScriptEvent> script = options.script.empty()
                                                        ? std::vector<ViewScriptEvent>{}
                                                        : readViewScript(options.script);
        std::vector<CameraSample> benchmarkPath;
        if (!options.benchmark.empty()) {
            CameraPathReadResult path = readCameraPathFile(options.benchmark);
            if (!path.ok()) throw InputError("--benchmark: " + path.error);
            benchmarkPath = std::move(path.samples);
        }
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

        // Owned here so that it can be destroyed with the window's context still current, and
        // the GL objects it made counted as released (the quit check below).
        auto rendererOwner = std::make_unique<SceneRenderer>(scene);
        SceneRenderer& renderer = *rendererOwner;
        // Interactive: [lod] carries its state from frame to frame, data streams without waiting.
        renderer.setSequenceMode(false);
        renderer.setExactTime(false);
        // What the panel and the script change, live, and what "save scene" writes.
        auto editsOwner = std::make_unique<LiveSceneEdits>(renderer);
        LiveSceneEdits& edits = *editsOwner;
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
        // The full quality: the scene's, or what the panel set since.
        const RenderSettings& full = edits.edited().render;
        DynamicQuality dynamic(options.targetMs, full.steps);
        auto usesHistogram = [&]() {
            return full.histogramNormalization != HistogramNormalization::Off ||
                   full.histogramOverlay;
        };
        FrameQuality applied = dynamic.quality();
        double appliedScale = full.resolutionScale;  // what the renderer was made with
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
        auto clockLine = [&]() {
            std::ostringstream line;
            line << "clock " << std::setprecision(4)
                 << renderer.clockTimeOfFrame(clock.frame()).value_or(0.0) << " Myr (frame "
                 << clock.frame() << "), x" << clock.rate() << (clock.playing() ? "" : ", paused");
            return line.str();
        };
        Labels labels = makeLabels(window);
        labels.shown = !options.noLabels;
        using Clock = std::chrono::steady_clock;
        ViewerPanel panel;
        PanelValues panelValues;
        panelValues.nebula.index = renderer.scene().nebulae.empty() ? -1 : 0;
        fillPanel(panelValues, edits);
        panelValues.evolving = evolving;
        if (options.panel) panel.toggle();
        int lastSelected = nav.selected();
        // A still window draws nothing new: frames are drawn while something changes (and two
        // more after), so a background sweep gets the cores and an idle viewer no CPU. Not for
        // what frames themselves advance: [lod] (fades, refreshes, residency), a streamed star
        // octree, auto exposure.
        int redrawFrames = 2;
        const bool frameDriven =
            renderer.impostors() || renderer.built().starOctree || full.autoExposure;
        int lastDrawnClockFrame = -1;
        int glErrors = 0;  // glGetError after each frame (the quit check)
        LdrImage frame;
        auto logPanel = [&](const std::string& what) {
            if (!what.empty() && !options.quiet) std::cerr << "[view] panel:" << what << "\n";
        };
        auto applyPanelChange = [&](const PanelValues& before) {
            const int stepsBefore = full.steps;
            const double scaleBefore = full.resolutionScale;
            const bool histogramBefore = usesHistogram();
            logPanel(applyPanel(before, panelValues, edits));
            redrawFrames = 2;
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
        int saves = 0;
        auto saveScene = [&]() {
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
            writeTextAtomically(
                path, savedSceneText(sceneText, base, edits.edited(), view, folder.string()));
            const SceneLoadResult check = loadSceneFile(path);
            if (!check.ok()) {
                std::cerr << "[view] saved " << path << ", but it does not load:\n";
                for (const SceneError& error : check.errors)
                    std::cerr << "  " << error.format() << "\n";
            } else if (!options.quiet) {
                std::cerr << "[view] saved the scene to " << path << "\n";
            }
        };
        size_t nextScriptEvent = 0;
        double scriptClock = 0.0;
        bool scriptWaiting = false;
        // Time to full quality after the camera stops (the benchmark's figure).
        Clock::time_point stoppedAt{};
        bool stopped = false;
        std::vector<double> toFullMs;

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
        // [lod] and residency, for the panel's status.
        auto lodLine = [&]() {
            std::ostringstream line;
            if (const ImpostorManager* lod = renderer.impostors()) {
                const ImpostorManager::FrameCounts& c = lod->lastFrame();
                line << "\n"
                     << c.full << " full, " << c.crossFade << " fading, " << c.impostor
                     << " impostors";
            }
            if (const FullResolutionResidency* residency = renderer.residency())
                line << "\nresident " << std::setprecision(3)
                     << residency->stats().residentBytes / 1048576.0 << " MiB, "
                     << residency->stats().loads << " loads";
            return line.str();
        };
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
                            (event.action == ViewScriptAction::Select ? "nebula"
                                                                      : "nebula or star") +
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

        while (!quit) {
            NavigationInput input;
            if (scriptWaiting && !edits.busy()) scriptWaiting = false;
            // One click or drag a frame: the panel reads the button once a frame, and two
            // clicks in one frame's events would merge.
            while (!scriptWaiting && nextScriptEvent < script.size() &&
                   script[nextScriptEvent].timeSeconds <= scriptClock) {
                const ViewScriptAction action = script[nextScriptEvent].action;
                runScriptEvent(script[nextScriptEvent++]);
                if (action == ViewScriptAction::Click || action == ViewScriptAction::Drag) break;
            }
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
                        // Ctrl+S: save the scene (X11 gives Ctrl+S as 19, or as 's' with the mask).
                        if (key == 19 || ((key == 's' || key == 'S') &&
                                          (ea->getModKeyMask() & E::MODKEY_CTRL))) {
                            saveScene();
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
                                // On the histogram overlay: pick K_min or K_max (the nearer
                                // marker moves where it was clicked; thesis 3.4.3).
                                const PixelRect graph = histogramOverlayRect(int(w), int(h));
                                const int px = int(std::floor(0.5 * (ndcX + 1.0) * w)),
                                          py = int(std::floor(0.5 * (1.0 - ndcY) * h));
                                const HistogramCache& histogram =
                                    renderer.renderer().histogramCache();
                                if (full.histogramOverlay && histogram.hasRange() &&
                                    graph.contains(px, py)) {
                                    const double across = (px + 0.5 - graph.x) / graph.width;
                                    const OverlayGraph markers = histogramOverlayGraph(
                                        histogram.histogram(), histogram.range());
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
            if (!scriptWaiting) scriptClock += dt;
            if (!benchmarkPath.empty()) {
                // The benchmark's path, then still (the refinement) for at least a second and a
                // half and until the script is played and its sweeps are in, then quit.
                nav.place(cameraAt(benchmarkPath, t));
                if (t > benchmarkPath.back().timeSeconds + 1.5 &&
                    nextScriptEvent == script.size() && !scriptWaiting && !edits.busy())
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
                if (screenshot)
                    q = FrameQuality{1.0, full.steps, true};  // screenshots at full quality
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
            if (!frameMs.empty()) panelStatus << ", " << frameMs.back() << " ms a frame";
            if (evolving) panelStatus << "\n" << clockLine();
            panelStatus << lodLine();
            if (edits.busy()) panelStatus << "\nre-illuminating...";
            bool panelChanged = false;
            present(frame, window, sceneState, screenshot ? &shown : nullptr,
                    screenshot ? &shownWithLabels : nullptr, labels, nav, [&] {
                        panelChanged = panel.draw(panelValues, panelStatus.str(), window.width,
                                                  window.height, dt);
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
                writePng(stem + ".png", shown, false);
                writePng(stem + "-labels.png", shownWithLabels, false);
                // The HDR frame too, with its camera, as `nebula render` writes an EXR.
                ExrFrameInfo info;
                info.worldToCamera = exrWorldToCamera(nav.pose());
                if (renderer.scene().camera.projection == "perspective")
                    info.worldToNdc = exrWorldToNdc(nav.pose(), nav.fovDegrees(),
                                                    double(full.width) / full.height, 0.0);
                info.projection = renderer.scene().camera.projection;
                info.frame = clock.frame();
                info.timeSeconds = t;
                info.framesPerSecond = renderer.scene().animation.framesPerSecond;
                info.clockMyr = renderer.clockTimeOfFrame(clock.frame());
                info.exposureStops = full.exposure;
                info.scene = options.scenePath;
                info.command = "nebula view " + options.scenePath;
                writeExr(stem + ".exr", renderer.renderer().readHdr(), &info);
                writeTextAtomically(
                    stem + ".csv",
                    cameraPathText({nav.sample(0.0)}, "the camera of " + stem + ".png"));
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
            auto figures = [](std::vector<double> values, double scale, const char* what) {
                if (values.empty()) return;
                std::sort(values.begin(), values.end());
                std::cerr << "[view] " << values.size() << " " << what << ": median "
                          << scale * values[values.size() / 2] << " ms, worst "
                          << scale * values.back() << " ms\n";
            };
            figures(edits.uniformLatencies(), 1e3,
                    "panel changes applied at once, to the frame showing them");
            figures(edits.sweepLatencies(), 1e3,
                    "re-illuminations, from the change to the frame showing it");
            figures(toFullMs, 1.0, "stops of the camera, to the first full-quality frame");
        }
        edits.finish();
        // Quit cleanly: every GL object the scene made released with it, no GL error on the way.
        const unsigned contextId = window.context->getState()->getContextID();
        editsOwner.reset();
        rendererOwner.reset();
        panel.releaseGl();
        osg::flushAllDeletedGLObjects(contextId);
        const LiveGlObjects left = liveGlObjects(*window.context->getState());
        for (int k = 0; k < 16 && glGetError() != GL_NO_ERROR; ++k) ++glErrors;
        if (!options.quiet || glErrors > 0 || left.total() > 0)
            std::cerr << "[view] quit: " << glErrors << " GL errors in " << frameMs.size()
                      << " frames; GL objects left: " << left.textures << " textures, "
                      << left.buffers << " buffers, " << left.framebuffers << " framebuffers, "
                      << left.programs << " programs, " << left.shaders << " shaders\n";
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
