// Star photometry: magnitudes and fluxes, distance modulus, B-V temperatures, blackbody colours.

#include "physics/photometry_stars.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace nebula;

namespace {
double luminance(const glm::dvec3& rgb) { return 0.2126 * rgb.r + 0.7152 * rgb.g + 0.0722 * rgb.b; }
}  // namespace

TEST(PhotometryStars, FluxFollowsPogsonsRatio)
{
    EXPECT_DOUBLE_EQ(fluxRatioFromMagnitude(0.0), 1.0);
    // Five magnitudes are a factor of 100 by definition (Pogson 1856).
    EXPECT_NEAR(fluxRatioFromMagnitude(5.0), 0.01, 1e-15);
    EXPECT_NEAR(fluxRatioFromMagnitude(-1.44) / fluxRatioFromMagnitude(1.0), std::pow(10.0, 0.976),
                1e-12);
    for (double m = -2.0; m < 12.0; m += 0.37) {
        EXPECT_NEAR(magnitudeFromFluxRatio(fluxRatioFromMagnitude(m)), m, 1e-12);
    }
    EXPECT_TRUE(std::isinf(magnitudeFromFluxRatio(0.0)));
}

TEST(PhotometryStars, AbsoluteMagnitudeAndDistanceModulus)
{
    // At 10 pc (parallax 100 mas) apparent and absolute magnitude agree, by definition.
    EXPECT_NEAR(absoluteMagnitudeFromParallax(4.83, 100.0), 4.83, 1e-12);
    // Sirius, V = -1.44, parallax 379.21 mas: M = +1.45 (textbook value, to 0.01 mag).
    EXPECT_NEAR(absoluteMagnitudeFromParallax(-1.44, 379.21), 1.45, 0.01);
    EXPECT_TRUE(std::isnan(absoluteMagnitudeFromParallax(3.0, 0.0)));
    EXPECT_TRUE(std::isnan(absoluteMagnitudeFromParallax(3.0, -1.2)));
    EXPECT_NEAR(distanceModulus(10.0), 0.0, 1e-15);
    EXPECT_NEAR(distanceModulus(1000.0), 10.0, 1e-12);
    EXPECT_TRUE(std::isnan(distanceModulus(0.0)));
    // Seen from 1 pc instead of 2.637 pc a star is 2 log10(2.637)*2.5 = 2.106 mag brighter.
    const double m = absoluteMagnitudeFromParallax(-1.44, 379.21);
    EXPECT_NEAR(apparentMagnitudeAt(m, 1000.0 / 379.21), -1.44, 1e-12);
    EXPECT_NEAR(apparentMagnitudeAt(m, 1.0), -1.44 - 5.0 * std::log10(1000.0 / 379.21), 1e-12);
}

TEST(PhotometryStars, TemperatureFromBvFollowsBallesteros)
{
    // Eq. 14 evaluated by hand: 4600 (1/1.7 + 1/0.62) = 10124.8 K at B-V = 0.
    EXPECT_NEAR(temperatureFromBv(0.0), 4600.0 * (1.0 / 1.7 + 1.0 / 0.62), 1e-9);
    // The Sun (B-V = 0.653, Ramirez et al. 2012) has T_eff = 5772 K (IAU 2015 B3); Ballesteros
    // quotes his formula as good to a few per cent for such stars: 60 K is 1 %.
    EXPECT_NEAR(temperatureFromBv(0.653), 5772.0, 60.0);
    // Hotter for bluer, cooler for redder, everywhere in the clamped range.
    double previous = temperatureFromBv(kBvMin);
    for (double bv = kBvMin + 0.01; bv <= kBvMax; bv += 0.01) {
        const double t = temperatureFromBv(bv);
        EXPECT_LT(t, previous) << bv;
        previous = t;
    }
    // Clamped beyond the range: no pole at -0.67, no nonsense past +2.
    EXPECT_DOUBLE_EQ(temperatureFromBv(-3.0), temperatureFromBv(kBvMin));
    EXPECT_DOUBLE_EQ(temperatureFromBv(9.0), temperatureFromBv(kBvMax));
    EXPECT_TRUE(std::isfinite(temperatureFromBv(-0.674)));
    EXPECT_TRUE(std::isnan(temperatureFromBv(NAN)));
}

TEST(PhotometryStars, BlackbodyChromaticityLiesOnThePlanckianLocus)
{
    // CIE illuminant A is a 2856 K blackbody: x = 0.44757, y = 0.40745 (CIE 15:2004). The CMF
    // fit is good to about 1 % of each function, which moves x, y by a few 1e-3 at most.
    const glm::dvec3 a = blackbodyXyz(2856.0);
    const double sum = a.x + a.y + a.z;
    EXPECT_NEAR(a.x / sum, 0.44757, 0.003);
    EXPECT_NEAR(a.y / sum, 0.40745, 0.003);
    EXPECT_NEAR(a.y, 1.0, 1e-12);  // normalised to Y = 1
    // 6500 K is near D65 (x = 0.3127, y = 0.3290) but D65 lies 0.003 above the locus in y.
    const glm::dvec3 w = blackbodyXyz(6500.0);
    const double sw = w.x + w.y + w.z;
    EXPECT_NEAR(w.x / sw, 0.3135, 0.003);
    EXPECT_NEAR(w.y / sw, 0.3237, 0.003);
}

TEST(PhotometryStars, BlackbodyColoursAreUnitLuminanceAndOrdered)
{
    for (double t : {1500.0, 3000.0, 5772.0, 10000.0, 30000.0}) {
        const glm::dvec3 c = blackbodyLinearSrgb(t);
        EXPECT_NEAR(luminance(c), 1.0, 1e-12) << t;  // brightness belongs to the magnitude
        EXPECT_GE(c.r, 0.0) << t;
        EXPECT_GE(c.g, 0.0) << t;
        EXPECT_GE(c.b, 0.0) << t;
    }
    const glm::dvec3 red = blackbodyLinearSrgb(3000.0), blue = blackbodyLinearSrgb(20000.0);
    EXPECT_GT(red.r, red.g);
    EXPECT_GT(red.g, red.b);
    EXPECT_GT(blue.b, blue.g);
    EXPECT_GT(blue.g, blue.r);
    // Near 6500 K the blackbody is near the sRGB white: within 10 % per channel (the locus
    // passes just below D65, so not exactly white).
    const glm::dvec3 white = blackbodyLinearSrgb(6500.0);
    EXPECT_NEAR(white.r, 1.0, 0.1);
    EXPECT_NEAR(white.g, 1.0, 0.1);
    EXPECT_NEAR(white.b, 1.0, 0.1);
    // Ratio b/r rises with temperature: the colour never reverses.
    double previous = 0.0;
    for (double t = kBlackbodyMinK; t <= kBlackbodyMaxK; t *= 1.1) {
        const glm::dvec3 c = blackbodyLinearSrgb(t);
        const double ratio = c.b / c.r;
        EXPECT_GE(ratio, previous) << t;
        previous = ratio;
    }
}

TEST(PhotometryStars, StarColourFromBv)
{
    const glm::dvec3 rigel = starColourFromBv(-0.03), betelgeuse = starColourFromBv(1.50);
    EXPECT_GT(rigel.b, rigel.r);
    EXPECT_GT(betelgeuse.r, 2.0 * betelgeuse.b);
    // No B-V: the Sun's colour, not black or NaN.
    const glm::dvec3 unknown = starColourFromBv(NAN);
    const glm::dvec3 sun = starColourFromBv(kDefaultStarBv);
    EXPECT_EQ(unknown, sun);
    EXPECT_NEAR(luminance(unknown), 1.0, 1e-12);
    EXPECT_TRUE(std::isnan(blackbodyLinearSrgb(NAN).r));
}
