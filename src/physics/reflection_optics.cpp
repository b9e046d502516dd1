#include "physics/reflection_optics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nebula {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

BandScatteringTable makeBandScatteringTable(const ScatteringTable& table,
                                            const glm::dvec3& relativeExtinction)
{
    const ScatteringTable* perBand[3] = {&table, &table, &table};
    return makeBandScatteringTable(perBand, relativeExtinction);
}

BandScatteringTable makeBandScatteringTable(const ScatteringTable* tablePerBand[3],
                                            const glm::dvec3& relativeExtinction)
{
    const ScatteringTable& table = *tablePerBand[0];
    for (int b = 1; b < 3; ++b) {
        const ScatteringTableParams& p = tablePerBand[b]->params;
        if (p.tauBins != table.params.tauBins || p.thetaBins != table.params.thetaBins ||
            p.tauMin != table.params.tauMin || p.tauMax != table.params.tauMax ||
            p.tauSpacing != table.params.tauSpacing)
            throw std::invalid_argument(
                "band scattering table: the per-band tables have different tau/theta axes");
    }
    BandScatteringTable band;
    band.tauBins = table.tauBins();
    band.thetaBins = table.thetaBins();
    band.relativeExtinction = relativeExtinction;
    band.values.resize(size_t(band.tauBins) * band.thetaBins * 3);
    for (int i = 0; i < band.tauBins; ++i) {
        for (int j = 0; j < band.thetaBins; ++j) {
            // The column's centre angle, so lookup hits column j exactly.
            const double theta = (j + 0.5) * kPi / band.thetaBins;
            for (int b = 0; b < 3; ++b) {
                const double tau = table.tau[i] * relativeExtinction[b];
                // Q = P / tau; tau > 0 always (log rows start at tauMin > 0, and a linear
                // table's tau = 0 row is replaced by its single-scattering limit via lookup).
                const double tauSafe = std::max(tau, 1e-12);
                const double q = tablePerBand[b]->lookup(tauSafe, std::cos(theta)) / tauSafe;
                band.values[(size_t(i) * band.thetaBins + j) * 3 + b] = float(q);
            }
        }
    }
    return band;
}

glm::dvec3 lookupBandScattering(const BandScatteringTable& bandTable, const ScatteringTable& table,
                                double tauCellV, double cosTheta)
{
    const int n = bandTable.tauBins, m = bandTable.thetaBins;
    const double fr = std::clamp(table.tauTexCoord(tauCellV) * n - 0.5, 0.0, double(n - 1));
    const double fc = std::clamp(table.thetaTexCoord(cosTheta) * m - 0.5, 0.0, double(m - 1));
    const int r0 = std::min(int(fr), n - 1), r1 = std::min(r0 + 1, n - 1);
    const int c0 = std::min(int(fc), m - 1), c1 = std::min(c0 + 1, m - 1);
    const double wr = fr - r0, wc = fc - c0;
    glm::dvec3 q(0.0);
    for (int b = 0; b < 3; ++b) {
        auto at = [&](int r, int c) {
            return double(bandTable.values[(size_t(r) * m + c) * 3 + b]);
        };
        const double row0 = (1.0 - wc) * at(r0, c0) + wc * at(r0, c1);
        const double row1 = (1.0 - wc) * at(r1, c0) + wc * at(r1, c1);
        q[b] = (1.0 - wr) * row0 + wr * row1;
    }
    return q;
}

glm::dvec3 illuminationFromTransmittance(const glm::dvec3& luminosityRgb, double rPc, double rMinPc,
                                         const glm::dvec3& transmittance)
{
    const double r = std::max(rPc, rMinPc);
    return luminosityRgb / (4.0 * kPi * r * r) * transmittance;
}

}  // namespace nebula
