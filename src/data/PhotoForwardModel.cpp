#include "data/PhotoForwardModel.h"

#include <cmath>
#include <stdexcept>

#include "data/ParallelFor.h"
#include "physics/extinction.h"
#include "physics/star_transmittance.h"

namespace nebula {

std::vector<glm::dvec3> renderOrthographic(const VolumeLevel& level, const ForwardModel& model,
                                           const OrthographicView& view)
{
    if (view.width <= 0 || view.height <= 0 || !(view.extent > 0.0))
        throw std::invalid_argument("renderOrthographic: the view needs a positive size");
    const int n = level.resolution();
    const DensityGridView density{n, n, n, level.density.values().data()};
    const DensityGridView eHa{level.emission.nx(), level.emission.ny(), level.emission.nz(),
                              level.emission.values().data()};
    const DensityGridView eO3{level.oiii.nx(), level.oiii.ny(), level.oiii.nz(),
                              level.oiii.values().data()};

    ReflectionVolume volume;
    volume.sample = trilinearReflectionSampler(density, eHa, eO3);
    volume.sizePc = model.sizePc;
    volume.cell = 1.0 / n;
    volume.optics = model.optics;
    volume.stars = model.stars;
    const glm::dvec3 relExt = relativeExtinctionRgb(model.optics.R_V);
    for (const IlluminatingStar& star : model.stars)
        volume.transmittance.push_back(computeStarTransmittance(
            density, star.positionTex, model.optics.densityScale, model.optics.albedo, relExt));

    IntegratorOptions options;
    options.stepsPerUnit = model.stepsPerUnit;
    const glm::dvec3 toViewer(std::sin(view.azimuthRad), 0.0, std::cos(view.azimuthRad));
    const glm::dvec3 right(std::cos(view.azimuthRad), 0.0, -std::sin(view.azimuthRad));
    const glm::dvec3 up(0.0, 1.0, 0.0), centre(0.5);
    const double margin = 0.5 * (1.0 - view.extent);
    std::vector<glm::dvec3> image(size_t(view.width) * view.height);
    // The first ray validates volume and tables and throws on the caller's thread if they
    // disagree, before the workers start.
    (void)integrateReflectionRay(volume, model.tables, centre + 2.0 * toViewer, -toViewer, 0.5,
                                 options);
    parallelForEach(view.height, [&](int row) {
        for (int i = 0; i < view.width; ++i) {
            const double x = (i + 0.5) / view.width * view.extent + margin;
            const double y = 1.0 - ((row + 0.5) / view.height * view.extent + margin);
            // Two cube edges out: every ray starts outside the cube, whatever phi.
            const glm::dvec3 origin = centre + (x - 0.5) * right + (y - 0.5) * up + 2.0 * toViewer;
            image[size_t(row) * view.width + i] =
                integrateReflectionRay(volume, model.tables, origin, -toViewer, 0.5, options)
                    .radiance;
        }
    });
    return image;
}

glm::dvec3 relativeL1PerBand(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b)
{
    if (a.size() != b.size()) throw std::invalid_argument("relativeL1PerBand: sizes differ");
    glm::dvec3 diff(0.0), total(0.0);
    for (size_t k = 0; k < a.size(); ++k) {
        diff += glm::abs(a[k] - b[k]);
        total += glm::abs(b[k]);
    }
    glm::dvec3 out(0.0);
    for (int c = 0; c < 3; ++c) out[c] = total[c] > 0.0 ? diff[c] / total[c] : 0.0;
    return out;
}

}  // namespace nebula
