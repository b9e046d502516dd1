// Blackbody star spectra in the render bands (Planck's law; DESIGN "Stars"): Wien and
// Stefan-Boltzmann as checks of the formula and constants, the colour of the Sun, the ordering
// with temperature, and the V-band normalisation.
#include "physics/photometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "physics/constants.h"

using namespace nebula;

namespace {

// Wavelength (m) of the maximum of B_lambda, by golden-section search in log lambda.
double peakWavelength(double t)
{
    double lo = std::log(1e-8), hi = std::log(1e-3);
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int i = 0; i < 200; ++i) {
        const double a = hi - r * (hi - lo), b = lo + r * (hi - lo);
        if (B_lambda(std::exp(a), t) > B_lambda(std::exp(b), t))
            hi = b;
        else
            lo = a;
    }
    return std::exp(0.5 * (lo + hi));
}

}  // namespace

TEST(Photometry, WienDisplacementLaw)
{
    for (double t : {3000.0, 5778.0, 10000.0, 30000.0}) {
        // Golden section converges to ~1e-8 relative in lambda (the peak is flat: B varies
        // quadratically there, so 1e-16 in B is 1e-8 in lambda); 1e-7 allows for that.
        EXPECT_NEAR(peakWavelength(t) * t / kWienB, 1.0, 1e-7) << t << " K";
        EXPECT_DOUBLE_EQ(wienPeakWavelength(t), kWienB / t);
    }
    EXPECT_NEAR(wienPeakWavelength(5778.0) * 1e9, 501.5, 0.1);  // the Sun peaks at ~501 nm
}

TEST(Photometry, StefanBoltzmannLaw)
{
    // pi * integral of B_lambda over all wavelengths = sigma T^4. Simpson in log lambda from
    // 10 nm to 1 cm with 4000 intervals: the integrand is smooth there and the tails beyond
    // hold < 1e-9 of the total at 5778 K, so 1e-7 is the quadrature's honest bound.
    const double t = 5778.0;
    const double a = std::log(1e-8), b = std::log(1e-2);
    const int n = 4000;
    const double h = (b - a) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double l = std::exp(a + i * h);
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * B_lambda(l, t) * l;  // d lambda = lambda d ln lambda
    }
    const double flux = kPi * sum * h / 3.0;
    EXPECT_NEAR(flux / (kStefanBoltzmann * std::pow(t, 4)), 1.0, 1e-7);
}

TEST(Photometry, ColourIsARatioOfPlanckFunctions)
{
    for (double t : {1000.0, 3500.0, 5778.0, 40000.0}) {
        const glm::dvec3 c = starColourRgb(t);
        const double v = B_lambda(kBandV.wavelengthNm * 1e-9, t);
        EXPECT_NEAR(c.r, B_lambda(kBandR.wavelengthNm * 1e-9, t) / v, 1e-12 * c.r);
        EXPECT_DOUBLE_EQ(c.g, 1.0);
        EXPECT_NEAR(c.b, B_lambda(kBandB.wavelengthNm * 1e-9, t) / v, 1e-12 * c.b);
    }
}

TEST(Photometry, SunIsNearlyWhite)
{
    // 5778 K peaks at 501 nm, between B (440) and V (549): B and V nearly equal, R lower.
    // Per unit wavelength: R/V = 0.806, B/V = 0.978 (in energy, not photon, units).
    const glm::dvec3 c = starColourRgb(5778.0);
    EXPECT_NEAR(c.r, 0.806, 0.005);
    EXPECT_NEAR(c.b, 0.978, 0.005);
    EXPECT_LT(std::max({c.r, c.g, c.b}) / std::min({c.r, c.g, c.b}), 1.3);
}

TEST(Photometry, HotterIsBluer)
{
    double lastBR = 0.0;
    for (double t = 1500.0; t < 1e5; t *= 1.1) {
        const glm::dvec3 c = starColourRgb(t);
        EXPECT_GT(c.b / c.r, lastBR) << t << " K";
        lastBR = c.b / c.r;
    }
    EXPECT_LT(starColourRgb(3000.0).b, starColourRgb(3000.0).r);    // M star: red
    EXPECT_GT(starColourRgb(30000.0).b, starColourRgb(30000.0).r);  // O/B star: blue
    // Rayleigh-Jeans limit: B_lambda ~ T / lambda^4, so B/V -> (549.45 / 440)^4 = 2.43.
    // At 1e8 K, h c / (lambda k T) ~ 3e-4 and the ratio is within ~3e-4 of its limit.
    EXPECT_NEAR(starColourRgb(1e8).b / std::pow(kBandV.wavelengthNm / 440.0, 4), 1.0, 1e-3);
}

TEST(Photometry, SpectrumIsNormalisedToTheVBand)
{
    const std::vector<double> s = starSpectrum({kBandB, kBandV, kBandR}, 9500.0, 40.0);
    ASSERT_EQ(s.size(), 3u);
    EXPECT_DOUBLE_EQ(s[1], 40.0);  // V band = luminosity
    EXPECT_GT(s[0], s[2]);         // an A star: more blue than red
    const glm::dvec3 rgb = starSpectrumRgb(9500.0, 40.0);
    EXPECT_DOUBLE_EQ(rgb.g, 40.0);
    EXPECT_DOUBLE_EQ(rgb.b, s[0]);
    EXPECT_DOUBLE_EQ(rgb.r, s[2]);
}

TEST(Photometry, ExtremeTemperaturesStayFinite)
{
    for (double t : {0.0, -5.0, 10.0, 50.0, 1e9}) {
        const glm::dvec3 c = starColourRgb(t);
        for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(c[i]) && c[i] >= 0.0) << t << " K";
        EXPECT_TRUE(std::isfinite(B_lambda(440e-9, t)));
    }
    // 10 K: B_lambda underflows to 0 in every band, but the colour, computed from the
    // exponents, is still finite (and enormously red).
    EXPECT_EQ(B_lambda(kBandV.wavelengthNm * 1e-9, 10.0), 0.0);
    EXPECT_GT(starColourRgb(10.0).r, 1e100);
}
