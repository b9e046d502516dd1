#pragma once
// The part of eq. 2.6 that depends on the dust: the fraction of a star's light that reaches
// every voxel centre, per band, T_b = exp(-tau_opt,V * A_b / A_V) (illumination.h sweep).
// The ray caster stores it (values in [0, 1], exact in 16-bit floats to 1e-3 relative) and
// applies Phi / (4 pi r^2) analytically per sample (reflection_optics.h), so changing a star's
// luminosity needs no recomputation and the 1 / r^2 peak is not smeared by trilinear filtering.

#include <vector>

#include <glm/vec3.hpp>

#include "physics/illumination.h"

namespace nebula {

// Per-voxel RGB transmittance, values[voxelIndex * 3 + b], voxelIndex x fastest, bands in
// render order (R, V, B).
struct StarTransmittanceField {
    int nx = 0, ny = 0, nz = 0;
    std::vector<float> values;
    glm::dvec3 at(int x, int y, int z) const {
        const size_t i = ((size_t(z) * ny + y) * nx + x) * 3;
        return {values[i], values[i + 1], values[i + 2]};
    }
};

// sigmaSctScale: V-band scattering depth of one cube edge at density 1; tau_opt = tau_sct / a.
StarTransmittanceField computeStarTransmittance(const DensityGridView& density,
                                                const glm::dvec3& starPositionTex,
                                                double sigmaSctScale, double albedo,
                                                const glm::dvec3& relativeExtinction,
                                                const IlluminationOptions& options = {});

}  // namespace nebula
