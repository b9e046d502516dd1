#include "app/ViewerPanel.h"

#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "scene/SceneSchema.h"

namespace nebula {

namespace {

// ImGui 1.86 keys by index into io.KeysDown; these indices are ours.
enum PanelKey {
    kTab = 1,
    kLeft,
    kRight,
    kUp,
    kDown,
    kBackspace,
    kDelete,
    kEnter,
    kEscape,
    kHome,
    kEnd
};

int panelKeyOf(int osgKey)
{
    using E = osgGA::GUIEventAdapter;
    switch (osgKey) {
        case E::KEY_Tab:
            return kTab;
        case E::KEY_Left:
            return kLeft;
        case E::KEY_Right:
            return kRight;
        case E::KEY_Up:
            return kUp;
        case E::KEY_Down:
            return kDown;
        case E::KEY_BackSpace:
            return kBackspace;
        case E::KEY_Delete:
            return kDelete;
        case E::KEY_Return:
        case E::KEY_KP_Enter:
            return kEnter;
        case E::KEY_Escape:
            return kEscape;
        case E::KEY_Home:
            return kHome;
        case E::KEY_End:
            return kEnd;
        default:
            return 0;
    }
}

}  // namespace

ViewerPanel::ViewerPanel()
{
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini beside the user's files
    io.KeyMap[ImGuiKey_Tab] = kTab;
    io.KeyMap[ImGuiKey_LeftArrow] = kLeft;
    io.KeyMap[ImGuiKey_RightArrow] = kRight;
    io.KeyMap[ImGuiKey_UpArrow] = kUp;
    io.KeyMap[ImGuiKey_DownArrow] = kDown;
    io.KeyMap[ImGuiKey_Backspace] = kBackspace;
    io.KeyMap[ImGuiKey_Delete] = kDelete;
    io.KeyMap[ImGuiKey_Enter] = kEnter;
    io.KeyMap[ImGuiKey_Escape] = kEscape;
    io.KeyMap[ImGuiKey_Home] = kHome;
    io.KeyMap[ImGuiKey_End] = kEnd;
    ImGui::StyleColorsDark();
}

ViewerPanel::~ViewerPanel()
{
    // The GL objects go with the window's context; only ImGui's own memory is freed here.
    if (_initialised) ImGui_ImplOpenGL2_Shutdown();
    ImGui::DestroyContext();
}

void ViewerPanel::releaseGl()
{
    if (_initialised) ImGui_ImplOpenGL2_Shutdown();
    _initialised = false;
}

bool ViewerPanel::covers(float x, float y) const
{
    return x >= _x0 && x < _x1 && y >= _y0 && y < _y1;
}

bool ViewerPanel::handle(const osgGA::GUIEventAdapter& event, int windowHeight)
{
    if (!_shown) return false;
    ImGuiIO& io = ImGui::GetIO();
    using E = osgGA::GUIEventAdapter;
    // ImGui counts y down from the top; the window's event queue says which way it counts.
    const float yDown = event.getMouseYOrientation() == E::Y_INCREASING_DOWNWARDS
                            ? event.getY() - event.getYmin()
                            : float(windowHeight) - (event.getY() - event.getYmin());
    const ImVec2 pointer(event.getX() - event.getXmin(), yDown);
    switch (event.getEventType()) {
        case E::MOVE:
        case E::DRAG:
            io.MousePos = pointer;
            return io.WantCaptureMouse || covers(pointer.x, pointer.y);
        case E::PUSH:
        case E::RELEASE: {
            // A press on the panel is the panel's until released, wherever the pointer goes.
            const bool ours = io.WantCaptureMouse || covers(pointer.x, pointer.y);
            io.MousePos = pointer;
            if (event.getButton() == E::LEFT_MOUSE_BUTTON) {
                if (event.getEventType() == E::PUSH && ours) {
                    io.MouseDown[0] = true;
                    _pressedThisFrame = true;
                } else if (event.getEventType() == E::RELEASE) {
                    // ImGui 1.86 reads the button's state once a frame: a click whose press and
                    // release come in one frame's events would be lost, so the release waits
                    // for the next frame.
                    if (_pressedThisFrame)
                        _releasePending = true;
                    else
                        io.MouseDown[0] = false;
                }
            }
            return ours;
        }
        case E::SCROLL:
            io.MouseWheel += event.getScrollingMotion() == E::SCROLL_UP ? 1.0f : -1.0f;
            return io.WantCaptureMouse || covers(io.MousePos.x, io.MousePos.y);
        case E::KEYDOWN:
        case E::KEYUP: {
            // Only while a field is typed in: the viewer's keys work with the pointer anywhere.
            if (!io.WantTextInput) return false;
            const bool down = event.getEventType() == E::KEYDOWN;
            if (const int key = panelKeyOf(event.getKey())) io.KeysDown[key] = down;
            if (down && event.getKey() >= 32 && event.getKey() < 127)
                io.AddInputCharacter(unsigned(event.getKey()));
            return true;
        }
        default:
            return false;
    }
}

namespace {

// Clamped to what the scene file allows, so the saved scene loads.
void clampTo(double& v, double lo, double hi) { v = std::max(lo, std::min(hi, v)); }
void clampTo(glm::dvec3& v, double lo, double hi)
{
    for (int c = 0; c < 3; ++c) clampTo(v[c], lo, hi);
}

bool sliderDouble(const char* label, double& v, double lo, double hi, const char* format,
                  bool logarithmic = false)
{
    const bool changed =
        ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &lo, &hi, format,
                            logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
    clampTo(v, lo, hi);
    return changed;
}

// Typed values apply on Return, not at every keystroke (a sweep each).
bool inputDouble(const char* label, double& v, double step, const char* format)
{
    return ImGui::InputDouble(label, &v, step, step * 10.0, format,
                              ImGuiInputTextFlags_EnterReturnsTrue);
}

bool inputVec3(const char* label, glm::dvec3& v, const char* format)
{
    return ImGui::InputScalarN(label, ImGuiDataType_Double, &v[0], 3, nullptr, nullptr, format,
                               ImGuiInputTextFlags_EnterReturnsTrue);
}

// Linear RGB, not clamped to 1 (the schema allows any colour >= 0).
bool colourEdit(const char* label, glm::dvec3& v)
{
    float rgb[3] = {float(v.x), float(v.y), float(v.z)};
    if (!ImGui::ColorEdit3(label, rgb, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR))
        return false;
    v = {std::max(0.0f, rgb[0]), std::max(0.0f, rgb[1]), std::max(0.0f, rgb[2])};
    return true;
}

bool drawQuality(PanelValues& values)
{
    bool changed = false;
    if (!ImGui::CollapsingHeader("quality and band exposure")) return false;
    changed |=
        ImGui::SliderInt("steps", &values.steps, 8, 1024, "%d", ImGuiSliderFlags_Logarithmic);
    values.steps = std::max(1, std::min(4096, values.steps));
    changed |= sliderDouble("resolution scale", values.resolutionScale, 0.125, 1.0, "%.3f");
    changed |= inputVec3("band exposure R V B", values.bandExposure, "%.2f");
    clampTo(values.bandExposure, -20.0, 20.0);
    return changed;
}

// Thesis 3.4.3: the normalisation range from the percentiles, kept until measured again; the
// overlay's markers can be picked by clicking on the graph (ViewCommand).
bool drawHistogram(PanelValues& values)
{
    if (!ImGui::CollapsingHeader("histogram")) return false;
    bool changed = false;
    const std::vector<std::string>& modes = histogramNormalizationChoices();
    if (ImGui::BeginCombo("normalisation", modes[size_t(values.normalization)].c_str())) {
        for (size_t i = 0; i < modes.size(); ++i)
            if (ImGui::Selectable(modes[i].c_str(), int(i) == values.normalization)) {
                changed |= values.normalization != int(i);
                values.normalization = int(i);
            }
        ImGui::EndCombo();
    }
    changed |= sliderDouble("K_min (%)", values.lowPercentile, 0.0, 100.0, "%.2f");
    changed |= sliderDouble("K_max (%)", values.highPercentile, 0.0, 100.0, "%.2f");
    // K_min below K_max, as the scene file requires.
    if (values.lowPercentile >= values.highPercentile)
        values.lowPercentile = std::max(0.0, values.highPercentile - 0.01);
    changed |=
        ImGui::Checkbox("overlay (click on it to pick K_min / K_max)", &values.histogramOverlay);
    values.measureAgain = ImGui::Button("measure again");
    return changed || values.measureAgain;
}

bool drawLod(PanelValues& values)
{
    if (!values.lod || !ImGui::CollapsingHeader("level of detail")) return false;
    bool changed = false;
    changed |=
        sliderDouble("impostor below (px)", values.impostorBelowPx, 1.0, 2048.0, "%.0f", true);
    changed |= sliderDouble("fade (px)", values.fadePx, 0.0, 1024.0, "%.0f");
    int log2Size = int(std::lround(std::log2(double(values.impostorSize))));
    if (ImGui::SliderInt("impostor texels", &log2Size, 3, 10,
                         std::to_string(1 << std::clamp(log2Size, 3, 10)).c_str())) {
        values.impostorSize = 1 << std::clamp(log2Size, 3, 10);  // a power of two, 8..1024
        changed = true;
    }
    changed |=
        sliderDouble("refresh angle (deg)", values.refreshAngleDeg, 0.01, 180.0, "%.2f", true);
    changed |= ImGui::SliderInt("refreshes a frame", &values.refreshesPerFrame, 0, 64);
    values.refreshesPerFrame = std::max(0, values.refreshesPerFrame);
    changed |= sliderDouble("budget (MiB)", values.budgetMib, 16.0, 65536.0, "%.0f", true);
    return changed;
}

bool drawNebula(PanelValues& values)
{
    if (values.nebulaNames.empty() || !ImGui::CollapsingHeader("nebula")) return false;
    NebulaPanelValues& n = values.nebula;
    bool changed = false;
    const char* current = n.index >= 0 && size_t(n.index) < values.nebulaNames.size()
                              ? values.nebulaNames[size_t(n.index)].c_str()
                              : "(none)";
    if (ImGui::BeginCombo("selected", current)) {
        for (size_t i = 0; i < values.nebulaNames.size(); ++i)
            if (ImGui::Selectable((values.nebulaNames[i] + "##" + std::to_string(i)).c_str(),
                                  int(i) == n.index)) {
                changed |= n.index != int(i);
                n.index = int(i);
            }
        ImGui::EndCombo();
    }
    if (n.index < 0) return changed;
    if (!n.whyNotEditable.empty()) {
        ImGui::TextWrapped("%s", n.whyNotEditable.c_str());
        return changed;
    }
    changed |= sliderDouble("density scale", n.densityScale, 0.0, 1e4, "%.3g", true);
    changed |= sliderDouble("albedo", n.albedo, 0.01, 1.0, "%.3f");
    changed |= sliderDouble("HG g", n.g, -0.95, 0.95, "%.3f");
    changed |= sliderDouble("R_V", n.rV, 2.0, 6.0, "%.2f");
    changed |= ImGui::Checkbox("multiple scattering", &n.multipleScattering);
    changed |= inputDouble("H-alpha", n.haStrength, 0.5, "%.3g");
    clampTo(n.haStrength, 0.0, 1e6);
    changed |= colourEdit("H-alpha colour", n.haColor);
    changed |= inputDouble("[OIII]", n.o3Strength, 0.5, "%.3g");
    clampTo(n.o3Strength, 0.0, 1e6);
    changed |= colourEdit("[OIII] colour", n.o3Color);
    changed |= inputVec3("exposure R V B", n.bandExposure, "%.2f");
    clampTo(n.bandExposure, -20.0, 20.0);
    if (!n.starsNote.empty()) ImGui::TextWrapped("%s", n.starsNote.c_str());
    for (size_t j = 0; j < n.stars.size(); ++j) {
        StarPanelValues& star = n.stars[j];
        ImGui::PushID(int(j));
        if (ImGui::TreeNode(star.label.c_str())) {
            changed |= sliderDouble("L (L_sun)", star.luminosityLsun, 1.0, 1e8, "%.3g", true);
            changed |= sliderDouble("T (K)", star.temperatureK, 1000.0, 1e5, "%.0f", true);
            if (star.movable)
                changed |= inputVec3("offset (pc)", star.offsetPc, "%.3f");
            else
                ImGui::TextUnformatted("at its catalogue position");
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
    return changed;
}

}  // namespace

bool ViewerPanel::draw(PanelValues& values, const std::string& status, int windowWidth,
                       int windowHeight, double dtSeconds)
{
    if (!_shown && _notice.empty()) return false;
    if (!_initialised) _initialised = ImGui_ImplOpenGL2_Init();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(float(windowWidth), float(windowHeight));
    io.DeltaTime = dtSeconds > 0.0 ? float(dtSeconds) : 1.0f / 60.0f;
    ImGui_ImplOpenGL2_NewFrame();
    ImGui::NewFrame();
    bool changed = false;
    values.saveRequested = false;
    if (_shown) changed = drawPanelWindow(values, status, windowWidth, windowHeight);
    drawNotice(windowWidth, windowHeight);
    if (!_notice.empty() && _noticeSecondsLeft > 0.0 && (_noticeSecondsLeft -= io.DeltaTime) <= 0.0)
        _notice.clear();
    ImGui::Render();
    ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
    if (_releasePending) io.MouseDown[0] = false;
    _pressedThisFrame = _releasePending = false;
    // Clamp what was typed to what the scene file allows.
    clampTo(values.exposureStops, -20.0, 20.0);
    return changed || values.saveRequested;
}

void ViewerPanel::showNotice(const std::string& text, bool error, double seconds)
{
    _notice = text;
    _noticeIsError = error;
    _noticeSecondsLeft = seconds;
}

void ViewerPanel::drawNotice(int windowWidth, int windowHeight)
{
    if (_notice.empty()) return;
    // Along the bottom, clear of the panel's fixed place at the top left.
    ImGui::SetNextWindowPos(ImVec2(8.0f, float(windowHeight) - 8.0f), ImGuiCond_Always,
                            ImVec2(0.0f, 1.0f));
    ImGui::SetNextWindowSize(ImVec2(std::max(64.0f, float(windowWidth) - 16.0f), 0.0f),
                             ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.85f);
    if (_noticeIsError) ImGui::PushStyleColor(ImGuiCol_TitleBg, ImVec4(0.55f, 0.08f, 0.08f, 1.0f));
    if (_noticeIsError)
        ImGui::PushStyleColor(ImGuiCol_TitleBgActive, ImVec4(0.55f, 0.08f, 0.08f, 1.0f));
    ImGui::Begin(_noticeIsError ? "the scene file does not load###notice" : "scene###notice",
                 nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoInputs);
    ImGui::TextWrapped("%s", _notice.c_str());
    ImGui::End();
    if (_noticeIsError) ImGui::PopStyleColor(2);
}

bool ViewerPanel::drawPanelWindow(PanelValues& values, const std::string& status, int windowWidth,
                                  int windowHeight)
{
    bool changed = false;
    // A fixed place and width, so the panel opens where the test (and the user) expects it.
    ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(std::min(300.0f, float(windowWidth) - 16.0f), 0.0f),
                             ImGuiCond_Always);
    ImGui::SetNextWindowSizeConstraints(ImVec2(0.0f, 0.0f),
                                        ImVec2(FLT_MAX, std::max(64.0f, windowHeight - 16.0f)));
    ImGui::Begin("nebula view (H hides)", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::PushItemWidth(150.0f);
    changed |= ImGui::InputDouble("exposure (stops)", &values.exposureStops, 0.5, 2.0, "%.2f");
    const std::vector<std::string>& toneMaps = toneMapChoices();
    if (ImGui::BeginCombo("tone curve", toneMaps[size_t(values.toneMap)].c_str())) {
        for (size_t i = 0; i < toneMaps.size(); ++i)
            if (ImGui::Selectable(toneMaps[i].c_str(), int(i) == values.toneMap)) {
                changed |= values.toneMap != int(i);
                values.toneMap = int(i);
            }
        ImGui::EndCombo();
    }
    changed |= sliderDouble("opacity", values.opacity, 0.0, 4.0, "%.2f");
    changed |= ImGui::Checkbox("labels", &values.labels);
    if (values.evolving) changed |= ImGui::Checkbox("play the scene clock", &values.playing);
    changed |= drawQuality(values);
    changed |= drawHistogram(values);
    changed |= drawLod(values);
    changed |= drawNebula(values);
    values.saveRequested = ImGui::Button("save scene (Ctrl+S)");
    ImGui::PopItemWidth();
    ImGui::Separator();
    ImGui::TextUnformatted(status.c_str());
    const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    _x0 = at.x, _y0 = at.y, _x1 = at.x + size.x, _y1 = at.y + size.y;
    ImGui::End();
    return changed;
}

}  // namespace nebula
