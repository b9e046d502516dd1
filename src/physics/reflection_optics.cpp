#include "physics/reflection_optics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "physics/constants.h"

namespace nebula {

double bandThetaTexCoord(double cosTheta) { return std::sqrt(std::max(0.0, 0.5 - 0.5 * cosTheta)); }

double bandColumnTheta(int column, int columns)
{
    return 2.0 * std::asin(std::min(1.0, (column + 0.5) / columns));
}

BandScatteringTable makeBandScatteringTable(const ScatteringTable& table,
                                            const glm::dvec3& relativeExtinction, bool firstOrder)
{
    const ScatteringTable* perBand[3] = {&table, &table, &table};
    return makeBandScatteringTable(perBand, relativeExtinction, firstOrder);
}

BandScatteringTable makeBandScatteringTable(const ScatteringTable* tablePerBand[3],
                                            const glm::dvec3& relativeExtinction, bool firstOrder)
{
    const ScatteringTable& table = *tablePerBand[0];
    for (int b = 1; b < 3; ++b) {
        const ScatteringTableParams& p = tablePerBand[b]->params;
        if (p.tauBins != table.params.tauBins || p.thetaBins != table.params.thetaBins ||
            p.tauMin != table.params.tauMin || p.tauMax != table.params.tauMax ||
            p.tauSpacing != table.params.tauSpacing || p.albedo != table.params.albedo)
            throw std::invalid_argument(
                "band scattering table: the per-band tables have different axes or albedo");
    }
    BandScatteringTable band;
    band.tauBins = table.tauBins();
    band.thetaBins = table.thetaBins() * kBandColumnsPerTableColumn;
    band.relativeExtinction = relativeExtinction;
    band.albedo = table.params.albedo;
    band.firstOrder = firstOrder;
    const int n = band.tauBins, m = table.thetaBins(), columns = band.thetaBins;
    band.values.resize(size_t(n) * columns * 3);
    for (int b = 0; b < 3; ++b) {
        const ScatteringTable& t = *tablePerBand[b];
        band.g[b] = t.params.g;
        // Q at the table's own rows: P / S_1 (first-order escape, order index 0). A table
        // without escape fractions (made by hand, P = tau p: no in-cell extinction) has
        // S_1 = tau. A row with S_1 = 0 (tau = 0 on a linear axis) takes the nearest row's Q:
        // Q is continuous in tau and its tau -> 0 limit is the phase function.
        const bool hasOrders = t.escapedByOrder.size() >= size_t(n) * kTrackedOrders;
        const bool useFirst = firstOrder && t.firstOrderP.size() == t.P.size();
        std::vector<double> qRows(size_t(n) * m, 0.0);
        std::vector<bool> defined(n, false);
        for (int i = 0; i < n; ++i) {
            const double s1 = hasOrders ? t.escapedByOrder[size_t(i) * kTrackedOrders] : t.tau[i];
            if (!(s1 > 0.0)) continue;
            defined[i] = true;
            for (int j = 0; j < m; ++j)
                qRows[size_t(i) * m + j] =
                    double(useFirst ? t.firstOrderAt(i, j) : t.at(i, j)) / s1;
        }
        for (int i = 0; i < n; ++i) {
            if (defined[i]) continue;
            for (int d = 1; d < n; ++d) {
                const int k = i + d < n && defined[i + d]
                                  ? i + d
                                  : (i - d >= 0 && defined[i - d] ? i - d : -1);
                if (k < 0) continue;
                std::copy_n(&qRows[size_t(k) * m], m, &qRows[size_t(i) * m]);
                break;
            }
        }
        // Q of row i at theta, linear between the Monte-Carlo column centres, clamped.
        auto qAt = [&](int i, double theta) {
            const double fc = std::clamp(theta * m / kPi - 0.5, 0.0, double(m - 1));
            const int c0 = std::min(int(fc), m - 1), c1 = std::min(c0 + 1, m - 1);
            const double w = fc - c0;
            return (1.0 - w) * qRows[size_t(i) * m + c0] + w * qRows[size_t(i) * m + c1];
        };
        for (int i = 0; i < n; ++i) {
            // Row coordinate of tau_i * A_b / A_V in the table, clamped to the end rows.
            const double fr = std::clamp(t.tauTexCoord(t.tau[i] * relativeExtinction[b]) * n - 0.5,
                                         0.0, double(n - 1));
            const int r0 = std::min(int(fr), n - 1), r1 = std::min(r0 + 1, n - 1);
            const double w = fr - r0;
            for (int j = 0; j < columns; ++j) {
                const double theta = bandColumnTheta(j, columns);
                band.values[(size_t(i) * columns + j) * 3 + b] =
                    float((1.0 - w) * qAt(r0, theta) + w * qAt(r1, theta));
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
    const double fc = std::clamp(bandThetaTexCoord(cosTheta) * m - 0.5, 0.0, double(m - 1));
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
