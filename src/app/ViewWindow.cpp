#include "app/ViewWindow.h"

#include <algorithm>
#include <cmath>
#include <osg/GL>
#include <osg/GLExtensions>
#include <vector>

// Last: Xlib's macros (Success, None, Status, ...) would break the headers above.
#include <GL/glx.h>

#include <osgViewer/api/X11/GraphicsWindowX11>

namespace nebula {

ViewWindow openViewWindow(int width, int height, const std::string& title, bool vsync,
                          std::string& error)
{
    ViewWindow w;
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
osgGA::EventQueue::Events takeWindowEvents(ViewWindow& window)
{
    window.window->checkEvents();
    osgGA::EventQueue::Events events;
    window.window->getEventQueue()->takeEvents(events);
    return events;
}

LdrImage readWindow(const ViewWindow& window)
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

Labels makeLabels(const ViewWindow& window)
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

namespace {

double labelAlpha(double radiusPc, double distancePc)
{
    const double a = glm::degrees(std::atan2(radiusPc, distancePc));
    auto ramp = [](double x, double x0, double x1) {
        return std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
    };
    return ramp(a, 0.3, 1.0) * (1.0 - ramp(a, 30.0, 60.0));
}

void drawLabels(const Labels& labels, const Navigator& nav, double aspect, double x0, double y0,
                double w, double h, const ViewWindow& window)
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

}  // namespace

void present(const LdrImage& frame, const ViewWindow& window, LdrImage* capture,
             LdrImage* captureWithLabels, const Labels& labels, const Navigator* nav,
             const std::function<void()>& drawPanel)
{
    osg::GLExtensions* gl = osg::GLExtensions::Get(window.contextId(), true);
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
    if (nav) drawLabels(labels, *nav, double(frame.width) / frame.height, x0, y0, w, h, window);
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

LiveGlObjects liveGlObjects(const ViewWindow& window)
{
    osg::GLExtensions* gl = osg::GLExtensions::Get(window.contextId(), true);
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

float pointerYUp(const osgGA::GUIEventAdapter& ea, int windowHeight)
{
    const float y = ea.getY() - ea.getYmin();
    return ea.getMouseYOrientation() == osgGA::GUIEventAdapter::Y_INCREASING_UPWARDS
               ? y
               : float(windowHeight) - y;
}
}  // namespace nebula
