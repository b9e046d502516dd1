#pragma once
// `nebula prep`'s processing: a scalar density volume (and optionally an emission volume) from
// simulation data, made into the channels and mip pyramid of a nebula file. In order:
//
//  1. anti-alias: when the cube is coarser than the input, a Gaussian of sigma = 0.5 x (input
//     voxels per output voxel) on the input, so the resampling does not alias;
//  2. resample to a cube of n^3 voxels (n a power of two, 16..512; default the next power of
//     two >= the largest input dimension, capped at 256), trilinear; voxels are taken to be
//     cubes, so a non-cubic input keeps its aspect: its box is centred in the cube along its
//     longest axis and the rest of the cube is padded with zeros;
//  3. low-pass: an optional separable Gaussian of sigma in output voxels;
//  4. normalise: density scaled so its 99.5th percentile of positive voxels is 1 (or its
//     maximum, or not at all); a given emission volume is scaled the same way by its own;
//  5. edge fade: every channel times a smoothstep from 0 at the box faces to 1 at `edgeFade`
//     of the cube edge inside them, per axis, so the outermost voxels are exactly 0 and no
//     hard face can show (the renderer relies on that);
//  6. emission, when none was given: e = rho^2 (within an ionised radius of the star, when
//     one is set) and the [OIII] channel e_O3 = e w(r): both formulas in IonizedEmission.h;
//  7. the mip pyramid down to 16^3 (buildMipPyramid).
//
// Distances (radii, the fade) are fractions of the cube edge; the star's position is given as
// fractions of the input's extent along x, y, z (0.5, 0.5, 0.5 is the centre of the data).

#include <array>
#include <functional>
#include <string>

#include "data/IonizedEmission.h"
#include "data/NebulaVolume.h"

namespace nebula {

enum class Normalization { Percentile, Max, None };

struct PrepParams {
    int resolution = 0;         // 0: next power of two >= the largest input dim, 16..256
    bool antiAlias = true;      // step 1
    double lowpassSigma = 0.0;  // step 3, output voxels; 0: none
    Normalization normalization = Normalization::Percentile;
    double percentile = 99.5;  // for Normalization::Percentile, (0, 100]
    // > 0: this factor instead of the normalisation's own (a time series applies step 0's to
    // every step, so brightness changes over time stay real).
    double densityScale = 0.0;
    double emissionScale = 0.0;
    double edgeFade = 0.08;                       // fraction of the cube edge, [0, 0.5)
    std::array<double, 3> star{{0.5, 0.5, 0.5}};  // fractions of the input extent
    double ionizedRadius = 0.0;  // fraction of the cube edge; 0: ionised everywhere
    bool oiii = true;
    double oiiiRadius = kDefaultOiiiRadius;  // fraction of the cube edge, > 0
};

struct PrepInput {
    GridF density;   // >= 0, finite (checkImportValues)
    GridF emission;  // empty: derived from density; else the same dims as density
};

// What prepareVolume did, for the provenance and the progress output.
struct PrepReport {
    int resolution = 0;
    double antiAliasSigma = 0.0;  // input voxels; 0 when none
    double densityScale = 1.0;    // the factor normalisation applied
    double emissionScale = 1.0;
    bool emissionDerived = false;
};

// Called before each step with its name, the number of steps done and their total.
using PrepProgress = std::function<void(const std::string& step, int done, int total)>;

// Throws std::invalid_argument for bad parameters or a density that is 0 everywhere.
NebulaVolume prepareVolume(PrepInput input, const PrepParams& params,
                           const PrepProgress& progress = {}, PrepReport* report = nullptr);

// The steps, exposed for tests.
int defaultPrepResolution(int nx, int ny, int nz);
void checkPrepParams(const PrepParams& params);

// Where the input's box lies in the cube, per axis (x, y, z), in fractions of the cube edge.
struct CubePlacement {
    std::array<double, 3> lo{{0, 0, 0}}, hi{{1, 1, 1}};
};
CubePlacement placeInCube(int nx, int ny, int nz);

GridF resampleToCube(const GridF& input, int n);
// Separable Gaussian, sigma in voxels, kernel truncated at 3 sigma and normalised; borders
// mirrored (half-sample symmetric), which keeps the total exactly (up to rounding).
void gaussianLowpass(GridF& grid, double sigma);
// The p-th percentile (0 < p <= 100) of the positive voxels; 0 when there are none.
float percentileOfPositive(const GridF& grid, double p);
void applyEdgeFade(GridF& grid, const CubePlacement& box, double edgeFade);
GridF emissionFromDensity(const GridF& density, const std::array<double, 3>& starInCube,
                          double ionizedRadius);
GridF oiiiFromEmission(const GridF& emission, const std::array<double, 3>& starInCube,
                       double oiiiRadius);

}  // namespace nebula
