#pragma once
// The window of `nebula view`: osgViewer's X11 GraphicsWindow (GLX), its GL context current on
// the viewer's thread for good, and what is drawn into it besides the scene: the frame copied
// in (present), the nebula labels, and the GL object count of the clean-quit check. The scene
// itself is drawn by a SceneRenderer into its own FBO textures in this context (ViewSession).

#include <functional>
#include <osg/GraphicsContext>
#include <osgGA/EventQueue>
#include <osgGA/GUIEventAdapter>
#include <osgViewer/GraphicsWindow>
#include <string>

#include "render/core/FrameImages.h"
#include "scene/Navigation.h"

namespace nebula {

struct ViewWindow {
    osg::ref_ptr<osg::GraphicsContext> context;
    osgViewer::GraphicsWindow* window = nullptr;
    int width = 0, height = 0;

    unsigned contextId() const { return context->getState()->getContextID(); }
};

// The input events waiting: the X server's, and those a script queued.
osgGA::EventQueue::Events takeWindowEvents(ViewWindow& window);

// Opens and makes current a double-buffered window; on failure `window` is null and `error`
// says why.
ViewWindow openViewWindow(int width, int height, const std::string& title, bool vsync,
                          std::string& error);

// The window's back buffer as it is now (what the next swap shows), top row first.
LdrImage readWindow(const ViewWindow& window);

// Nebula names at their screen positions (X11's "fixed" font through glXUseXFont), drawn over
// the frame after any screenshot is taken. A label fades in as the nebula grows from 0.3 to 1
// degree of angular radius and out as it fills the view (30 to 60 degrees).
struct Labels {
    unsigned lists = 0;  // display lists of characters 0..127; 0: no font
    bool shown = true;
};
Labels makeLabels(const ViewWindow& window);

// Copies the frame (top row first) into the window's back buffer, scaled to fit, behind OSG's
// back: everything touched is restored, so the SceneRenderer's osg::State stays true. Then the
// labels of `nav`'s targets (none without nav) and what drawPanel draws (the panel, notices).
// With `capture`, also reads the window back into it (a screenshot of what the swap shows), and
// with `captureWithLabels` once more after the labels and the panel are drawn.
void present(const LdrImage& frame, const ViewWindow& window, LdrImage* capture,
             LdrImage* captureWithLabels, const Labels& labels, const Navigator* nav,
             const std::function<void()>& drawPanel);

// GL objects alive in the window's context, by name: the drivers here (Mesa) hand out names
// counting up from 1, so the first 2^16 names of each kind hold every object a session makes.
struct LiveGlObjects {
    int textures = 0, buffers = 0, framebuffers = 0, programs = 0, shaders = 0;
    int total() const { return textures + buffers + framebuffers + programs + shaders; }
};
LiveGlObjects liveGlObjects(const ViewWindow& window);

// The pointer's y in window pixels from the bottom, as the frame's NDC count it: X11's event
// queue counts y down from the top (Y_INCREASING_DOWNWARDS), which the code must not take for up.
float pointerYUp(const osgGA::GUIEventAdapter& ea, int windowHeight);

}  // namespace nebula
