#pragma once
// The viewer's panel (`nebula view`, issue 18; H shows and hides it): Dear ImGui 1.86 from
// Debian's libimgui-dev, drawn with its OpenGL2 backend (fixed-function, as the window's
// compatibility context and the rest of the window's drawing are) over the frame. There is no
// maintained OSG backend, so the window's osgGA events are fed to ImGui's IO here.
// The panel only edits PanelValues; ViewCommand applies what changed to the SceneRenderer.

#include <glm/vec3.hpp>
#include <osgGA/GUIEventAdapter>
#include <string>
#include <vector>

namespace nebula {

// One [[nebula.star]] of the selected nebula.
struct StarPanelValues {
    std::string label;  // "star 0", "star 1 (theta1 Ori C)"
    double luminosityLsun = 1.0e4;
    double temperatureK = 20000.0;
    glm::dvec3 offsetPc{0.0};
    bool movable = true;  // false: a catalogue star, at the catalogue's place
};

// The selected nebula's optics, as the scene file's [nebula.dust], [nebula.emission] and
// [[nebula.star]] keys say them.
struct NebulaPanelValues {
    int index = -1;              // into the scene's nebulae; -1: none
    std::string whyNotEditable;  // "" = editable
    double densityScale = 0.0, albedo = 0.0, g = 0.0, rV = 3.1;
    bool multipleScattering = false;
    double haStrength = 0.0, o3Strength = 0.0;
    glm::dvec3 haColor{1.0}, o3Color{1.0}, bandExposure{0.0};
    std::vector<StarPanelValues> stars;
    std::string starsNote;  // why the stars are not listed ("lit by its default star")
};

// Doubles, so a value typed (or set by a script) is the value saved, not its float.
struct PanelValues {
    double exposureStops = 0.0;    // [render] exposure
    int toneMap = 2;               // index into toneMapChoices()
    double opacity = 1.0;          // [render] opacity (the thesis's opacity correction)
    glm::dvec3 bandExposure{0.0};  // [render] band_exposure
    int steps = 128;               // [render] steps and resolution_scale: the full quality
    double resolutionScale = 1.0;
    // [render] histogram_normalization (index into histogramNormalizationChoices()),
    // histogram_low_percentile, _high_percentile, histogram_overlay (thesis 3.4.3).
    int normalization = 0;
    double lowPercentile = 0.1, highPercentile = 99.9;
    bool histogramOverlay = false;
    bool measureAgain = false;  // the "measure again" button
    // [lod] (shown when the scene has one): sizes in projected pixels, the impostor images'
    // texels, the refresh rules, the full-resolution budget.
    bool lod = false;
    double impostorBelowPx = 48.0, fadePx = 32.0, refreshAngleDeg = 1.0, budgetMib = 1024.0;
    int impostorSize = 64, refreshesPerFrame = 8;
    bool labels = true;
    bool playing = true;                   // time-evolving nebulae
    bool evolving = false;                 // whether the time controls are shown
    std::vector<std::string> nebulaNames;  // the nebula list to select from
    NebulaPanelValues nebula;
    bool saveRequested = false;  // the "save scene" button
};

class ViewerPanel {
public:
    ViewerPanel();
    ~ViewerPanel();
    ViewerPanel(const ViewerPanel&) = delete;
    ViewerPanel& operator=(const ViewerPanel&) = delete;

    // Deletes its GL objects (the font texture) while the window's context is current (quit).
    void releaseGl();

    bool shown() const { return _shown; }
    void toggle() { _shown = !_shown; }

    // A message over the bottom of the frame, shown whether the panel is or not: why the scene
    // file does not load (an error, until cleared or replaced), or what a reload did (for
    // `seconds`, then it goes).
    void showNotice(const std::string& text, bool error, double seconds = 0.0);
    void clearNotice() { _notice.clear(); }
    bool hasNotice() const { return !_notice.empty(); }

    // Feeds a window event (OSG's y up; windowHeight flips it); true when the panel takes it,
    // so navigation must not (the pointer is over the panel, or a field is being typed in).
    bool handle(const osgGA::GUIEventAdapter& event, int windowHeight);

    // Builds and draws the panel (when shown) and the notice into the current (window's)
    // framebuffer; `status` is shown as text. Returns true when a value changed. Call with the
    // GL state present() sets up.
    bool draw(PanelValues& values, const std::string& status, int windowWidth, int windowHeight,
              double dtSeconds);

private:
    // Whether window point (x, y from the top) is on the panel as it was last drawn: ImGui's
    // own WantCaptureMouse is a frame late for a click that arrives with its pointer motion.
    bool covers(float x, float y) const;
    bool drawPanelWindow(PanelValues& values, const std::string& status, int windowWidth,
                         int windowHeight);
    void drawNotice(int windowWidth, int windowHeight);

    bool _shown = false;
    bool _initialised = false;
    float _x0 = 0, _y0 = 0, _x1 = 0, _y1 = 0;  // the panel's window rectangle, y down
    bool _pressedThisFrame = false, _releasePending = false;  // a click within one frame
    std::string _notice;
    bool _noticeIsError = false;
    double _noticeSecondsLeft = 0.0;  // <= 0 with a notice: until cleared
};

}  // namespace nebula
