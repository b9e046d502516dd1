#include "physics/star_transmittance.h"

#include "physics/extinction.h"

namespace nebula {

std::vector<float> opticalColumnSweep(const DensityGridView& density,
                                      const glm::dvec3& starPositionTex,
                                      const IlluminationOptions& options)
{
    return opticalDepthSweep(density, starPositionTex, 1.0, options);
}

StarTransmittanceField starTransmittanceFromColumn(const std::vector<float>& column, int nx, int ny,
                                                   int nz, double sigmaSctScale, double albedo,
                                                   const glm::dvec3& relativeExtinction)
{
    StarTransmittanceField field;
    field.nx = nx;
    field.ny = ny;
    field.nz = nz;
    field.relativeExtinction = relativeExtinction;
    const double sigmaOpt = tau_opt(sigmaSctScale, albedo);
    field.opticalDepthV.resize(column.size());
    for (size_t i = 0; i < column.size(); ++i) field.opticalDepthV[i] = float(sigmaOpt * column[i]);
    return field;
}

StarTransmittanceField computeStarTransmittance(const DensityGridView& density,
                                                const glm::dvec3& starPositionTex,
                                                double sigmaSctScale, double albedo,
                                                const glm::dvec3& relativeExtinction,
                                                const IlluminationOptions& options)
{
    // Swept as a column and scaled, not swept with the scale: the stored columns of nebula files
    // then give exactly this field.
    return starTransmittanceFromColumn(opticalColumnSweep(density, starPositionTex, options),
                                       density.nx, density.ny, density.nz, sigmaSctScale, albedo,
                                       relativeExtinction);
}

}  // namespace nebula
