// The band scattering table Q_b = P(tau A_b/A_V, theta) / (tau A_b/A_V) of reflection_optics.h:
// its single-scattering limit, that its rows are the Monte-Carlo table's lookups, and that the
// GL_LINEAR lookup returns texel values at texel centres and clamps as the shader does.
#include "physics/reflection_optics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/phase.h"

using namespace nebula;

namespace {

// Small enough to build in ~0.1 s; row 0 at tau = 1e-3 is the thin limit.
ScatteringTable smallTable()
{
    ScatteringTableParams p;
    p.g = 0.6;
    p.albedo = 0.6;
    p.tauBins = 8;
    p.thetaBins = 36;
    p.tauMin = 1e-3;
    p.tauMax = 1.0;
    p.photonsPerTau = uint64_t(1) << 16;
    p.seed = 7;
    p.threads = 1;
    return buildScatteringTable(p);
}

const ScatteringTable& table()
{
    static const ScatteringTable t = smallTable();
    return t;
}

double q(const BandScatteringTable& band, int i, int j, int b)
{
    return band.values[(size_t(i) * band.thetaBins + j) * 3 + b];
}

}  // namespace

// theta -> linear interpolation of per-column values between the Monte-Carlo column centres,
// clamped at the ends: how the band table resamples the table's columns.
double betweenColumns(const ScatteringTable& t, const std::vector<double>& perColumn, double theta)
{
    const int m = t.thetaBins();
    const double fc = std::clamp(theta * m / kPi - 0.5, 0.0, double(m - 1));
    const int c0 = std::min(int(fc), m - 1), c1 = std::min(c0 + 1, m - 1);
    return (1.0 - (fc - c0)) * perColumn[c0] + (fc - c0) * perColumn[c1];
}

TEST(ReflectionOpticsTest, ThinLimitIsTheBinAveragedPhaseFunction)
{
    const ScatteringTable& t = table();
    const BandScatteringTable band = makeBandScatteringTable(t, relativeExtinctionRgb());
    ASSERT_EQ(band.thetaBins, t.thetaBins() * kBandColumnsPerTableColumn);
    const double tau0 = t.tau[0], s1 = t.escapedByOrder[0];
    // Per Monte-Carlo column: the bin average of p_HG ((CDF difference over the bin) / (bin
    // solid angle): the table holds bin averages), the row's Q and its 1-sigma MC error.
    std::vector<double> pBin, qMc, se;
    double integral = 0.0;
    for (int j = 0; j < t.thetaBins(); ++j) {
        const double lo = t.thetaEdge(j), hi = t.thetaEdge(j + 1);
        pBin.push_back((henyeyGreensteinCdf(std::cos(lo), t.params.g) -
                        henyeyGreensteinCdf(std::cos(hi), t.params.g)) /
                       t.solidAngle(j));
        qMc.push_back(t.at(0, j) / s1);
        se.push_back(t.standardError[j] / s1);
        integral += qMc.back() * t.solidAngle(j);
    }
    double worstZ = 0.0;
    for (int j = 0; j < band.thetaBins; ++j) {
        // The band column is the same interpolation of the columns as the expectation, so
        // they differ by the interpolated MC error only: 4 sigma of the larger neighbour (a
        // false alarm ~1e-4 per column, the seed fixed) plus the deterministic O(tau_0 / a)
        // = 0.2 % the thin cell still absorbs (beam and exit path each ~ tau_opt / 2).
        const double theta = bandColumnTheta(j, band.thetaBins);
        const double want = betweenColumns(t, pBin, theta);
        const double sigma = betweenColumns(t, se, theta);
        const double tol = 4.0 * sigma + 3e-3 * want;
        EXPECT_NEAR(q(band, 0, j, 1), want, tol) << "V band, column " << j;
        // R: tau_0 * 0.75 lies below row 0, where Q is row 0's exactly.
        EXPECT_NEAR(q(band, 0, j, 0), q(band, 0, j, 1), 1e-6 * q(band, 0, j, 1)) << "column " << j;
        worstZ = std::max(worstZ, std::fabs(q(band, 0, j, 1) - want) / sigma);
    }
    // Integral of Q over the sphere (the table's own columns): the scattered fraction per unit
    // first-order escape, 1 + O(tau_0): the first interaction is forced, so its MC error is far
    // below 1e-3 (only roulette and later absorption are random). 3e-3 is the O(tau_0) above.
    EXPECT_NEAR(integral, 1.0, 3e-3);
    (void)tau0;
    std::cout << "[ReflectionOpticsTest] thin limit: worst |Q - p_bin| / se = " << worstZ
              << ", integral of Q dOmega = " << integral << "\n";
}

// reflection_optics.h "The in-cell attenuation": Q_1 = P_1 / S_1 (what the renderer draws), or
// Q = P / S_1 (the thesis's in-cell gain), at the Monte-Carlo rows, then interpolated
// (linearly in the table's tau coordinate) to tau_i * A_b / A_V.
void expectBandRowsNormalisedByTheFirstOrder(bool firstOrder)
{
    const ScatteringTable& t = table();
    const glm::dvec3 relExt = relativeExtinctionRgb(3.1);
    const BandScatteringTable band = makeBandScatteringTable(t, relExt, firstOrder);
    EXPECT_EQ(band.firstOrder, firstOrder);
    ASSERT_EQ(band.tauBins, t.tauBins());
    ASSERT_EQ(band.thetaBins, t.thetaBins() * kBandColumnsPerTableColumn);
    ASSERT_EQ(band.values.size(), size_t(t.tauBins()) * band.thetaBins * 3);
    EXPECT_EQ(band.relativeExtinction, relExt);
    EXPECT_EQ(band.albedo, t.params.albedo);
    const int n = t.tauBins();
    auto qRow = [&](int i) {
        std::vector<double> row;
        for (int j = 0; j < t.thetaBins(); ++j)
            row.push_back(double(firstOrder ? t.firstOrderAt(i, j) : t.at(i, j)) /
                          t.escapedByOrder[size_t(i) * kTrackedOrders]);
        return row;
    };
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < band.thetaBins; ++j) {
            const double theta = bandColumnTheta(j, band.thetaBins);
            for (int b = 0; b < 3; ++b) {
                const double fr =
                    std::clamp(t.tauTexCoord(t.tau[i] * relExt[b]) * n - 0.5, 0.0, double(n - 1));
                const int r0 = std::min(int(fr), n - 1), r1 = std::min(r0 + 1, n - 1);
                const double want = (1.0 - (fr - r0)) * betweenColumns(t, qRow(r0), theta) +
                                    (fr - r0) * betweenColumns(t, qRow(r1), theta);
                // Stored as float: 1e-6 relative is a few float ulps.
                EXPECT_NEAR(q(band, i, j, b), want, 1e-6 * std::fabs(want))
                    << "row " << i << " column " << j << " band " << b;
            }
            // The V band (A_V/A_V = 1) is the row's own P / S_1, no interpolation over tau.
            const double own = betweenColumns(t, qRow(i), theta);
            EXPECT_NEAR(q(band, i, j, 1), own, 1e-6 * std::fabs(own))
                << "row " << i << " column " << j;
        }
    }
}

TEST(ReflectionOpticsTest, BandRowsAreTheFirstOrderNormalisedRowsInterpolatedOverTau)
{
    expectBandRowsNormalisedByTheFirstOrder(true);
}

TEST(ReflectionOpticsTest, BandRowsWithTheInCellGainAreAllOrdersNormalisedByTheFirst)
{
    expectBandRowsNormalisedByTheFirstOrder(false);
}

TEST(ReflectionOpticsTest, LookupIsExactAtTexelCentresAndClampsLikeGl)
{
    const ScatteringTable& t = table();
    const BandScatteringTable band = makeBandScatteringTable(t, relativeExtinctionRgb());
    // The tau and theta texture coordinates pass through log/acos, so a texel centre comes
    // back as i +- 1e-15 texels: 1e-9 relative is rounding, any interpolation would be >> that.
    auto near = [](double got, double want) {
        return std::fabs(got - want) <= 1e-9 * std::fabs(want);
    };
    for (int i = 0; i < t.tauBins(); ++i) {
        for (int j = 0; j < band.thetaBins; ++j) {
            const glm::dvec3 got = lookupBandScattering(
                band, t, t.tau[i], std::cos(bandColumnTheta(j, band.thetaBins)));
            for (int b = 0; b < 3; ++b)
                EXPECT_PRED2(near, got[b], q(band, i, j, b)) << i << ", " << j << ", " << b;
        }
    }
    // Half way between rows 1 and 2 in the texture coordinate (geometric mean, log spacing)
    // and between columns 4 and 5 (u = sin(theta / 2) = 5 / columns): the bilinear mean of the
    // four texels.
    const double tauMid = std::sqrt(t.tau[1] * t.tau[2]);
    const double uMid = 5.0 / band.thetaBins;
    const glm::dvec3 mid = lookupBandScattering(band, t, tauMid, 1.0 - 2.0 * uMid * uMid);
    for (int b = 0; b < 3; ++b) {
        const double want =
            0.25 * (q(band, 1, 4, b) + q(band, 1, 5, b) + q(band, 2, 4, b) + q(band, 2, 5, b));
        EXPECT_NEAR(mid[b], want, 1e-9 * want) << "band " << b;
    }
    // Clamp-to-edge: below tau_0 row 0 (Q is constant there), above tau_max the last row,
    // theta = 0 and pi the edge columns.
    const glm::dvec3 below =
        lookupBandScattering(band, t, 1e-7, std::cos(bandColumnTheta(3, band.thetaBins)));
    const glm::dvec3 above =
        lookupBandScattering(band, t, 50.0, std::cos(bandColumnTheta(3, band.thetaBins)));
    const glm::dvec3 forward = lookupBandScattering(band, t, t.tau[0], 1.0);
    const glm::dvec3 backward = lookupBandScattering(band, t, t.tau[0], -1.0);
    for (int b = 0; b < 3; ++b) {
        EXPECT_PRED2(near, below[b], q(band, 0, 3, b));
        EXPECT_PRED2(near, above[b], q(band, t.tauBins() - 1, 3, b));
        EXPECT_PRED2(near, forward[b], q(band, 0, 0, b));
        EXPECT_PRED2(near, backward[b], q(band, 0, band.thetaBins - 1, b));
    }
}

TEST(ReflectionOpticsTest, IlluminationIsInverseSquareWithTheClamp)
{
    const glm::dvec3 phi(2.0, 3.0, 5.0), transmittance(0.5, 0.25, 0.125);
    const glm::dvec3 far = illuminationFromTransmittance(phi, 2.0, 0.1, transmittance);
    const glm::dvec3 atStar = illuminationFromTransmittance(phi, 0.0, 0.1, transmittance);
    const glm::dvec3 atClamp = illuminationFromTransmittance(phi, 0.1, 0.1, transmittance);
    for (int b = 0; b < 3; ++b) {
        // Plain arithmetic: only rounding separates these.
        EXPECT_NEAR(far[b], phi[b] / (4.0 * kPi * 4.0) * transmittance[b], 1e-15);
        EXPECT_DOUBLE_EQ(atStar[b], atClamp[b]);
        EXPECT_NEAR(atClamp[b], phi[b] / (4.0 * kPi * 0.01) * transmittance[b], 1e-12);
    }
}
