#pragma once
// A scene ready to render frames: its scene graph and an offscreen renderer sized to the
// scene's [render] settings. Needs a current GL context (EglContext) on the calling thread.
// Scattering tables come from ScatteringTableCache unless a source is given.

#include <map>
#include <memory>
#include <optional>

#include "data/ScatteringTableCache.h"
#include "render/core/FrameImages.h"
#include "render/core/OffscreenRenderer.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/core/ShaderLibrary.h"
#include "render/lod/FullResolutionResidency.h"
#include "render/lod/ImpostorManager.h"
#include "render/stream/IlluminationUpdater.h"
#include "render/stream/ScenePlayback.h"
#include "scene/AutoExposure.h"
#include "scene/CameraPath.h"
#include "scene/Scene.h"
#include "scene/Stereo.h"

namespace nebula {

// The process-wide scattering-table cache (disk cache, computed when missing) a SceneRenderer
// uses when given no source; also for the viewer's new dust (IlluminationUpdater).
ScatteringTableSource processTableCache();

class SceneRenderer {
public:
    // Tables come from `tables` (a process-wide cache when null).
    explicit SceneRenderer(const Scene& scene, ScatteringTableSource tables = {},
                           const SetUpProgress& progress = {});
    // Releases, in its context, the GL objects the graph does not release by itself (the
    // impostor captures' framebuffers); call with that context current, as frames are drawn.
    ~SceneRenderer();

    // Renders animation frame `frame` (camera from cameraPoseAtFrame; nebula time from the
    // scene clock, ScenePlayback) without reading it back. In sequence mode (the default) the
    // image is a function of `frame` alone, whatever this renderer drew before (issue 16):
    // the [lod] state is replayed along the flight (ImpostorReplay, scene/ImpostorPolicy.h) and
    // a histogram normalisation range is the one of frame 0.
    void renderFrame(int frame);
    // The same seen from `camera` instead (a benchmark's own path, interactive use): [lod]
    // decides from the state carried from the frames drawn before, in either mode.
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
    // Sequence mode (the default, for `nebula render`): renderFrame(frame) draws frame N the
    // same whichever frames, in whichever order, were drawn before (above). Off: [lod] carries
    // its state from frame to frame (streaming; cheaper for a process that starts late in a
    // long flight) and the histogram range is that of the first frame drawn.
    void setSequenceMode(bool sequence) { _sequenceMode = sequence; }
    bool sequenceMode() const { return _sequenceMode; }
    // The opacity control ([render] opacity; NebulaDrawable::setViewOpacity) of every nebula,
    // its impostors (re-made) and the stars behind it; no star light is swept again.
    void setOpacity(double k);
    // [render] exposure and tone_map from now on (the viewer's panel); a flight's keyed
    // exposure still replaces the exposure on its frames.
    void setExposure(double stops) { _scene.render.exposure = stops; }
    void setToneMap(ToneMap op) { _scene.render.toneMap = op; }
    // [render] band_exposure (stops per band, R, V, B) from now on.
    void setBandExposure(const glm::dvec3& stops);
    // [render] histogram_normalization, _low_percentile, _high_percentile, _overlay from now on;
    // new percentiles measure the range again on the next frame (HistogramCache).
    void setHistogram(HistogramNormalization mode, double lowPercentile, double highPercentile,
                      bool overlay);
    // [lod] from now on (thresholds, impostor size, refresh rules, the full-resolution budget;
    // not enabled or impostor_level, which the graph was built with). Without [lod]: nothing.
    void setLod(const LodSettings& lod);
    // Every frame at this clock time instead of the scene clock's (`nebula render --time`).
    void setFixedClockTime(std::optional<double> clockMyr) { _fixedClockTime = clockMyr; }
    // The scene-clock time frame `frame` is drawn at: the fixed time, else the flight's keyed
    // clock, else the [clock]'s; nullopt when no nebula evolves in time.
    std::optional<double> clockTimeOfFrame(int frame) const;
    // The camera path of the animation (flight or orbit), for what is written beside frames.
    const SceneCamera& camera() const { return _camera; }
    // Frames drawn from now on are seen by this eye of the [camera] stereo rig (scene/Stereo.h),
    // or by the scene's camera itself (nullopt, the default). [lod] decides from the scene's
    // camera either way, so both eyes see the same impostors and levels.
    void setStereoEye(std::optional<EyeSide> eye) { _stereoEye = eye; }
    // The exposure (stops) the last renderFrame(frame) applied: keyed or [render] exposure, plus
    // the adapted one under [render] auto_exposure (what an EXR of the frame records).
    double lastExposureStops() const { return _lastExposureStops; }
    // The rig of frame `frame` and the view of `eye` in it (what an EXR of that eye records).
    StereoRig stereoRigOfFrame(int frame) const;
    struct EyeView {
        CameraPose pose;
        double ndcShiftX = 0.0;
    };
    EyeView eyeViewOfFrame(int frame, EyeSide eye) const;

private:
    // The camera of animation frame `frame`: the one place a sequence takes its per-frame
    // camera from (pose and field of view), for the frame drawn and for the [lod] replay alike.
    struct FrameCamera {
        CameraPose pose;
        double fovYDeg = 50.0;
        double orthoHeightPc = 0.0;   // > 0: orthographic
        double exposureStops = 0.0;   // the flight's keyed exposure, else [render] exposure
        double overlayOpacity = 1.0;  // the flight's keyed [overlay] strength, else 1
    };
    FrameCamera cameraOfFrame(int frame) const;
    LodCamera lodCameraOfFrame(int frame) const;
    // A frame of the sequence: the [lod] replay of `frame`, then drawFrame.
    void drawSequenceFrame(int frame, const FrameCamera& camera);
    void drawFrame(int frame, const FrameCamera& camera);
    // The view of stereo eye `side` of `camera` (the frame's, or a benchmark's own).
    EyeView eyeViewOf(const FrameCamera& camera, EyeSide side) const;
    // [render] auto_exposure: the brightness of probe frame `probe`, drawn once per process.
    std::optional<double> probeLuminance(int probe);

    Scene _scene;
    SceneCamera _camera;
    ShaderLibrary _shaders;
    BuiltScene _built;
    std::unique_ptr<OffscreenRenderer> _renderer;
    bool _checkedPrograms = false;
    osg::ref_ptr<ImpostorManager> _impostors;
    std::shared_ptr<FullResolutionResidency> _residency;
    std::unique_ptr<ScenePlayback> _playback;
    bool _exactTime = true;
    bool _sequenceMode = true;
    std::unique_ptr<ImpostorReplay> _replay;  // [lod] in sequence mode; made on first use
    std::optional<double> _fixedClockTime;
    std::optional<EyeSide> _stereoEye;
    std::unique_ptr<AutoExposure> _autoExposure;  // null without [render] auto_exposure
    std::map<int, std::optional<double>> _probeLuminance;
    double _lastExposureStops = 0.0;
    std::vector<NavigationTarget> _stereoTargets;  // what the separation is measured to
    bool _stereo = false;                          // [camera] stereo is on
};

}  // namespace nebula
