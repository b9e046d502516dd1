#pragma once
// A scene ready to render frames: its scene graph and an offscreen renderer sized to the
// scene's [render] settings. Needs a current GL context (EglContext) on the calling thread.
// Scattering tables come from ScatteringTableCache unless a source is given.

#include <memory>
#include <optional>

#include "app/ScatteringTableCache.h"
#include "render/core/FrameImages.h"
#include "render/lod/FullResolutionResidency.h"
#include "render/stream/IlluminationUpdater.h"
#include "render/lod/ImpostorManager.h"
#include "render/core/OffscreenRenderer.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/stream/ScenePlayback.h"
#include "render/core/ShaderLibrary.h"
#include "scene/CameraPath.h"
#include "scene/Scene.h"

namespace nebula {

class SceneRenderer {
public:
    // Tables come from `tables` (a process-wide cache when null).
    explicit SceneRenderer(const Scene& scene, ScatteringTableSource tables = {},
                           const SetUpProgress& progress = {});

    // Renders animation frame `frame` (camera from cameraPoseAtFrame; nebula time from the
    // scene clock, ScenePlayback) without reading it back.
    void renderFrame(int frame);
    // The same seen from `camera` instead (a benchmark's own path).
    void renderFrame(int frame, const CameraPose& camera);
    FrameImages readFrame() const;
    FrameImages render(int frame);

    const Scene& scene() const { return _scene; }
    const BuiltScene& built() const { return _built; }
    OffscreenRenderer& renderer() { return *_renderer; }
    // The [lod] manager; null without [lod] (or with enabled = false).
    ImpostorManager* impostors() const { return _impostors.get(); }
    // What [lod] loads of the full resolution; null without [lod] or with nothing to defer.
    FullResolutionResidency* residency() const { return _residency.get(); }
    // What an IlluminationUpdater of nebula `nebula` needs under [lod] (setDeferredLight).
    DeferredLight deferredLight(size_t nebula) const;

    // Time-evolving nebulae; empty() when none evolves.
    ScenePlayback& playback() { return *_playback; }
    // Frames show the clock at exactly their time (waiting for steps; the default, for image
    // sequences) or stream without ever waiting (interactive use, benchmarks).
    // The same choice for full-resolution data under [lod] (FullResolutionResidency): exact
    // frames load what they draw in full first, streaming ones draw the impostor level until it
    // is resident.
    void setExactTime(bool exact);
    // The opacity control ([render] opacity; NebulaDrawable::setViewOpacity) of every nebula,
    // its impostors (re-made) and the stars behind it; no star light is swept again.
    void setOpacity(double k);
    // Every frame at this clock time instead of the scene clock's (`nebula render --time`).
    void setFixedClockTime(std::optional<double> clockMyr) { _fixedClockTime = clockMyr; }

private:
    Scene _scene;
    ShaderLibrary _shaders;
    BuiltScene _built;
    std::unique_ptr<OffscreenRenderer> _renderer;
    bool _checkedPrograms = false;
    osg::ref_ptr<ImpostorManager> _impostors;
    std::shared_ptr<FullResolutionResidency> _residency;
    std::unique_ptr<ScenePlayback> _playback;
    bool _exactTime = true;
    std::optional<double> _fixedClockTime;
};

}  // namespace nebula
