#pragma once
// The files one frame of a render becomes: one image, or with [camera] stereo (scene/Stereo.h)
// a left/right pair joined side by side or top over bottom, or written as two sequences.

#include <optional>
#include <string>
#include <vector>

#include "render/core/FrameImages.h"
#include "scene/Scene.h"
#include "scene/Stereo.h"

namespace nebula {

// One sequence of files a render writes: STEM_NNNN.EXT images of width x height, seen by `eye`
// (nullopt: the scene's camera, or both eyes joined).
struct FrameOutput {
    std::string stem;
    int width = 0;
    int height = 0;
    std::optional<EyeSide> eye;
};

// `stem`'s sequence without stereo; side_by_side twice the width, top_bottom twice the height;
// separate: STEM-left and STEM-right.
std::vector<FrameOutput> frameOutputsOf(const std::string& stem, const Scene& scene);

// The pair as one image (side_by_side: left | right; top_bottom: left over right). Both eyes
// must be of one size.
FrameImages joinStereoPair(const FrameImages& left, const FrameImages& right, StereoLayout layout);

}  // namespace nebula
