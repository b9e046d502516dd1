#pragma once
// Brute-force Monte-Carlo volumetric path tracer: the project's ground truth for scattered
// starlight with all orders of scattering, against which the reflection model
// (reflection_optics.h, with its in-cell multiple scattering from the table) is measured.
//
// The medium is the one of reflection_optics.h, per band b separately (per cube edge):
//   sigma_t,b = densityScale rho A_b/A_V / a,   sigma_s,b = a sigma_t,b,   phase p_HG(g_b).
// Light comes only from point stars, by next-event estimation at every scattering vertex;
// emission (e_Ha, e_O3) is not traced, the images are the scattered light alone. Radiance is
// in the units of the reflection integrator: L_sun pc^-2 sr^-1 times 2^bandExposure (optical
// depths in cube edges, only the 1/r^2 of eq. 2.6 sees parsecs). Physics runs in texture space,
// so worldFromTexture should be a similarity (rotation, uniform scale, translation) for angles
// to be physical; the reflection integrator makes the same choice.
//
// Determinism: every path has its own xoshiro256** generator seeded by SplitMix64 from (seed,
// pixel, band, path index), so images are bitwise identical for any thread count, and a render
// with maxOrder = 1 is exactly the first-order part of the same render with maxOrder = 0.

#include <cstdint>
#include <functional>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "physics/illumination.h"
#include "physics/reference_integrator.h"
#include "physics/reflection_optics.h"

namespace nebula {

// The density as the tracer needs it: point values for delta tracking, exact line integrals for
// the transmittance toward a star, a majorant, and the r clamp of eq. 2.6.
struct PathTracerMedium {
    std::function<double(const glm::dvec3& uvw)> density;  // rho; 0 outside the unit cube
    std::function<double(const glm::dvec3& a, const glm::dvec3& b)> densityLineIntegral;
    double maxDensity = 0.0;  // >= density everywhere (the delta-tracking majorant)
    double rMinTex = 0.0;     // lower clamp on r, cube edges
};

// Trilinear clamp-to-edge density of a grid (illumination.h), its exact line integral, the
// largest grid value (trilinear values never exceed it) and r_min = half a voxel.
// Non-owning: the grid must outlive the medium.
PathTracerMedium gridMedium(const DensityGridView& grid);

struct PathTracerVolume {
    PathTracerMedium medium;
    glm::dmat4 worldFromTexture{1.0};
    double sizePc = 1.0;                  // parsecs per cube edge
    ReflectionEmissionOptics optics;      // densityScale, albedo, g, R_V, bandExposure are used
    std::vector<IlluminatingStar> stars;  // any number; outside the cube is fine
};

struct PathTracerOptions {
    int samplesPerPixel = 64;  // paths per pixel and band
    uint64_t seed = 1;
    int maxOrder = 0;  // 0: all orders; k > 0: light scattered at most k times
    int threads = 0;   // <= 0: std::thread::hardware_concurrency()
};

// Mean and 1-sigma Monte-Carlo error of the mean, per band (from the spread of the samples).
struct RadianceEstimate {
    glm::dvec3 mean{0.0};
    glm::dvec3 standardError{0.0};
    glm::dvec3 transmittance{1.0};  // of the camera ray through the cube, exact
};

// `samples` paths per band along the world-space ray origin + t unitDir; the generators are
// seeded from (seed, stream, band, path). renderPathTraced uses stream = row * width + column.
RadianceEstimate pathTraceRay(const PathTracerVolume& volume, const glm::dvec3& origin,
                              const glm::dvec3& unitDir, int samples, uint64_t seed,
                              uint64_t stream, int maxOrder);

// The image over black; RGB = bands (R, V, B), alpha = 1 - mean transmittance of the camera
// ray (exact). standardErrorRgb, if given, receives width * height * 3 errors (top row first).
HdrImage renderPathTraced(const PathTracerVolume& volume, const PinholeCamera& camera,
                          const PathTracerOptions& options,
                          std::vector<float>* standardErrorRgb = nullptr);

}  // namespace nebula
