#include "app/StereoFrames.h"

#include <algorithm>
#include <stdexcept>

namespace nebula {

std::vector<FrameOutput> frameOutputsOf(const std::string& stem, const Scene& scene)
{
    const int w = scene.render.width, h = scene.render.height;
    switch (stereoLayoutOf(scene.camera.stereo)) {
        case StereoLayout::Off:
            return {{stem, w, h, std::nullopt}};
        case StereoLayout::SideBySide:
            return {{stem, 2 * w, h, std::nullopt}};
        case StereoLayout::TopBottom:
            return {{stem, w, 2 * h, std::nullopt}};
        case StereoLayout::Separate:
            return {{stem + "-left", w, h, EyeSide::Left}, {stem + "-right", w, h, EyeSide::Right}};
    }
    return {};
}

namespace {

// a and b (width x height, RGBA, top row first) side by side or a over b.
template <class Image>
Image joinImages(const Image& a, const Image& b, bool sideBySide)
{
    Image joined;
    joined.width = sideBySide ? 2 * a.width : a.width;
    joined.height = sideBySide ? a.height : 2 * a.height;
    joined.rgba.resize(size_t(joined.width) * joined.height * 4);
    const size_t row = size_t(a.width) * 4;
    for (int y = 0; y < a.height; ++y) {
        auto out = joined.rgba.begin() + long(y) * long(joined.width) * 4;
        std::copy_n(a.rgba.begin() + long(y * row), row, out);
        if (sideBySide)
            std::copy_n(b.rgba.begin() + long(y * row), row, out + long(row));
        else
            std::copy_n(b.rgba.begin() + long(y * row), row, out + long(size_t(a.height) * row));
    }
    return joined;
}

}  // namespace

FrameImages joinStereoPair(const FrameImages& left, const FrameImages& right, StereoLayout layout)
{
    if (left.hdr.width != right.hdr.width || left.hdr.height != right.hdr.height ||
        left.ldr.width != right.ldr.width || left.ldr.height != right.ldr.height)
        throw std::logic_error("joinStereoPair: the eyes differ in size");
    if (layout != StereoLayout::SideBySide && layout != StereoLayout::TopBottom)
        throw std::logic_error("joinStereoPair: not a joined layout");
    const bool sideBySide = layout == StereoLayout::SideBySide;
    return FrameImages{joinImages(left.hdr, right.hdr, sideBySide),
                       joinImages(left.ldr, right.ldr, sideBySide)};
}

}  // namespace nebula
