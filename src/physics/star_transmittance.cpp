#include "physics/star_transmittance.h"

#include "physics/extinction.h"

namespace nebula {

StarTransmittanceField computeStarTransmittance(const DensityGridView& density,
                                                const glm::dvec3& starPositionTex,
                                                double sigmaSctScale, double albedo,
                                                const glm::dvec3& relativeExtinction,
                                                const IlluminationOptions& options)
{
    StarTransmittanceField field;
    field.nx = density.nx;
    field.ny = density.ny;
    field.nz = density.nz;
    field.relativeExtinction = relativeExtinction;
    field.opticalDepthV = opticalDepthSweep(density, starPositionTex,
                                            tau_opt(sigmaSctScale, albedo), options);
    return field;
}

}  // namespace nebula
