#pragma once
// A synthetic Milky Way written as a star octree (StarOctreeFile.h): `nebula stars galaxy`.
// Not a model to do astronomy with; a sky of the right shape and the right mix of stars to test
// streaming 10^8 stars. The model (docs/stars-octree.md says the same):
//  - Geometry (galactocentric, then galactic Cartesian about the Sun, then ICRS by the IAU
//    rotation, physics/coordinates.h): the Sun 8.2 kpc from the centre (Bland-Hawthorn & Gerhard
//    2016, ARA&A 54, 529: R0 = 8.2 +- 0.1 kpc) and 20 pc above the plane (Bennett & Bovy 2019,
//    MNRAS 482, 1417: 20.8 pc).
//  - Thin disc: density exp(-R / 2.6 kpc) exp(-|z| / 300 pc) (the same review: scale length
//    2.6 +- 0.5 kpc, thin-disc scale height ~300 pc), truncated at R = 15 kpc, |z| = 3 kpc.
//  - Bulge: 15 % of the stars, density exp(-m / 350 pc), m^2 = x^2 + y^2 + (z / 0.5)^2 (an oblate
//    exponential spheroid; the real bulge is a bar, left out), truncated at m = 3 kpc.
//  - Luminosity function (absolute V): Bahcall & Soneira 1980 (ApJS 44, 73, eq. 2 and table 1),
//    phi(M) = n* 10^(beta M) / [1 + 10^(-(alpha - beta) delta (M - M*))]^(1/delta), M* = +1.28,
//    alpha = 0.74, beta = 0.04, 1/delta = 3.40, for -6 <= M_V <= +15, flat from +15 to +16.5;
//    the same at every place in the disc (no age or metallicity gradient). The bulge, old, has no
//    stars brighter than M_V = -2.
//  - Colours (B-V), roughly by luminosity class: giants with a fraction of the stars between
//    M_V = -3 and +3.5 in the disc (0.6 at the red clump's M_V ~ +1, falling to 0 at +3.5; every
//    star brighter than the bulge's turn-off at M_V = +4), with B-V from 0.9 (clump) reddening
//    to 1.6 at M_V = -3; 30 % of the disc's supergiants (M_V < -4) red (B-V 1.6); every other star
//    on the main sequence, B-V(M_V) from Pecaut & Mamajek 2013 (ApJS 208, 9, table 5) in steps;
//    0.04 mag of gaussian scatter.
// Extinction is not modelled: every star is as bright as its distance alone makes it.
//
// Determinism: star i comes from its own SplitMix64 stream seeded by (seed, i): the file is the
// same bits for the same seed, count and capacity, however it was written.
//
// Memory: stars are generated in chunks and spilled to one temporary file per spatial cell
// (the 8^cellDepth cubes of the root, 28 bytes a star) beside the output, keeping only each
// cell's brightest capacity * cellDepth stars in memory (the only ones the levels above the cells
// can take); then the levels above the cells are written, then each cell's subtree from its
// spill. Peak memory: those candidates plus one cell's stars (40 bytes each, twice while its
// subtree is split), not the whole galaxy; writeSyntheticGalaxy reports the peak it saw.

#include <cstdint>
#include <functional>
#include <string>

#include "data/StarOctreeFile.h"

namespace nebula {

struct GalaxyModel {
    double sunDistancePc = 8200.0;
    double sunHeightPc = 20.0;
    double discScaleLengthPc = 2600.0;
    double discScaleHeightPc = 300.0;
    double discMaxRadiusPc = 15000.0;
    double discMaxHeightPc = 3000.0;
    double bulgeFraction = 0.15;
    double bulgeScalePc = 350.0;
    double bulgeAxisRatio = 0.5;
    double bulgeMaxRadiusPc = 3000.0;
};

// Star `index` of the galaxy of `seed`: ICRS position from the Sun, absolute V, B-V.
StarOctreeInputStar syntheticGalaxyStar(const GalaxyModel& model, uint64_t seed, uint64_t index);

// The luminosity function's cumulative fraction of stars brighter than M_V (disc), for tests.
double galaxyLuminosityCdf(double absMag);

// The root cube of the galaxy's octree: about the galactic centre, holding the whole model.
void galaxyRootCube(const GalaxyModel& model, glm::dvec3& centre, double& halfSize);

struct GalaxyWriteOptions {
    uint64_t count = 1000000;
    uint64_t seed = 1;
    uint32_t capacity = 4096;
    int cellDepth = 3;  // 8^3 spill cells
    // (phase 1 generating or 2 writing, done, total) now and then, from the calling thread.
    std::function<void(int phase, uint64_t done, uint64_t total)> progress;
};

struct GalaxyWriteStats {
    uint64_t stars = 0;
    uint64_t nodes = 0;
    uint64_t fileBytes = 0;
    uint64_t largestCellStars = 0;
    uint64_t peakResidentBytes = 0;  // the process's peak resident set (getrusage), all of it
};

// Writes the galaxy to `path` atomically (temporary + rename); the spill files are removed
// whatever happens (and an interrupted run's are swept by the next, removeStaleTemporaries).
// Throws InputError when the output or the spill files cannot be written.
GalaxyWriteStats writeSyntheticGalaxy(const std::string& path, const GalaxyModel& model,
                                      const GalaxyWriteOptions& options);

}  // namespace nebula
