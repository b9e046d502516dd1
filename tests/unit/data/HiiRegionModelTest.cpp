// The HII-region formulas (HiiRegionModel.h (H1)-(H7)) against values computed by hand, and the
// deterministic transcendentals they use against libm.

#include <gtest/gtest.h>

#include <cmath>

#include "data/DeterministicMath.h"
#include "data/HiiRegionModel.h"

namespace nebula {
namespace {

using namespace hii;

TEST(HiiRegionModel, StromgrenRadiusMatchesHandComputedValues)
{
    // (H1) by hand: 3 x 1e49 / (4 pi 100^2 x 2.6e-13) = 9.1819e56 cm^3, cube root 9.7195e18 cm
    // = 3.1499 pc (the textbook "about 3 pc for an O star in n = 100").
    EXPECT_NEAR(stromgrenRadiusPc(1e49, 100.0), 3.14989, 1e-4);
    // n0 x 10 shrinks it by 10^(2/3): 0.67862 pc.
    EXPECT_NEAR(stromgrenRadiusPc(1e49, 1000.0), 0.678623, 1e-5);
    // Q x 8 doubles it.
    EXPECT_NEAR(stromgrenRadiusPc(8e49, 100.0) / stromgrenRadiusPc(1e49, 100.0), 2.0, 1e-12);
}

TEST(HiiRegionModel, SpitzerRadiusMatchesHandComputedValues)
{
    // (H2) by hand: 7 c_s t / (4 R_S) = 7 x 1e6 cm/s x 3.15576e13 s / (4 x 3.08568e18 cm)
    // = 17.8975; R = 1 pc x 18.8975^(4/7) = 5.36258 pc.
    EXPECT_NEAR(spitzerRadiusPc(1.0, 10.0, 1.0), 5.36258, 1e-4);
    EXPECT_DOUBLE_EQ(spitzerRadiusPc(2.5, 10.0, 0.0), 2.5);  // starts at the Stromgren radius
    EXPECT_DOUBLE_EQ(spitzerRadiusPc(2.5, 10.0, -1.0), 2.5);
    // Late times: R ~ t^(4/7). For R_S = 0.01 pc at 10 and 80 Myr the bracket is 1.8e4 and
    // 1.4e5, so its "1 +" moves the ratio from 8^(4/7) = 3.2813 by < 3e-5.
    EXPECT_NEAR(spitzerRadiusPc(0.01, 10.0, 80.0) / spitzerRadiusPc(0.01, 10.0, 10.0),
                std::pow(8.0, 4.0 / 7.0), 2e-4);
}

TEST(HiiRegionModel, SpitzerSpeedIsTheDerivativeOfTheRadius)
{
    // (H3) against a central difference of (H2), in km/s (1 pc/Myr = 0.977792 km/s).
    const double rs = 0.7, cs = 10.0, t = 0.3, dt = 1e-6;
    const double dRdt =
        (spitzerRadiusPc(rs, cs, t + dt) - spitzerRadiusPc(rs, cs, t - dt)) / (2 * dt);
    const double kmsPerPcMyr = kParsecCm / kMyrS / kKmS;
    EXPECT_NEAR(spitzerSpeedKms(rs, spitzerRadiusPc(rs, cs, t), cs), dRdt * kmsPerPcMyr, 1e-6);
    EXPECT_DOUBLE_EQ(spitzerSpeedKms(rs, rs, cs), cs);  // the front starts at c_s
}

TEST(HiiRegionModel, IonisedDensityShellMassAndThickness)
{
    // (H4): at R = 4 R_S, n_i / n0 = 4^(-3/2) = 1/8.
    EXPECT_DOUBLE_EQ(ionizedDensityRatio(1.0, 4.0), 0.125);
    EXPECT_DOUBLE_EQ(ionizedDensityRatio(1.0, 0.5), 1.0);
    // (H5): 7/8 of the cloud inside R is in the shell.
    EXPECT_DOUBLE_EQ(sweptMassFraction(1.0, 4.0), 0.875);
    // (H6) by hand: (1 - 1/8) x 0.1^2 / (3 / 8) = 0.023333 of R.
    EXPECT_NEAR(shellThicknessFraction(1.0, 4.0, 1.0, 10.0), 0.0233333, 1e-7);
    // Mass balance behind (H6): 4 pi R^2 Delta n_sh = (4 pi / 3) R^3 n0 (H5), n_sh = n_i c_s^2 /
    // c_n^2.
    const double R = 4.0, delta = shellThicknessFraction(1.0, R, 1.0, 10.0) * R;
    const double nShell = ionizedDensityRatio(1.0, R) * 100.0;
    EXPECT_NEAR(R * R * delta * nShell, R * R * R / 3.0 * sweptMassFraction(1.0, R), 1e-12);
}

TEST(HiiRegionModel, LognormalWidthFromTheMachNumber)
{
    // (H7) by hand: sqrt(ln(1 + 0.4^2 x 4^2)) = sqrt(ln 3.56) = 1.126837.
    EXPECT_NEAR(lognormalSigma(4.0, 0.4), 1.126837, 1e-6);
    EXPECT_DOUBLE_EQ(lognormalSigma(0.0, 0.4), 0.0);  // no turbulence: a uniform cloud
}

TEST(HiiRegionModel, SoundCrossingTime)
{
    // 1 pc at 1 km/s: 3.0857e13 km / 1 km/s = 3.0857e13 s = 0.977792 Myr.
    EXPECT_NEAR(soundCrossingTimeMyr(1.0, 1.0), 0.977792, 1e-6);
}

TEST(DeterministicMath, LogPowSinCosAgreeWithLibm)
{
    // Ours are accurate to ~1 ulp; libm to < 1 ulp: they agree to a few 1e-16 relative.
    double worstLog = 0.0, worstPow = 0.0, worstTrig = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const double x = std::exp(-40.0 + 80.0 * i / 20000.0);
        worstLog = std::max(worstLog, std::fabs(logDeterministic(x) - std::log(x)) /
                                          std::max(1.0, std::fabs(std::log(x))));
        const double y = -3.0 + 6.0 * ((i * 7919) % 20000) / 20000.0;
        const double p = std::pow(x, y * 0.05);
        worstPow = std::max(worstPow, std::fabs(powDeterministic(x, y * 0.05) - p) / p);
        const double u = -2.0 + 4.0 * i / 20000.0 + 1e-7;
        double s, c;
        sinCos2Pi(u, s, c);
        worstTrig = std::max({worstTrig, std::fabs(s - std::sin(2 * M_PI * u)),
                              std::fabs(c - std::cos(2 * M_PI * u))});
    }
    EXPECT_LT(worstLog, 4e-16);
    EXPECT_LT(worstPow, 4e-15);   // exp(y ln x): ln x's rounding times |y ln x| <= 6
    EXPECT_LT(worstTrig, 2e-15);  // includes libm's own reduction of 2 pi u (u up to 2)
    double s, c;
    sinCos2Pi(0.25, s, c);
    EXPECT_EQ(s, 1.0);
    EXPECT_EQ(c, 0.0);  // exact at the quadrants: the reduction is exact
    sinCos2Pi(0.5, s, c);
    EXPECT_EQ(c, -1.0);
    EXPECT_EQ(logDeterministic(1.0), 0.0);
    EXPECT_TRUE(std::isnan(logDeterministic(-1.0)));
}

}  // namespace
}  // namespace nebula
