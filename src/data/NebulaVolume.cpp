#include "data/NebulaVolume.h"

#include <stdexcept>
#include <utility>

namespace nebula {

const VolumeLevel& NebulaVolume::levelAtMost(int maxResolution) const
{
    if (levels.empty()) throw std::logic_error("NebulaVolume::levelAtMost: volume has no levels");
    // Levels are finest first, so the first one that fits is the finest that fits.
    for (const VolumeLevel& level : levels) {
        if (level.resolution() <= maxResolution) return level;
    }
    return levels.back();
}

void buildMipPyramid(NebulaVolume& volume, int minResolution)
{
    if (volume.levels.empty()) {
        throw std::invalid_argument("buildMipPyramid: levels[0] (the finest level) must be given");
    }
    if (minResolution < 1) {
        throw std::invalid_argument("buildMipPyramid: minResolution must be >= 1");
    }
    // Rebuild from the finest level so calling this twice gives the same pyramid.
    volume.levels.resize(1);
    for (;;) {
        const VolumeLevel& last = volume.levels.back();
        const GridF& d = last.density;
        // Stop where the next level would be too small, or where a dimension is odd and cannot
        // be halved exactly (a 2x box filter across a half voxel would shift the volume).
        if (d.nx() / 2 < minResolution || d.nx() % 2 || d.ny() % 2 || d.nz() % 2) break;
        VolumeLevel next;
        next.density = downsample2x(last.density);
        next.emission = downsample2x(last.emission);
        if (last.hasOiii()) next.oiii = downsample2x(last.oiii);
        volume.levels.push_back(std::move(next));
    }
}

}  // namespace nebula
