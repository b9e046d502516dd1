// Star flux and sprite size: Pogson's law, the distance law through apparentMagnitudeAt, and the
// clamped, monotone sprite radius.

#include "physics/star_sprite.h"

#include <gtest/gtest.h>

#include <cmath>

#include "physics/photometry_stars.h"

namespace nebula {
namespace {

TEST(StarSprite, VZeroStarHasTheFluxScale)
{
    EXPECT_DOUBLE_EQ(starSpriteFlux(0.0, 0.0), kStarFluxScale);
}

TEST(StarSprite, FiveMagnitudesAreAHundredfold)
{
    // Pogson: exact by definition; 1e-12 allows the pow/exp rounding only.
    EXPECT_NEAR(starSpriteFlux(1.0, 0.0) / starSpriteFlux(6.0, 0.0), 100.0, 1e-12 * 100.0);
}

TEST(StarSprite, BrightnessIsInStops)
{
    EXPECT_NEAR(starSpriteFlux(3.0, 2.0) / starSpriteFlux(3.0, 0.0), 4.0, 1e-12);
}

TEST(StarSprite, TwiceTheDistanceIsAQuarterOfTheFlux)
{
    const double m1 = apparentMagnitudeAt(-2.0, 100.0);
    const double m2 = apparentMagnitudeAt(-2.0, 200.0);
    EXPECT_NEAR(starSpriteFlux(m2, 0.0) / starSpriteFlux(m1, 0.0), 0.25, 1e-12);
    // At 10 pc the apparent magnitude is the absolute one.
    EXPECT_NEAR(apparentMagnitudeAt(-2.0, 10.0), -2.0, 1e-12);
}

TEST(StarSprite, RadiusGrowsWithFluxAndIsClamped)
{
    EXPECT_DOUBLE_EQ(starSpriteRadiusPx(0.0), kStarMinRadiusPx);
    EXPECT_DOUBLE_EQ(starSpriteRadiusPx(1e-9), kStarMinRadiusPx);
    EXPECT_DOUBLE_EQ(starSpriteRadiusPx(1e9), kStarMaxRadiusPx);
    double previous = 0.0;
    for (double m = 12.0; m >= -8.0; m -= 0.5) {
        const double r = starSpriteRadiusPx(starSpriteFlux(m, 0.0));
        EXPECT_GE(r, previous) << "m = " << m;
        previous = r;
    }
    // A V = 0 star's halo reaches several pixels but stays inside the clamp.
    const double r0 = starSpriteRadiusPx(starSpriteFlux(0.0, 0.0));
    EXPECT_GT(r0, 4.0);
    EXPECT_LT(r0, kStarMaxRadiusPx);
}

TEST(StarSprite, NanFluxGivesTheMinimumSize)
{
    EXPECT_DOUBLE_EQ(starSpriteRadiusPx(std::nan("")), kStarMinRadiusPx);
}

}  // namespace
}  // namespace nebula

namespace nebula {
namespace {

// The bloom look (star_sprite.h): the reference flux is a V = 3 star's, stars up to it are
// unchanged, brighter ones widen as the fourth root of the flux up to the cap, and the sprite
// grows with them (Sirius ~2x), never past kStarBloomMaxRadiusPx.
TEST(StarSpriteBloom, WidensBrightStarsOnly)
{
    EXPECT_NEAR(kStarBloomReferenceFlux, starSpriteFlux(3.0, 0.0), 1e-15);
    EXPECT_EQ(starHaloSigmaPx(starSpriteFlux(3.0, 0.0), true), kStarHaloSigmaPx);
    EXPECT_EQ(starHaloSigmaPx(starSpriteFlux(6.0, 0.0), true), kStarHaloSigmaPx);
    EXPECT_EQ(starHaloSigmaPx(starSpriteFlux(-1.46, 0.0), false), kStarHaloSigmaPx);
    const double sirius = starSpriteFlux(-1.46, 0.0);
    EXPECT_NEAR(starHaloSigmaPx(sirius, true), kStarHaloSigmaPx * std::pow(10.0, 0.4 * 4.46 / 4.0),
                1e-12);
    EXPECT_EQ(starHaloSigmaPx(starSpriteFlux(-30.0, 0.0), true), kStarBloomMaxSigmaPx);
    EXPECT_EQ(starHaloFraction(starSpriteFlux(3.0, 0.0), true), kStarHaloFraction);
    EXPECT_NEAR(starHaloFraction(sirius, true), kStarHaloFraction + 0.12 * 0.4 * 4.46, 1e-12);
    EXPECT_EQ(starHaloFraction(sirius, false), kStarHaloFraction);
    EXPECT_EQ(starHaloFraction(starSpriteFlux(-30.0, 0.0), true), kStarBloomMaxFraction);
    EXPECT_GT(starSpriteRadiusPx(sirius, true), 1.8 * starSpriteRadiusPx(sirius, false));
    EXPECT_EQ(starSpriteRadiusPx(starSpriteFlux(6.0, 0.0), true),
              starSpriteRadiusPx(starSpriteFlux(6.0, 0.0), false));
    EXPECT_EQ(starSpriteRadiusPx(starSpriteFlux(-30.0, 0.0), true), kStarBloomMaxRadiusPx);
}

}  // namespace
}  // namespace nebula
