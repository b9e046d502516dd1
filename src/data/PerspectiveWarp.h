#pragma once
// The photo fit's orthographic view made consistent with the render's perspective one
// (issue 19).
//
// The fit (data/PhotoReconstruction.h) matches the photograph by an orthographic view of the
// cube along -z, one column of voxels per pixel. `nebula render` looks from the Sun in
// perspective: the camera is at the Sun, the cube's centre at the catalogue's distance with its
// +z toward the Sun (scene/NebulaPlacement.h rotationFacingTheSun), the field the cube's
// mid-plane (fov 2 atan(sizePc / 2 distancePc), as data/PhotoField.h maps the photograph).
// With D = distancePc / sizePc (cube edges) and z the offset from the centre toward the camera,
// the ray of the pixel at mid-plane offset a crosses the slice z at lateral offset a (D - z) / D:
// a volume with depth shows its near part larger and its far part smaller than the fit
// assumed. NGC 7000 (a 41.6 pc cube at 795 pc, D = 19.1) with its slab up to +-0.45 edges deep
// moved its edges by up to 0.012 edges, 1.5 px at 128^2 and 3 at 256^2.
//
// perspectiveWarp resamples the volume so that the perspective ray of each pixel crosses exactly
// the voxels the fit's column of that pixel holds, in the same order:
//   warped(x, y, z) = fitted(x D / (D - z), y D / (D - z), z)
// (x, y, z offsets from the cube's centre in edges; 0 outside the cube). Each slice z is a slice
// of voxel centres, so only x and y are interpolated, by Lanczos-3 (separable, 6 taps an axis,
// clamped to the edge inside the cube as the renderer samples). Not trilinearly: the render
// samples the warped volume trilinearly once more, and a trilinear warp's second blur cost more
// SSIM than perspective did (M16 0.979 -> 0.966, M17 0.986 -> 0.978 at 128^2, where the warp
// moves nothing by more than 0.3 px; NGC 7000 gained only 0.915 -> 0.923). Lanczos rings: what
// is below 0 is set to 0 and the slice scaled back to the sum the interpolation gave (clamping
// alone added 1.2 % to M17's dust and [OIII] and 0.7 % to its blue flux).
// What it leaves:
// - Path length. A perspective ray crosses a slice of thickness dz over dz / cos(theta), tan
//   theta = |a| / D; every optical depth and emission integral along the ray grows by that
//   factor. At NGC 7000's D, 1/cos - 1 is 3.4e-4 at a face's edge and 6.9e-4 at its corner
//   (theta 1.5 and 2.1 deg): not corrected, far below the fit's own front-view error (~1 %).
// - Detail near the voxel grid's Nyquist frequency (the fit's turbulence reaches it): no
//   interpolator keeps it through a fractional shift, so a column's sum along the ray is
//   no longer exactly the fitted one there.
// - The far part of a column at the face's edge: the perspective ray of an edge pixel leaves the
//   cube's side before its far face (x (D - z) / D > 1/2 for z < 0), so what the fit put there
//   is not seen by any ray. The photograph's field fades to 0 over its outer tenth
//   (PhotoField.h edgeFade), so this is empty in practice.
// - The stars (texture space) stay where they are, so the dust around them moves by up to
//   |z| |x| / D (0.012 edges for NGC 7000).
// Pure: no GL.

#include "data/NebulaVolume.h"

namespace nebula {

// The warp above for a viewer viewDistanceEdges (D) from the cube's centre on its +z side.
// Throws std::invalid_argument unless D > 1/2 (the viewer outside the cube) and finite.
GridF perspectiveWarp(const GridF& fitted, double viewDistanceEdges);

// Every channel of the level (density, emission, [OIII]); its stored star columns, valid for
// the fitted density only, are dropped (the renderer sweeps the warped one).
VolumeLevel perspectiveWarp(const VolumeLevel& fitted, double viewDistanceEdges);

}  // namespace nebula
