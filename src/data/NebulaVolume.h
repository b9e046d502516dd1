#pragma once
// A nebula's volume data: channels at several resolutions (a mip pyramid, finest first).

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "data/Grid3.h"

namespace nebula {

// The optical column from one star to every voxel centre of a level: the integral of rho ds
// (ds in cube edges), what the star light's optical depth is proportional to whatever the dust
// (physics/star_transmittance.h opticalColumnSweep). nebula prep stores it for a scene's stars
// so that the renderer need not sweep the star light when it loads the file; the renderer uses
// it only for a star at this position and when the method is the sweep it would run.
struct StoredStarColumn {
    glm::dvec3 positionTex{0.5};  // the star, unit-cube coordinates of the nebula
    std::string method;           // physics/illumination.h opticalDepthSweepMethod
    GridF column;                 // same shape as the level's density, >= 0
};

struct VolumeLevel {
    GridF density;   // rho: relative dust/gas density, >= 0 (1 ~ densest typical gas)
    GridF emission;  // e: ionised-gas emissivity, >= 0
    // e_O3: [OIII] 500.7 nm emissivity, >= 0, same shape as emission; empty when the volume
    // has no such channel (nebula files of format version 1, or prep with --no-oiii).
    GridF oiii;
    // Stored star light (nebula files made with nebula prep --scene); empty: swept at load.
    // Valid for this density only: a level made by filtering another has none.
    std::vector<StoredStarColumn> starColumns;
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
