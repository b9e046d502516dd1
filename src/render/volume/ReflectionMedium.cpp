#include "render/volume/ReflectionMedium.h"

#include <algorithm>
#include <glm/common.hpp>

#include "physics/extinction.h"

namespace nebula {

bool storedStarServes(const glm::dvec3& storedPosition, const std::string& storedMethod,
                      const glm::dvec3& positionTex)
{
    constexpr double kSamePosition = 1e-9;  // cube edges
    const glm::dvec3 d = glm::abs(storedPosition - positionTex);
    static const std::string thisBuilds = opticalDepthSweepMethod();  // the renderer's options
    return std::max({d.x, d.y, d.z}) <= kSamePosition && storedMethod == thisBuilds;
}

const StoredStarColumn* storedColumnFor(const VolumeLevel& level, const glm::dvec3& positionTex)
{
    for (const StoredStarColumn& stored : level.starColumns)
        if (storedStarServes(stored.positionTex, stored.method, positionTex) &&
            stored.column.nx() == level.density.nx() && stored.column.ny() == level.density.ny() &&
            stored.column.nz() == level.density.nz())
            return &stored;
    return nullptr;
}

std::vector<StarTransmittanceField> sweepStars(const VolumeLevel& level,
                                               const std::vector<IlluminatingStar>& stars,
                                               const ReflectionEmissionOptics& optics, int threads)
{
    IlluminationOptions options;
    options.threads = threads;
    const GridF& d = level.density;
    const DensityGridView density{d.nx(), d.ny(), d.nz(), d.values().data()};
    const glm::dvec3 relativeExtinction = relativeExtinctionRgb(optics.R_V);
    std::vector<StarTransmittanceField> fields;
    for (const IlluminatingStar& star : stars) {
        if (const StoredStarColumn* stored = storedColumnFor(level, star.positionTex))
            fields.push_back(starTransmittanceFromColumn(stored->column.values(), d.nx(), d.ny(),
                                                         d.nz(), optics.densityScale, optics.albedo,
                                                         relativeExtinction));
        else
            fields.push_back(computeStarTransmittance(density, star.positionTex,
                                                      optics.densityScale, optics.albedo,
                                                      relativeExtinction, options));
    }
    return fields;
}

BandTables fetchBandTables(const ReflectionEmissionOptics& optics,
                           const ScatteringTableSource& source, const std::string& file)
{
    BandTables tables;
    for (int b = 0; b < 3; ++b) {
        for (int c = 0; c < b && !tables[b]; ++c)
            if (optics.g[c] == optics.g[b]) tables[b] = tables[c];
        if (!tables[b]) tables[b] = source(optics.albedo, optics.g[b], file);
    }
    return tables;
}

BandScatteringTable bandTableOf(const BandTables& tables, const ReflectionEmissionOptics& optics)
{
    const ScatteringTable* perBand[3] = {tables[0].get(), tables[1].get(), tables[2].get()};
    return makeBandScatteringTable(perBand, relativeExtinctionRgb(optics.R_V));
}

}  // namespace nebula
