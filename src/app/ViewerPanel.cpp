#include "app/ViewerPanel.h"

#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

#include <algorithm>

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

bool ViewerPanel::draw(PanelValues& values, const std::string& status, int windowWidth,
                       int windowHeight, double dtSeconds)
{
    if (!_shown) return false;
    if (!_initialised) _initialised = ImGui_ImplOpenGL2_Init();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(float(windowWidth), float(windowHeight));
    io.DeltaTime = dtSeconds > 0.0 ? float(dtSeconds) : 1.0f / 60.0f;
    ImGui_ImplOpenGL2_NewFrame();
    ImGui::NewFrame();
    bool changed = false;
    // A fixed place and width, so the panel opens where the test (and the user) expects it.
    ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(std::min(300.0f, float(windowWidth) - 16.0f), 0.0f),
                             ImGuiCond_Always);
    ImGui::Begin("nebula view (H hides)", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::PushItemWidth(150.0f);
    changed |= ImGui::InputFloat("exposure (stops)", &values.exposureStops, 0.5f, 2.0f, "%.2f");
    const std::vector<std::string>& toneMaps = toneMapChoices();
    if (ImGui::BeginCombo("tone curve", toneMaps[size_t(values.toneMap)].c_str())) {
        for (size_t i = 0; i < toneMaps.size(); ++i)
            if (ImGui::Selectable(toneMaps[i].c_str(), int(i) == values.toneMap)) {
                changed |= values.toneMap != int(i);
                values.toneMap = int(i);
            }
        ImGui::EndCombo();
    }
    changed |= ImGui::SliderFloat("opacity", &values.opacity, 0.0f, 4.0f, "%.2f");
    changed |= ImGui::Checkbox("labels", &values.labels);
    if (values.evolving) changed |= ImGui::Checkbox("play the scene clock", &values.playing);
    ImGui::PopItemWidth();
    ImGui::Separator();
    ImGui::TextUnformatted(status.c_str());
    const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    _x0 = at.x, _y0 = at.y, _x1 = at.x + size.x, _y1 = at.y + size.y;
    ImGui::End();
    ImGui::Render();
    ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
    if (_releasePending) io.MouseDown[0] = false;
    _pressedThisFrame = _releasePending = false;
    // Clamp what was typed to what the scene file allows.
    values.exposureStops = std::max(-20.0f, std::min(20.0f, values.exposureStops));
    return changed;
}

}  // namespace nebula
