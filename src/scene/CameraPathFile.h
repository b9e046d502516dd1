#pragma once
// A per-frame camera file: one CSV row per frame, what `nebula flight export` writes and a scene's
// [flight] camera_file plays back (so a path recorded elsewhere, by the viewer or another tool,
// renders as a flight). Columns, in pc and degrees, the scene's frame (coordinates.h):
//   time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg
//   [,exposure_stops[,overlay_opacity]]
// (both optional, and a field of them may be empty: exposure_stops is the frame's exposure,
// replacing [render] exposure on playback; overlay_opacity the [overlay]'s strength, 0..1, as a
// flight's keys give it; the scene clock of time-evolving nebulae is the playing scene's [clock]).
// Lines starting with '#' are comments. Numbers are written with 17 significant digits, so a
// path exported and played back gives bitwise the same cameras.

#include <string>
#include <vector>

#include "scene/Flight.h"

namespace nebula {

struct CameraPathReadResult {
    std::vector<CameraSample> samples;
    std::string error;  // "file:line: what was expected"; empty on success
    bool ok() const { return error.empty(); }
};

// Every row must be whole and sound (a camera path with a hole in it is refused, not patched):
// finite numbers, times strictly increasing, forward and up non-zero and not parallel (both
// are normalised, up made orthogonal to forward), fov in [0.01, 179] degrees; at least one row.
CameraPathReadResult readCameraPathFile(const std::string& path);

// Written atomically by the caller's writer; here only the text.
std::string cameraPathText(const std::vector<CameraSample>& samples, const std::string& comment);

}  // namespace nebula
