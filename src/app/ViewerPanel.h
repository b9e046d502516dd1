#pragma once
// The viewer's panel (`nebula view`, issue 18; H shows and hides it): Dear ImGui 1.86 from
// Debian's libimgui-dev, drawn with its OpenGL2 backend (fixed-function, as the window's
// compatibility context and the rest of the window's drawing are) over the frame. There is no
// maintained OSG backend, so the window's osgGA events are fed to ImGui's IO here.
// The panel only edits PanelValues; ViewCommand applies what changed to the SceneRenderer.

#include <osgGA/GUIEventAdapter>
#include <string>

namespace nebula {

struct PanelValues {
    float exposureStops = 0.0f;  // [render] exposure
    int toneMap = 2;             // index into toneMapChoices()
    float opacity = 1.0f;        // [render] opacity (the thesis's opacity correction)
    bool labels = true;
    bool playing = true;    // time-evolving nebulae
    bool evolving = false;  // whether the time controls are shown
};

class ViewerPanel {
public:
    ViewerPanel();
    ~ViewerPanel();
    ViewerPanel(const ViewerPanel&) = delete;
    ViewerPanel& operator=(const ViewerPanel&) = delete;

    bool shown() const { return _shown; }
    void toggle() { _shown = !_shown; }

    // Feeds a window event (OSG's y up; windowHeight flips it); true when the panel takes it,
    // so navigation must not (the pointer is over the panel, or a field is being typed in).
    bool handle(const osgGA::GUIEventAdapter& event, int windowHeight);

    // Builds and draws the panel into the current (window's) framebuffer; `status` is shown as
    // text. Returns true when a value changed. Call with the GL state present() sets up.
    bool draw(PanelValues& values, const std::string& status, int windowWidth, int windowHeight,
              double dtSeconds);

private:
    // Whether window point (x, y from the top) is on the panel as it was last drawn: ImGui's
    // own WantCaptureMouse is a frame late for a click that arrives with its pointer motion.
    bool covers(float x, float y) const;

    bool _shown = false;
    bool _initialised = false;
    float _x0 = 0, _y0 = 0, _x1 = 0, _y1 = 0;  // the panel's window rectangle, y down
    bool _pressedThisFrame = false, _releasePending = false;  // a click within one frame
};

}  // namespace nebula
