#pragma once
// The [lod] table: when a nebula is ray-cast in full and when it is drawn as an impostor (a small
// HDR image of a coarse level on a camera-facing quad), and how often impostors are re-made.
// Plain values; ImpostorPolicy (same folder) turns them into per-frame decisions.

namespace nebula {

struct LodSettings {
    bool present = false;  // the file has a [lod] table; without one every nebula is ray-cast
    bool enabled = true;   // false: every nebula ray-cast in full, as without [lod]
    // Sizes are the projected diameter, in pixels, of the sphere holding the nebula's non-zero
    // voxels (data/VolumeBounds.h).
    double impostorBelowPx = 48.0;  // a shrinking nebula is all impostor below this size
    double fadePx = 32.0;           // .. and cross-fades into full ray casting over this range
    double hysteresisPx = 8.0;      // a growing nebula follows the same fade this much later
    int impostorSize = 64;          // texels per edge of the impostor images
    int impostorLevel = 32;         // voxels per edge of the level the impostor ray-casts
    double refreshAngleDeg = 1.0;   // re-made when the direction to the nebula turned this much
    double refreshDistanceFraction = 0.05;  // .. or its distance changed by this fraction
    int refreshesPerFrame = 8;              // re-makes per frame and camera, oldest first
    // Full-resolution data (render/lod/FullResolutionResidency.h): prepared in the background for a
    // nebula within preloadPx of impostorBelowPx, resident on the GPU for at most this many
    // MiB over all nebulae, the least recently needed dropped first.
    double fullResolutionBudgetMib = 1024.0;
    double preloadPx = 16.0;
};

}  // namespace nebula
