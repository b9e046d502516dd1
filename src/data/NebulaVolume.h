#pragma once
// A nebula's volume data: channels at several resolutions (a mip pyramid, finest first).

#include <string>
#include <vector>

#include "data/Grid3.h"

namespace nebula {

struct VolumeLevel {
    GridF density;   // rho: relative dust/gas density, >= 0 (1 ~ densest typical gas)
    GridF emission;  // e: ionised-gas emissivity, >= 0
    // e_O3: [OIII] 500.7 nm emissivity, >= 0, same shape as emission; empty when the volume
    // has no such channel (nebula files of format version 1, or prep with --no-oiii).
    GridF oiii;
    bool hasOiii() const { return !oiii.empty(); }
    int resolution() const { return density.nx(); }
};

class NebulaVolume {
public:
    // Levels finest first; each half the resolution of the one before.
    std::vector<VolumeLevel> levels;

    const VolumeLevel& finest() const { return levels.front(); }
    // The finest level whose resolution is <= maxResolution (the coarsest if none is).
    const VolumeLevel& levelAtMost(int maxResolution) const;
};

// Builds levels finest/2, finest/4, ... down to minResolution by 2x box filtering (of every
// channel the finest level has, oiii included when present).
void buildMipPyramid(NebulaVolume& volume, int minResolution = 16);

}  // namespace nebula
