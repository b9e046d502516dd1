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

// Copies a (w x h, `channels` per pixel, top row first) into out at column x0, row y0.
template <class T>
void blit(const std::vector<T>& a, int w, int h, int channels, std::vector<T>& out, int outWidth,
          int x0, int y0)
{
    for (int row = 0; row < h; ++row)
        std::copy_n(a.begin() + size_t(row) * w * channels, size_t(w) * channels,
                    out.begin() + (size_t(y0 + row) * outWidth + x0) * channels);
}

}  // namespace

FrameImages joinStereoPair(const FrameImages& left, const FrameImages& right, StereoLayout layout)
{
    if (left.hdr.width != right.hdr.width || left.hdr.height != right.hdr.height ||
        left.ldr.width != right.ldr.width || left.ldr.height != right.ldr.height)
        throw std::logic_error("joinStereoPair: the eyes differ in size");
    const bool sideBySide = layout == StereoLayout::SideBySide;
    if (!sideBySide && layout != StereoLayout::TopBottom)
        throw std::logic_error("joinStereoPair: not a joined layout");
    FrameImages joined;
    const int w = left.hdr.width, h = left.hdr.height;
    const int dx = sideBySide ? w : 0, dy = sideBySide ? 0 : h;
    joined.hdr.width = w + dx;
    joined.hdr.height = h + dy;
    joined.hdr.rgba.resize(size_t(joined.hdr.width) * joined.hdr.height * 4);
    blit(left.hdr.rgba, w, h, 4, joined.hdr.rgba, joined.hdr.width, 0, 0);
    blit(right.hdr.rgba, w, h, 4, joined.hdr.rgba, joined.hdr.width, dx, dy);
    const int lw = left.ldr.width, lh = left.ldr.height;
    const int ldx = sideBySide ? lw : 0, ldy = sideBySide ? 0 : lh;
    joined.ldr.width = lw + ldx;
    joined.ldr.height = lh + ldy;
    joined.ldr.rgba.resize(size_t(joined.ldr.width) * joined.ldr.height * 4);
    blit(left.ldr.rgba, lw, lh, 4, joined.ldr.rgba, joined.ldr.width, 0, 0);
    blit(right.ldr.rgba, lw, lh, 4, joined.ldr.rgba, joined.ldr.width, ldx, ldy);
    return joined;
}

}  // namespace nebula
