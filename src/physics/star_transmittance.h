#pragma once
// The part of eq. 2.6 that depends on the dust: how much of a star's light reaches every voxel
// centre. Stored as the V-band optical depth from the star, tau_opt,V (illumination.h sweep);
// every band's transmittance follows from it, T_b = exp(-tau_opt,V * A_b / A_V) (extinction.h:
// bands differ only by the factor A_b / A_V). The ray caster keeps tau in the volume texture's
// fourth channel (one channel per star instead of three), interpolates it trilinearly and takes
// the exponentials per sample; Phi / (4 pi r^2) is applied analytically (reflection_optics.h),
// so a star's luminosity changes without a recomputation and its 1 / r^2 peak is not smeared.

#include <cmath>
#include <glm/vec3.hpp>
#include <vector>

#include "physics/illumination.h"

namespace nebula {

struct StarTransmittanceField {
    int nx = 0, ny = 0, nz = 0;
    std::vector<float> opticalDepthV;    // tau_opt,V per voxel, x fastest
    glm::dvec3 relativeExtinction{1.0};  // A_b / A_V, render order (R, V, B)

    float tauAt(int x, int y, int z) const { return opticalDepthV[(size_t(z) * ny + y) * nx + x]; }
    // Per-band transmittance at a voxel centre.
    glm::dvec3 at(int x, int y, int z) const { return transmittanceFromTau(tauAt(x, y, z)); }
    glm::dvec3 transmittanceFromTau(double tauV) const
    {
        return {std::exp(-tauV * relativeExtinction.x), std::exp(-tauV * relativeExtinction.y),
                std::exp(-tauV * relativeExtinction.z)};
    }
};

// The optical column from the star to every voxel centre: the integral of rho ds (ds in cube
// edges) by the sweep (illumination.h), x fastest. What tau_opt,V is proportional to, whatever
// the dust's albedo, density scale and R_V: what nebula prep stores in a nebula file for a
// scene's stars (docs/nebula-file.md), so that loading it needs no sweep.
std::vector<float> opticalColumnSweep(const DensityGridView& density,
                                      const glm::dvec3& starPositionTex,
                                      const IlluminationOptions& options = {});

// The field of a column made by opticalColumnSweep (nx * ny * nz values): tau_opt,V =
// (sigmaSctScale / albedo) * column, rounded to float. computeStarTransmittance is this of a
// fresh sweep, so a stored column gives the same field to the bit.
StarTransmittanceField starTransmittanceFromColumn(const std::vector<float>& column, int nx, int ny,
                                                   int nz, double sigmaSctScale, double albedo,
                                                   const glm::dvec3& relativeExtinction);

// sigmaSctScale: V-band scattering depth of one cube edge at density 1; tau_opt = tau_sct / a.
StarTransmittanceField computeStarTransmittance(const DensityGridView& density,
                                                const glm::dvec3& starPositionTex,
                                                double sigmaSctScale, double albedo,
                                                const glm::dvec3& relativeExtinction,
                                                const IlluminationOptions& options = {});

}  // namespace nebula
