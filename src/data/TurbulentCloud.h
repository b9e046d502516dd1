#pragma once
// A turbulent molecular cloud on a cube grid: a Gaussian random field with a power-law
// spectrum made by Fourier synthesis, turned log-normal (the density of isothermal supersonic
// turbulence, HiiRegionModel.h (H7)), inside a soft spherical envelope. Deterministic by seed on
// every machine: integer hashing for the random phases, our own FFT with twiddles from
// DeterministicMath.h, no <random> distributions and no libm transcendentals.

#include <cstdint>

#include "data/Grid3.h"

namespace nebula {

// g(x) = Re sum_k A(|k|) exp(i (2 pi k.x + phi_k)) over integer wave vectors 0 < |k| <= n/2
// (cycles per cube edge), A = |k|^(-beta/2), so the power spectrum is P(k) ~ k^-beta (3D; the
// power per unit |k| goes as k^(2 - beta)). Each phase phi_k is a hash of (seed, k), so the same
// wave vector has the same phase at every resolution: a coarse grid holds the same large
// scales as a fine one. Scaled to unit variance (the expected variance, sum A^2 / 2, over the
// modes the grid holds); zero mean over the grid. Periodic across the cube.
GridF gaussianRandomField(uint32_t seed, int resolution, double spectralSlope);

struct TurbulentCloudParams {
    uint32_t seed = 1;
    int resolution = 128;               // a power of two, 16..512
    double sigmaLn = 1.0;               // sigma_s of ln(n / n0)
    double spectralSlope = 11.0 / 3.0;  // beta of ln(n / n0): 11/3 is Kolmogorov
    double cloudRadius = 0.48;          // envelope's outer edge, fraction of the cube edge
    double densityCeiling = 50.0;       // soft cap of n / n0 (see turbulentCloud)
};

// n / n0 at voxel centres: L(x) E(r) F(x), with L = exp(sigma g - sigma^2 / 2) softly capped at
// densityCeiling (u / sqrt(1 + (u / cap)^2): rarer than 1e-4 of voxels at sigma ~1.1, and a
// half-float-safe emission u^2) and rescaled to mean exactly 1 over the cube; E = 1 -
// smoothstep(0.7 R_c, R_c, r) the cloud's envelope around the centre; F the face fade (0 with
// zero slope on every face, so no box edge shows).
GridF turbulentCloud(const TurbulentCloudParams& params);

// The face fade F: prod over axes of smoothstep(0, 0.1, distance to the nearer face)^2.
double cloudFaceFade(double x, double y, double z);

}  // namespace nebula
