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
#include <vector>

#include <glm/vec3.hpp>

#include "scene/LodSettings.h"

namespace nebula {

enum class LodMode { Full, CrossFade, Impostor };

// One nebula seen by one camera in one frame; positions in any one frame of reference.
struct ImpostorView {
    glm::dvec3 eye{0.0};
    glm::dvec3 centre{0.0};
    double radius = 1.0;    // of the sphere holding the nebula's non-zero voxels
    double focalPx = 1.0;   // viewport height / (2 tan(fov_y / 2)): pixels per unit of tangent
    bool visible = true;    // intersects the view frustum
    uint64_t version = 0;   // changes whenever the nebula's parameters or time step change
};

// What an impostor was made from.
struct ImpostorRecord {
    bool made = false;
    glm::dvec3 direction{0.0};  // unit, eye -> centre
    double distance = 0.0;
    uint64_t version = 0;
    int64_t frame = 0;          // the frame it was made in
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
bool impostorIsStale(const ImpostorRecord& record, const ImpostorView& view, const LodSettings& lod);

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

}  // namespace nebula
