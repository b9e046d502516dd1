#include "physics/star_transmittance.h"

#include <cmath>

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
    const double sigmaOptScale = tau_opt(sigmaSctScale, albedo);
    const std::vector<float> tauV =
        opticalDepthSweep(density, starPositionTex, sigmaOptScale, options);
    field.values.resize(tauV.size() * 3);
    for (size_t i = 0; i < tauV.size(); ++i) {
        for (int b = 0; b < 3; ++b)
            field.values[i * 3 + b] = float(std::exp(-double(tauV[i]) * relativeExtinction[b]));
    }
    return field;
}

}  // namespace nebula
