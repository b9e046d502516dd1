#pragma once
// Per nebula, per camera, per frame: ray-cast in full, draw the impostor, or cross-fade between
// the two; and which impostors to re-make this frame. Pure logic (no OSG, no GL) so that it can
// be tested along synthetic camera paths; render/lod/ImpostorManager feeds it from the cull
// traversal and carries its decisions out.
//
// Weight. w = 1 is all impostor, 0 all full ray casting. Over a fade range of projected sizes
// w falls linearly from 1 (size <= impostor_below_px) to 0 (size >= impostor_below_px + fade_px).
// Hysteresis is a play (backlash) operator between that curve and the same curve shifted up by
// hysteresis_px: w only changes when the size leaves the band between the two, so a size that
// jitters by less than hysteresis_px changes nothing, while w stays a continuous function of
// time (no pop, unlike sticky thresholds that jump when they finally switch). The mode follows
// from w: Full at 0, Impostor at 1, CrossFade between (both drawn).
//
// Refresh. An impostor is an image taken from one eye; it is re-made when, since it was made,
// the direction eye -> nebula turned by more than refresh_angle_deg, the distance changed by more
// than refresh_distance_fraction, or the nebula's version (parameters, time step) changed. Only
// nebulae that show their impostor (w > 0) and are in view are considered. At most
// refreshes_per_frame stale impostors are re-made per frame, those made longest ago first; a
// nebula that has no impostor yet always gets one (there is nothing to draw it with otherwise),
// outside the budget.

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <vector>

#include "scene/LodSettings.h"
#include "scene/Projection.h"

namespace nebula {

enum class LodMode { Full, CrossFade, Impostor };

// One nebula seen by one camera in one frame; positions in any one frame of reference.
struct ImpostorView {
    glm::dvec3 eye{0.0};
    glm::dvec3 centre{0.0};
    double radius = 1.0;   // of the sphere holding the nebula's non-zero voxels
    double focalPx = 1.0;  // viewport height / (2 tan(fov_y / 2)): pixels per unit of tangent
    bool visible = true;   // intersects the view frustum
    uint64_t version = 0;  // changes whenever the nebula's parameters or time step change
    glm::dvec3 up{0.0, 0.0, 1.0};  // the camera's up: the capture's roll (ImpostorCapture::aim)
};

// What an impostor was made from.
struct ImpostorRecord {
    bool made = false;
    glm::dvec3 direction{0.0};  // unit, eye -> centre
    double distance = 0.0;
    uint64_t version = 0;
    int64_t frame = 0;    // the frame it was made in
    glm::dvec3 eye{0.0};  // the eye and up it was made from (view.eye, view.up)
    glm::dvec3 up{0.0, 0.0, 1.0};
};

// The policy's memory of one nebula for one camera.
struct NebulaLodState {
    double weight = -1.0;  // impostor weight of the last frame; < 0 before the first
    ImpostorRecord impostor;
};

struct LodDecision {
    LodMode mode = LodMode::Full;
    double impostorWeight = 0.0;  // the full ray cast is drawn with 1 - this
    bool capture = false;         // (re-)make the impostor this frame, before drawing it
    double sizePx = 0.0;          // projected diameter (projectedDiameterPx)
    // Its full resolution is needed now (in view and not all impostor) or soon (within
    // preload_px of impostor_below_px, in view or not: a camera that turns finds it ready).
    bool wantsFullResolution = false;
};

// Diameter in pixels of a sphere of `radius` at `distance` (its silhouette cone seen on the
// optical axis); +infinity when the eye is inside it.
double projectedDiameterPx(double distance, double radius, double focalPx);

// The fade curve shifted up by shiftPx: 1 below impostor_below_px + shiftPx, 0 above that plus
// fade_px (a step when fade_px is 0).
double fadeCurve(double sizePx, const LodSettings& lod, double shiftPx);

// The play operator: previous clamped between fadeCurve(size, 0) and fadeCurve(size,
// hysteresis); the unshifted curve when there is no previous weight (previous < 0).
double nextImpostorWeight(double previous, double sizePx, const LodSettings& lod);

LodMode lodModeOf(double impostorWeight);

// Angle (degrees) between two unit directions, accurate for small angles too.
double angleBetweenDeg(const glm::dvec3& a, const glm::dvec3& b);

// Whether the impostor of `record` no longer shows the nebula as seen in `view` closely enough
// (the refresh rules above; true when none was made).
bool impostorIsStale(const ImpostorRecord& record, const ImpostorView& view,
                     const LodSettings& lod);

class ImpostorPolicy {
public:
    explicit ImpostorPolicy(const LodSettings& lod) : _lod(lod) {}

    // Decides frame `frame` for every nebula (views[i] <-> states[i], resized to match) and
    // updates the states: the weights, and the records of the impostors it decides to make
    // (the caller makes them this frame, from views[i].eye).
    std::vector<LodDecision> decideFrame(const std::vector<ImpostorView>& views,
                                         std::vector<NebulaLodState>& states, int64_t frame) const;

    const LodSettings& settings() const { return _lod; }

private:
    LodSettings _lod;
};

// Image sequences (issue 16): frame N must be the same image whichever frames the process drew
// before it, so the policy's state at frame N is made a function of the flight alone: it is the
// state ImpostorPolicy reaches when it decides every frame 0, 1, .., N in order, from a fresh
// state, along the camera of each frame. The window is the whole flight before N (not a fixed
// number of frames): a window that starts afresh at N - W would re-make every impostor in its
// first frame, so each record would move along with N and every impostor would be re-made in
// every frame, and weights held inside the hysteresis band longer than W frames would jump.
// From frame 0 the records, the weights and the budget's order are exactly those of a render
// of the whole flight in one process, fades included. The cost is pure arithmetic: replaying
// to frame N costs N x nebulae decisions once (a process that starts at frame 10000 with 1000
// nebulae: ~1e7, about a second); consecutive frames cost one decision each.
//
// Versions are left out of the replay (every view has version 0): whether a nebula's data
// changed is not a function of the camera path, and the record only says from which eye the
// impostor should have been made. Whoever draws frame N re-makes an impostor whenever the
// image it holds was not made from the record's eye and up with the nebula's data as it is in
// frame N; so the image is a function of the record and of frame N, not of history.

// The camera of one frame, as the main camera draws it (OffscreenRenderer::setCamera).
struct LodCamera {
    glm::dvec3 eye{0.0};
    glm::dvec3 forward{0.0, 1.0, 0.0};  // unit
    glm::dvec3 up{0.0, 0.0, 1.0};       // unit, orthogonal to forward
    double fovYDeg = 50.0;
    double aspect = 1.0;            // width / height
    double orthoHeight = 0.0;       // > 0: orthographic, this tall (world units)
    double viewportHeightPx = 1.0;  // the height the frame is drawn at (render size)
    // Fisheye or equirectangular (fovYDeg, aspect and orthoHeight then unused): a nebula's
    // footprint is the projection's own local scale at its direction (immersiveFocalPx).
    ImmersiveProjection projection;
    double viewportWidthPx = 1.0;
};

// The pixels per radian a non-planar projection gives a small object at eye-frame direction
// `eyeDir`: the larger of its two local scales (Projection.h pixelsPerRadian), so a nebula near a
// fisheye's rim, stretched tangentially, is judged by the larger extent it covers there.
double immersiveFocalPx(const ImmersiveProjection& projection, const glm::dvec3& eyeDir,
                        double widthPx, double heightPx);

// A nebula as the LOD policy sees it: the sphere holding its non-zero voxels.
struct LodSphere {
    glm::dvec3 centre{0.0};
    double radius = 1.0;
};

// Whether the sphere may be seen by `camera`: it reaches inside the frustum's four side planes
// and in front of the eye (the far plane, at 1e7 world units, is left out). Conservative near
// the frustum's edges and corners (a sphere just outside a corner counts as visible).
bool sphereInView(const LodCamera& camera, const LodSphere& sphere);

// The views of every nebula from `camera`, with version 0 (see above).
std::vector<ImpostorView> viewsFrom(const LodCamera& camera, const std::vector<LodSphere>& nebulae);

// The replay itself. Keeps the state of the last frame decided, so that frames asked for in
// increasing order cost one decision each; a frame before it starts again from frame 0.
class ImpostorReplay {
public:
    using CameraOfFrame = std::function<LodCamera(int64_t frame)>;

    ImpostorReplay(const LodSettings& lod, std::vector<LodSphere> nebulae)
        : _policy(lod), _nebulae(std::move(nebulae))
    {
    }

    // Decides frames up to `frame` (>= 0) along cameraOf and returns frame's decisions; the
    // states (weights and records) and views are then those of `frame`.
    const std::vector<LodDecision>& decide(int64_t frame, const CameraOfFrame& cameraOf);

    const std::vector<NebulaLodState>& states() const { return _states; }
    const std::vector<ImpostorView>& views() const { return _views; }
    // How many frames have been decided since construction (a measure of the replay's work).
    int64_t framesDecided() const { return _framesDecided; }

private:
    ImpostorPolicy _policy;
    std::vector<LodSphere> _nebulae;
    std::vector<NebulaLodState> _states;
    std::vector<ImpostorView> _views;
    std::vector<LodDecision> _decisions;
    int64_t _last = -1;  // the frame the state is of; -1: fresh
    int64_t _framesDecided = 0;
};

}  // namespace nebula
