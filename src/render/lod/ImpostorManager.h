#pragma once
// Level of detail for many nebulae (issue 5; thesis 3.6). A cull callback on the group that
// holds the nebulae: per camera and frame it measures each nebula's projected size, asks
// ImpostorPolicy (scene/) for full / cross-fade / impostor and which impostors to re-make, and
// carries that out within the same cull traversal:
//   - full: the nebula's transform and ray-cast drawable are traversed as without LOD;
//   - impostor: its square (ImpostorQuad) is added to the depth-sorted bin at its centre's depth;
//   - re-make: the two passes of its ImpostorCapture are added as pre-render stages of this
//     camera, so the square drawn later in the same frame already shows the new images.
// Every camera that culls the group gets its own impostors and policy state.
//
// Image sequences (issue 16; ImpostorReplay in scene/ImpostorPolicy.h): the state carried from
// frame to frame makes a frame depend on what the process drew before. There SceneRenderer
// replays the policy along the flight and hands the result of each frame to setScriptedFrame;
// the next cull of that camera takes its decisions, visibility and records from it instead of
// deciding, and re-makes an impostor exactly when the images it holds were not made from the
// record's eye and up with the nebula's current version (they are reused when they were). The
// images are then a function of the record and of the frame's data, not of history.
//
// Cross-fade with weight w: the full ray cast is drawn with its radiance scaled by 1 - w (blend
// colour, overriding its blend function) and its own transmittance T_full, then the square adds
// w C_impostor. The radiance is exactly the linear mix; the transmittance is T_full throughout
// the fade and becomes T_impostor where the fade meets pure impostor (w = 1). The exact mix of both
// would need T_full per pixel in the square's pass; the step it leaves is |T_impostor - T_full|
// times what lies behind, which tests/gl/ImpostorTest measures.
//
// Memory (GPU, per nebula): the coarse level (32^3 RG float: 256 KiB; shared by the nebulae of
// one volume), which the impostor and, until its full resolution is resident, the full drawable
// ray-cast; per camera two impostor images of impostor_size^2 half-float RGBA (64^2: 64 KiB),
// made only once the nebula is first drawn as an impostor; and the full resolution only while
// FullResolutionResidency holds it, within its budget (it is told here, per frame, which
// nebulae are drawn in full and which come near).

#include <cstdint>
#include <map>
#include <memory>
#include <osg/BlendColor>
#include <osg/NodeCallback>
#include <vector>

#include "render/core/SceneGraphBuilder.h"
#include "render/lod/ImpostorCapture.h"
#include "render/lod/ImpostorQuad.h"
#include "scene/ImpostorPolicy.h"

namespace nebula {

class FullResolutionResidency;
class ShaderLibrary;

class ImpostorManager : public osg::NodeCallback {
public:
    struct Nebula {
        osg::ref_ptr<osg::Node> full;    // the transform holding the full ray-cast drawable
        osg::ref_ptr<osg::Node> coarse;  // the transform holding the impostor's drawable
        osg::Vec3d centre;               // in the group's frame (the world)
        double radius = 0.0;             // of the sphere holding its non-zero voxels
        double cubeRadius = 0.0;         // of the cube's circumsphere
        uint64_t version = 0;
    };

    // What the last culled frame did, counted over the nebulae in view.
    struct FrameCounts {
        int full = 0, crossFade = 0, impostor = 0, captures = 0;
    };

    ImpostorManager(const LodSettings& lod, std::vector<Nebula> nebulae,
                    osg::ref_ptr<osg::Program> quadProgram);

    void operator()(osg::Node* node, osg::NodeVisitor* nv) override;

    // The nebula's parameters or time step changed: its impostors are re-made (budgeted).
    void invalidate(size_t nebula) { ++_nebulae.at(nebula).version; }
    // New [lod] thresholds, refresh rules and impostor size from the next frame (the viewer's
    // panel), from a fresh state: every impostor is re-made. impostor_level is the built one's.
    void setSettings(const LodSettings& lod);
    const LodSettings& settings() const { return _policy.settings(); }
    // The captures' framebuffers and textures, in `state`'s context (before it goes).
    void releaseGLObjects(osg::State* state) const;

    // Requests full resolution from `residency` each frame (attachFullResolutionResidency).
    void setResidency(std::shared_ptr<FullResolutionResidency> residency)
    {
        _residency = std::move(residency);
    }
    FullResolutionResidency* residency() const { return _residency.get(); }
    // Whether, in the last frame culled, nebula i was drawn in full (or cross-fading) or came
    // within preload_px of that, for any camera: what needs its full resolution now or soon.
    bool wantsFull(size_t i) const
    {
        return _culledFrames > 0 && i < _lastWanted.size() && _lastWanted[i] == _culledFrames;
    }

    // What the next cull of `camera` draws (image sequences; see above): decisions, the views
    // (their visibility) and states (weights, records) of an ImpostorReplay, one per nebula.
    // Used by that one cull only; a camera without one decides itself, carrying its state.
    void setScriptedFrame(const osg::Camera* camera, std::vector<LodDecision> decisions,
                          std::vector<ImpostorView> views, std::vector<NebulaLodState> states);
    // The nebulae as ImpostorReplay sees them.
    std::vector<LodSphere> spheres() const;

    const FrameCounts& lastFrame() const { return _lastFrame; }
    // The impostor weights of the last frame of `camera` (empty before its first).
    std::vector<double> weights(const osg::Camera* camera) const;
    size_t size() const { return _nebulae.size(); }
    const Nebula& nebula(size_t i) const { return _nebulae.at(i); }

private:
    struct CameraNebula {
        osg::ref_ptr<ImpostorCapture> capture;
        osg::ref_ptr<ImpostorQuad> quad;
        osg::ref_ptr<osg::StateSet> fade;
        osg::ref_ptr<osg::BlendColor> fadeColor;
        // What the images now held were made from (held: any at all).
        bool held = false;
        osg::Vec3d heldEye, heldUp;
        uint64_t heldVersion = 0;
    };
    struct Script {
        std::vector<LodDecision> decisions;
        std::vector<ImpostorView> views;
        std::vector<NebulaLodState> states;
    };
    struct PerCamera {
        std::vector<NebulaLodState> states;
        std::vector<CameraNebula> nebulae;
        int64_t frame = 0;
        std::unique_ptr<Script> script;  // the next cull's, if any
    };

    void noteFullResolutionWanted(const osgUtil::CullVisitor& cv,
                                  const std::vector<ImpostorView>& views,
                                  const std::vector<LodDecision>& decisions);
    // captureEye/captureUp: where a capture of this frame is made from.
    void cullNebula(osgUtil::CullVisitor& cv, size_t i, const LodDecision& decision,
                    CameraNebula& mine, const osg::Vec3d& captureEye, const osg::Vec3d& captureUp);
    void addQuad(osgUtil::CullVisitor& cv, const Nebula& nebula, ImpostorQuad& quad);
    osg::StateSet* fadeState(CameraNebula& mine, double impostorWeight);

    ImpostorPolicy _policy;
    std::vector<Nebula> _nebulae;
    osg::ref_ptr<osg::Program> _quadProgram;
    // Keyed by the camera; cameras outlive their cull traversals (the viewer owns them).
    std::map<const osg::Camera*, PerCamera> _cameras;
    FrameCounts _lastFrame;
    std::shared_ptr<FullResolutionResidency> _residency;
    // Frames culled (a new frame number counts once) and, per nebula, the last one that wanted
    // its full resolution (wantsFull).
    int64_t _culledFrames = 0;
    unsigned _lastFrameNumber = ~0u;
    std::vector<int64_t> _lastWanted;
};

// With scene.lod present and enabled: moves the nebulae's transforms of `built` under one group,
// culled by a new ImpostorManager (returned), at the place of the first; null otherwise.
osg::ref_ptr<ImpostorManager> attachImpostors(BuiltScene& built, const Scene& scene,
                                              VolumeTextureFormat format,
                                              const ShaderLibrary& shaders);

}  // namespace nebula
