// Monte-Carlo scattering table P(tau_sct, theta) (thesis 2.5.2, 3.3.1; Magnor et al. 2005
// sec. 3): single-scattering limit, the single-scattering term at finite depth against a
// quadrature of the same cell, energy conservation, an independent analog tracer for albedo < 1,
// determinism, isotropy for g = 0, and the texture lookup.
#include "physics/scattering_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "physics/constants.h"
#include "physics/phase.h"
#include "physics/quadrature.h"

using namespace nebula;

namespace {

ScatteringTableParams smallParams()
{
    ScatteringTableParams p;
    p.g = 0.6;
    p.albedo = 0.6;
    p.thetaBins = 36;
    p.threads = 2;
    return p;
}

// Bin average of the phase function over column j: exact, from the HG CDF.
double binAveragedHg(const ScatteringTable& t, int j, double g)
{
    const double mass = henyeyGreensteinCdf(std::cos(t.thetaEdge(j)), g) -
                        henyeyGreensteinCdf(std::cos(t.thetaEdge(j + 1)), g);
    return mass / t.solidAngle(j);
}

// The single-scattering part of the table by quadrature over the same cell: the beam enters
// the unit sphere at z = -1, interacts at depth s with density sigma exp(-sigma s), scatters
// with probability a into cos theta with density 2 pi p_HG, and escapes without a further
// interaction over the chord from (0, 0, -1 + s) along theta. Averaged over column j.
double singleScatteringBin(const ScatteringTable& t, int j, double tauSct, double g, double a)
{
    const double sigma = 0.5 * tauSct / a;
    std::vector<double> xs, ws;
    gaussLegendre(64, xs, ws);
    const double muLo = std::cos(t.thetaEdge(j + 1)), muHi = std::cos(t.thetaEdge(j));
    double total = 0.0;
    for (int im = 0; im < 64; ++im) {
        const double mu = 0.5 * (muLo + muHi) + 0.5 * (muHi - muLo) * xs[im];
        const double wMu = 0.5 * (muHi - muLo) * ws[im];
        for (int is = 0; is < 64; ++is) {
            const double s = 1.0 + xs[is], wS = ws[is];  // s in [0, 2]
            const double z = -1.0 + s;
            const double chord = -z * mu + std::sqrt(std::max(0.0, 1.0 - z * z * (1.0 - mu * mu)));
            total += wMu * wS * sigma * std::exp(-sigma * s) * a * 2.0 * kPi *
                     henyeyGreenstein(mu, g) * std::exp(-sigma * chord);
        }
    }
    return total / t.solidAngle(j);
}

}  // namespace

TEST(ScatteringTable, SingleScatteringLimitIsTauTimesPhaseFunction)
{
    ScatteringTableParams p = smallParams();
    p.tauBins = 1;
    p.tauMin = p.tauMax = 0.005;
    p.photonsPerTau = 1 << 18;
    const ScatteringTable t = buildScatteringTable(p);
    double worst = 0.0;
    for (int j = 0; j < t.thetaBins(); ++j)
        worst = std::max(worst, std::fabs(t.at(0, j) / (0.005 * binAveragedHg(t, j, p.g)) - 1.0));
    std::cout << "[ScatteringTableTest] tau = 0.005: max |P / (tau p_HG) - 1| = " << worst
              << " over " << t.thetaBins() << " bins\n";
    for (int j = 0; j < t.thetaBins(); ++j) {
        const double expected = 0.005 * binAveragedHg(t, j, p.g);
        // Statistics: 4 standard errors (forced first interactions put every photon into the
        // table; the back bins, ~100 photons each, carry the largest relative errors). Bias:
        // P / (tau p_HG) = 1 - O(tau / a) (attenuation before and after the scattering, and the
        // beam's own depletion, minus a little double scattering), < 1 % at tau = 0.005.
        EXPECT_NEAR(t.at(0, j), expected, 4.0 * t.standardError[j] + 0.01 * expected)
            << "theta bin " << j;
    }
}

TEST(ScatteringTable, SingleScatteringTermMatchesQuadratureOfTheCell)
{
    // At tau = 1 the table is far from tau * p_HG; its first-order part must still be exactly
    // the single-scattering integral of the documented cell (sphere, beam along a diameter).
    ScatteringTableParams p = smallParams();
    p.tauBins = 1;
    p.tauMin = p.tauMax = 1.0;
    p.photonsPerTau = 1 << 18;
    p.maxOrder = 1;
    const ScatteringTable t = buildScatteringTable(p);
    double chi2 = 0.0;
    for (int j = 0; j < t.thetaBins(); ++j) {
        const double expected = singleScatteringBin(t, j, 1.0, p.g, p.albedo);
        // 64 x 64 Gauss-Legendre points on a smooth integrand: quadrature error < 1e-6.
        EXPECT_NEAR(t.at(0, j), expected, 4.0 * t.standardError[j] + 1e-6) << "bin " << j;
        chi2 += std::pow((t.at(0, j) - expected) / t.standardError[j], 2);
    }
    std::cout << "[ScatteringTableTest] tau = 1, first order vs quadrature: chi^2 = " << chi2
              << " for 36 bins\n";
    // chi^2 with 36 degrees of freedom: P(chi^2 > 70) < 1e-3.
    EXPECT_LT(chi2, 70.0);
    EXPECT_NEAR(t.escapedByOrder[0], t.scattered[0], 1e-12);  // only first order recorded
}

TEST(ScatteringTable, ConservesEnergyForAlbedoOne)
{
    ScatteringTableParams p = smallParams();
    p.albedo = 1.0;
    p.tauBins = 4;
    p.tauMin = 0.01;
    p.tauMax = 5.0;
    p.photonsPerTau = 1 << 14;
    const ScatteringTable t = buildScatteringTable(p);
    for (int i = 0; i < t.tauBins(); ++i) {
        // With a = 1 every photon that interacts leaves the cell eventually, carrying the forced
        // weight 1 - exp(-tau): the sum is exact up to rounding of 16384 additions.
        EXPECT_NEAR(t.scattered[i] + t.unscattered[i], 1.0, 1e-12) << "tau " << t.tau[i];
        EXPECT_EQ(t.absorbed[i], 0.0);
        // The table itself integrates to the same over the sphere (float storage: 1e-6).
        double integral = 0.0;
        for (int j = 0; j < t.thetaBins(); ++j) integral += t.at(i, j) * t.solidAngle(j);
        EXPECT_NEAR(integral, t.scattered[i], 1e-6) << "tau " << t.tau[i];
        // Multiple scattering matters at depth: at tau = 5 most light scattered more than once.
        if (t.tau[i] > 4.0) {
            EXPECT_LT(t.escapedByOrder[i * kTrackedOrders], 0.5 * t.scattered[i]);
        }
    }
}

TEST(ScatteringTable, AlbedoBelowOneMatchesAnIndependentAnalogTracer)
{
    // The table uses forced collisions, survival weights and roulette; an analog tracer (unit
    // weights, absorption by chance, no tricks) written here must agree on how much light leaves
    // scattered, and the table's own bookkeeping must add up to 1.
    for (double tau : {0.5, 3.0}) {
        ScatteringTableParams p = smallParams();
        p.tauBins = 1;
        p.tauMin = p.tauMax = tau;
        p.photonsPerTau = 1 << 17;
        const ScatteringTable t = buildScatteringTable(p);
        // Roulette makes the sum exact only in expectation: its noise is < 1e-3 here.
        EXPECT_NEAR(t.scattered[0] + t.unscattered[0] + t.absorbed[0], 1.0, 1e-3) << tau;

        Xoshiro256 rng(99);
        const double sigma = 0.5 * tau / p.albedo;
        const int n = 1 << 18;
        int escapedScattered = 0;
        for (int k = 0; k < n; ++k) {
            double x = 0, y = 0, z = -1, dx = 0, dy = 0, dz = 1;
            int scatterings = 0;
            for (;;) {
                const double b = x * dx + y * dy + z * dz, c = x * x + y * y + z * z - 1.0;
                const double exitT = -b + std::sqrt(std::max(0.0, b * b - c));
                const double free = -std::log(1.0 - rng.uniform()) / sigma;
                if (free >= exitT) {
                    escapedScattered += scatterings > 0;
                    break;
                }
                x += free * dx, y += free * dy, z += free * dz;
                if (rng.uniform() >= p.albedo) break;  // absorbed
                ++scatterings;
                // New direction: HG about the old one (rotation by an orthonormal basis).
                const double mu = sampleHenyeyGreenstein(rng.uniform(), p.g);
                const double phi = 2.0 * kPi * rng.uniform(), st = std::sqrt(1.0 - mu * mu);
                double ax = std::fabs(dx) < 0.9 ? 1.0 : 0.0, ay = 1.0 - ax;  // not parallel
                double ux = ay * dz, uy = -ax * dz, uz = ax * dy - ay * dx;  // a x d
                const double ul = std::sqrt(ux * ux + uy * uy + uz * uz);
                ux /= ul, uy /= ul, uz /= ul;
                const double vx = dy * uz - dz * uy, vy = dz * ux - dx * uz, vz = dx * uy - dy * ux;
                const double nx = st * (std::cos(phi) * ux + std::sin(phi) * vx) + mu * dx;
                const double ny = st * (std::cos(phi) * uy + std::sin(phi) * vy) + mu * dy;
                const double nz = st * (std::cos(phi) * uz + std::sin(phi) * vz) + mu * dz;
                const double l = std::sqrt(nx * nx + ny * ny + nz * nz);
                dx = nx / l, dy = ny / l, dz = nz / l;
            }
        }
        const double analog = double(escapedScattered) / n;
        const double analogError = std::sqrt(analog * (1.0 - analog) / n);
        // The table's own error on `scattered` is much smaller (forced collisions): 4 sigma of
        // the analog estimate bounds the difference.
        EXPECT_NEAR(t.scattered[0], analog, 4.0 * analogError) << "tau " << tau;
    }
}

TEST(ScatteringTable, DeterministicBySeedWhateverTheThreadCount)
{
    ScatteringTableParams p = smallParams();
    p.tauBins = 3;
    p.photonsPerTau = 3 * kPhotonsPerChunk;
    p.threads = 1;
    const ScatteringTable a = buildScatteringTable(p);
    p.threads = 2;
    const ScatteringTable b = buildScatteringTable(p);
    p.threads = 5;
    const ScatteringTable c = buildScatteringTable(p);
    EXPECT_EQ(a.P, b.P);  // bitwise
    EXPECT_EQ(a.P, c.P);
    EXPECT_EQ(a.scattered, c.scattered);
    p.seed = 2;
    EXPECT_NE(buildScatteringTable(p).P, a.P);  // and the seed does something
}

TEST(ScatteringTable, IsotropicForGZeroInTheThinLimit)
{
    ScatteringTableParams p = smallParams();
    p.g = 0.0;
    p.tauBins = 1;
    p.tauMin = p.tauMax = 0.005;
    p.photonsPerTau = 1 << 18;
    const ScatteringTable t = buildScatteringTable(p);
    const double mean = t.scattered[0] / (4.0 * kPi);
    double chi2 = 0.0;
    for (int j = 0; j < t.thetaBins(); ++j) {
        // Anisotropy left at tau = 0.005: the escape attenuation differs by < tau/a between
        // forward and backward, 0.8 %; plus 4 standard errors of statistics.
        EXPECT_NEAR(t.at(0, j), mean, 4.0 * t.standardError[j] + 0.01 * mean) << "bin " << j;
        chi2 += std::pow((t.at(0, j) - mean) / t.standardError[j], 2);
    }
    EXPECT_LT(chi2, 70.0);  // 35 degrees of freedom: P(chi^2 > 70) < 1e-3
    // A forward-peaked g = 0.6 table fails the same test by far.
    p.g = 0.6;
    const ScatteringTable f = buildScatteringTable(p);
    EXPECT_GT(f.at(0, 0), 5.0 * f.scattered[0] / (4.0 * kPi));
}

TEST(ScatteringTable, ThickCellReflectsMoreThanItTransmitsEvenForGZero)
{
    // The documented anisotropy of the cell itself: at tau = 5 light entering from one side is
    // mostly reflected back (theta ~ 180 deg), even with an isotropic phase function.
    ScatteringTableParams p = smallParams();
    p.g = 0.0;
    p.tauBins = 1;
    p.tauMin = p.tauMax = 5.0;
    p.photonsPerTau = 1 << 15;
    const ScatteringTable t = buildScatteringTable(p);
    EXPECT_GT(t.at(0, t.thetaBins() - 1), 2.0 * t.at(0, 0));
}

TEST(ScatteringTable, AxesAndLookup)
{
    ScatteringTableParams p = smallParams();
    p.tauBins = 5;
    p.tauMin = 0.01;
    p.tauMax = 100.0;
    p.thetaBins = 8;
    p.photonsPerTau = kPhotonsPerChunk;
    const ScatteringTable t = buildScatteringTable(p);
    for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR(t.tau[i], 0.01 * std::pow(10.0, i), 1e-12 * t.tau[i]);  // log spacing
        EXPECT_NEAR(t.tauTexCoord(t.tau[i]), (i + 0.5) / 5, 1e-12);         // texel centres
    }
    EXPECT_NEAR(t.thetaEdge(8), kPi, 1e-15);
    double omega = 0.0;
    for (int j = 0; j < 8; ++j) omega += t.solidAngle(j);
    EXPECT_NEAR(omega, 4.0 * kPi, 1e-12);
    // At a texel centre the lookup returns the texel; between rows it interpolates linearly
    // in the texture coordinate (log tau); below tau_0 it scales linearly to 0.
    const double c3 = std::cos((3 + 0.5) * kPi / 8);
    EXPECT_NEAR(t.lookup(t.tau[2], c3), t.at(2, 3), 1e-7);
    EXPECT_NEAR(t.lookup(std::sqrt(t.tau[2] * t.tau[3]), c3), 0.5 * (t.at(2, 3) + t.at(3, 3)),
                1e-6);
    EXPECT_NEAR(t.lookup(0.5 * t.tau[0], c3), 0.5 * t.at(0, 3), 1e-7);
    EXPECT_EQ(t.lookup(0.0, c3), 0.0);
    EXPECT_NEAR(t.lookup(1e6, c3), t.at(4, 3), 1e-7);  // clamped at the last row
}

TEST(ScatteringTable, RejectsNonsense)
{
    ScatteringTableParams p = smallParams();
    p.tauMin = 0.0;  // log spacing cannot start at 0
    EXPECT_THROW(buildScatteringTable(p), std::invalid_argument);
    p.tauSpacing = TauSpacing::Linear;
    p.tauBins = 2;
    p.tauMax = 1.0;
    p.photonsPerTau = kPhotonsPerChunk;
    const ScatteringTable t = buildScatteringTable(p);
    for (int j = 0; j < t.thetaBins(); ++j) EXPECT_EQ(t.at(0, j), 0.0f);  // tau = 0: no light
    p.thetaBins = 0;
    EXPECT_THROW(buildScatteringTable(p), std::invalid_argument);
}
