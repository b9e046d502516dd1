// Extinction law per band (Cardelli, Clayton & Mathis 1989; O'Donnell 1994; thesis 2.5.4):
// the band ratios DESIGN asks for, CCM's normalisation, its shape, and tau_opt = tau_sct / a.
#include "physics/extinction.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace nebula;

TEST(Extinction, BandRatiosAtRv31MeetTheDesignTargets)
{
    const double aB = A_lambda_over_A_V(kBandB.wavelengthNm, 3.1);
    const double aV = A_lambda_over_A_V(kBandV.wavelengthNm, 3.1);
    const double aR = A_lambda_over_A_V(kBandR.wavelengthNm, 3.1);
    // DESIGN: R_V = 3.1 gives A_B/A_V = 1.324 and A_R/A_V = 0.748; the brief allows 0.5 %.
    EXPECT_NEAR(aB / aV / 1.324, 1.0, 0.005);
    EXPECT_NEAR(aR / aV / 0.748, 1.0, 0.005);
    // The values themselves (CCM eq. 3 at 440 / 549.45 / 700 nm, computed independently):
    // 1e-4 is the rounding of the quoted digits; a wrong coefficient moves them by more.
    EXPECT_NEAR(aB, 1.3245, 1e-4);
    EXPECT_NEAR(aR, 0.7502, 1e-4);
    EXPECT_NEAR(aV, 1.0, 1e-12);  // V sits at CCM's normalisation point x = 1.82 um^-1
}

TEST(Extinction, RgbVectorIsInRenderOrder)
{
    const glm::dvec3 e = relativeExtinctionRgb(3.1);
    EXPECT_DOUBLE_EQ(e.r, A_lambda_over_A_V(700.0, 3.1));
    EXPECT_DOUBLE_EQ(e.g, A_lambda_over_A_V(1000.0 / 1.82, 3.1));
    EXPECT_DOUBLE_EQ(e.b, A_lambda_over_A_V(440.0, 3.1));
    EXPECT_GT(e.b, e.g);  // blue light is extinguished more: scattered light is blue
    EXPECT_GT(e.g, e.r);
    const std::vector<double> v = relativeExtinction({kBandB, kBandV, kBandR}, 3.1);
    ASSERT_EQ(v.size(), 3u);
    EXPECT_DOUBLE_EQ(v[0], e.b);
    EXPECT_DOUBLE_EQ(v[2], e.r);
}

TEST(Extinction, NormalisedToVForEveryRv)
{
    for (double rv : {2.1, 3.1, 4.0, 5.5}) {
        for (ExtinctionLaw law : {ExtinctionLaw::CCM89, ExtinctionLaw::ODonnell94})
            EXPECT_NEAR(A_lambda_over_A_V(kBandV.wavelengthNm, rv, law), 1.0, 1e-12);
    }
}

TEST(Extinction, LargerRvIsGreyer)
{
    // Denser clouds (larger grains) have larger R_V and a flatter law (thesis 2.5.4).
    double lastB = 1e9, lastR = 0.0;
    for (double rv : {2.5, 3.1, 4.0, 5.0, 6.0}) {
        const double b = A_lambda_over_A_V(kBandB.wavelengthNm, rv);
        const double r = A_lambda_over_A_V(kBandR.wavelengthNm, rv);
        EXPECT_LT(b, lastB);
        EXPECT_GT(r, lastR);
        lastB = b;
        lastR = r;
    }
}

TEST(Extinction, ShapeOfTheCurve)
{
    // Decreasing with wavelength from the near UV through the infrared.
    double last = 1e9;
    for (double nm = 300.0; nm <= 3300.0; nm *= 1.02) {
        const double a = A_lambda_over_A_V(nm, 3.1);
        EXPECT_LT(a, last) << nm << " nm";
        last = a;
    }
    // Near-infrared: A_K / A_V = 0.114 at 2.19 um (CCM eq. 2: 0.574 x^1.61 - 0.527 x^1.61 / R_V).
    EXPECT_NEAR(A_lambda_over_A_V(2190.0, 3.1), 0.1144, 5e-4);
    // The 2175 A bump: a local maximum between the near and the far UV.
    const double bump = A_lambda_over_A_V(1000.0 / 4.6, 3.1);
    EXPECT_GT(bump, A_lambda_over_A_V(1000.0 / 4.0, 3.1));
    EXPECT_GT(bump, A_lambda_over_A_V(1000.0 / 5.3, 3.1));
    // CCM's four pieces meet (nearly) continuously: the published coefficients leave relative
    // jumps of 6e-4 (x = 1.1), 1e-4 (x = 3.3) and 5e-5 (x = 8 um^-1). A mistyped coefficient
    // in a piece moves its end by far more than 2e-3.
    for (double x : {1.1, 3.3, 8.0}) {
        const double below = A_lambda_over_A_V(1000.0 / (x - 1e-9), 3.1);
        const double above = A_lambda_over_A_V(1000.0 / (x + 1e-9), 3.1);
        EXPECT_NEAR(below / above, 1.0, 2e-3) << "x = " << x;
    }
}

TEST(Extinction, ODonnellIsCloseToCcmInTheOptical)
{
    for (double nm : {400.0, 440.0, 500.0, 600.0, 700.0, 800.0}) {
        const double ccm = A_lambda_over_A_V(nm, 3.1, ExtinctionLaw::CCM89);
        const double od = A_lambda_over_A_V(nm, 3.1, ExtinctionLaw::ODonnell94);
        // O'Donnell's revision of CCM's optical fit moves it by up to 2.6 % (at 400 nm); a sign
        // slip in one of the nine coefficients moves it by far more.
        EXPECT_NEAR(od / ccm, 1.0, 0.03) << nm << " nm";
    }
    // ...but not identical: the option does something.
    EXPECT_NE(A_lambda_over_A_V(440.0, 3.1, ExtinctionLaw::CCM89),
              A_lambda_over_A_V(440.0, 3.1, ExtinctionLaw::ODonnell94));
}

TEST(Extinction, OpticalDepthFromScatteringDepth)
{
    EXPECT_DOUBLE_EQ(tau_opt(0.6, 0.6), 1.0);       // tau_opt = tau_sct / a
    EXPECT_DOUBLE_EQ(tau_opt(2.0, 1.0), 2.0);       // a = 1: no absorption, tau_opt = tau_sct
    EXPECT_TRUE(std::isfinite(tau_opt(1.0, 0.0)));  // a = 0 clamped, not a division by zero
    EXPECT_DOUBLE_EQ(tau_opt(0.0, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(sigma_sct(2.5, 4.0), 10.0);  // proportional to density
}
