#pragma once
// "Save scene" of `nebula view` (issue 18): the scene file the window was opened on, rewritten
// with what was changed there, so that `nebula render` of the saved file draws what the window
// showed. Only keys whose values the window changed are written (a value the loader derived,
// from the catalogue or a photograph fit, stays derived); the camera is the window's, as a
// still [camera] (a [flight] is dropped: the saved view is one frame). Comments and key order
// of the original are not kept (the file is written from its parsed tree, a header comment
// says where it came from).

#include <string>

#include "scene/CameraPath.h"
#include "scene/Scene.h"

namespace nebula {

struct SavedView {
    CameraPose pose;
    double fovDegrees = 45.0;
    std::string note;  // a comment line for the header ("saved by nebula view ..."), "" = none
};

// `sourceText`: the text `original` was loaded from (its sourcePath names it in messages).
// `edited`: the same scene with the window's changes ([render] exposure, tone_map, opacity,
// steps, resolution_scale, band_exposure, the histogram_* keys, width, height; per nebula the
// [nebula.dust] and [nebula.emission] values and each [[nebula.star]]'s luminosity, temperature and
// offset; the [lod] thresholds, impostor size, refresh rules and budget). `targetFolder`: where the
// text will be written; paths in the file (keys whose unit is "path") are made absolute when it is
// not the original's folder, so they still resolve. Throws InputError when the source text is not
// TOML (it loaded once, so only if it changed).
std::string savedSceneText(const std::string& sourceText, const Scene& original,
                           const Scene& edited, const SavedView& view,
                           const std::string& targetFolder);

}  // namespace nebula
