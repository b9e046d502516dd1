// HDR -> display: exposure, tone curves and the sRGB transfer function.
#include "physics/tone_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace nebula;

TEST(ToneMapping, ParseAndName)
{
    for (ToneMap op : {ToneMap::Linear, ToneMap::Reinhard, ToneMap::Aces}) {
        ToneMap parsed = ToneMap::Linear;
        ASSERT_TRUE(parseToneMap(toneMapName(op), parsed)) << toneMapName(op);
        EXPECT_EQ(parsed, op);
    }
    ToneMap untouched = ToneMap::Reinhard;
    EXPECT_FALSE(parseToneMap("ACES", untouched));  // names are lower case, as in scene files
    EXPECT_FALSE(parseToneMap("", untouched));
    EXPECT_FALSE(parseToneMap("filmic", untouched));
    EXPECT_EQ(untouched, ToneMap::Reinhard);
}

TEST(ToneMapping, ExposureIsPowerOfTwo)
{
    // exp2 of small integers is exact in IEEE double.
    EXPECT_EQ(exposureScale(0.0), 1.0);
    EXPECT_EQ(exposureScale(3.0), 8.0);
    EXPECT_EQ(exposureScale(-2.0), 0.25);
    EXPECT_NEAR(exposureScale(0.5), std::sqrt(2.0), 1e-15);
}

TEST(ToneMapping, CurvesMonotoneAndInRange)
{
    for (ToneMap op : {ToneMap::Linear, ToneMap::Reinhard, ToneMap::Aces}) {
        double previous = applyToneCurve(op, 0.0);
        EXPECT_EQ(previous, 0.0) << toneMapName(op);  // black stays black, exactly
        for (double x = 1e-3; x < 100.0; x *= 1.01) {
            const double y = applyToneCurve(op, x);
            EXPECT_GE(y, previous) << toneMapName(op) << " x=" << x;
            EXPECT_GE(y, 0.0);
            EXPECT_LE(y, 1.0);
            previous = y;
        }
    }
}

TEST(ToneMapping, CurveValues)
{
    // Closed forms evaluated by hand; a few ulps of rounding.
    EXPECT_EQ(applyToneCurve(ToneMap::Linear, 0.25), 0.25);
    EXPECT_EQ(applyToneCurve(ToneMap::Linear, 4.0), 1.0);
    EXPECT_NEAR(applyToneCurve(ToneMap::Reinhard, 1.0), 0.5, 1e-16);
    EXPECT_NEAR(applyToneCurve(ToneMap::Reinhard, 3.0), 0.75, 1e-16);
    // ACES fit at 1: 2.54 / 3.16.
    EXPECT_NEAR(applyToneCurve(ToneMap::Aces, 1.0), 2.54 / 3.16, 1e-15);
    // Negative input (numerical noise) is treated as black, not as a negative colour.
    EXPECT_EQ(applyToneCurve(ToneMap::Reinhard, -0.5), 0.0);
    EXPECT_EQ(applyToneCurve(ToneMap::Aces, -0.5), 0.0);
}

TEST(ToneMapping, AcesSaturates)
{
    // The fit tends to 2.51/2.43 > 1; it crosses 1 near x = 7.24 and must be clamped there.
    EXPECT_EQ(applyToneCurve(ToneMap::Aces, 20.0), 1.0);
    EXPECT_EQ(applyToneCurve(ToneMap::Aces, 1e6), 1.0);
    EXPECT_LT(applyToneCurve(ToneMap::Aces, 5.0), 1.0);
    EXPECT_GT(applyToneCurve(ToneMap::Aces, 5.0), 0.97);  // 0.985 by hand: already saturating
    // Reinhard never reaches 1 for finite x (it only approaches it).
    EXPECT_LT(applyToneCurve(ToneMap::Reinhard, 1e6), 1.0);
}

TEST(Srgb, KnownValues)
{
    // 1.055 * 0.5^(1/2.4) - 0.055 to 16 digits; pow and the affine map cost ~2 ulps.
    EXPECT_NEAR(linearToSrgb(0.5), 0.7353569830524495, 4e-16);
    EXPECT_EQ(linearToSrgb(0.0), 0.0);
    EXPECT_NEAR(linearToSrgb(1.0), 1.0, 1e-15);
    EXPECT_NEAR(linearToSrgb(0.001), 0.01292, 1e-17);  // linear toe: 12.92 x
    EXPECT_NEAR(srgbToLinear(0.7353569830524495), 0.5, 1e-15);
    // Inputs are clamped to the displayable range.
    EXPECT_EQ(linearToSrgb(-1.0), 0.0);
    EXPECT_NEAR(linearToSrgb(7.0), 1.0, 1e-15);
}

TEST(Srgb, ContinuousAtBreakpoint)
{
    // The standard's rounded constants (0.0031308, 12.92, 0.055) leave a jump of 2.9e-8 at the
    // breakpoint, far below one 16-bit display step (1.5e-5); 1e-7 says it is no worse.
    const double toe = linearToSrgb(0.0031308);
    const double curve = linearToSrgb(std::nextafter(0.0031308, 1.0));
    EXPECT_NEAR(toe, curve, 1e-7);
    const double lin = srgbToLinear(0.04045);
    const double pow = srgbToLinear(std::nextafter(0.04045, 1.0));
    EXPECT_NEAR(lin, pow, 1e-8);  // same jump divided by the slope ~12.9
}

TEST(Srgb, RoundTrip)
{
    // Both directions are closed forms, so the round trip is exact to rounding (< 1e-12)...
    for (int i = 0; i <= 100000; ++i) {
        const double x = i / 100000.0;
        if (std::abs(x - 0.0031308) > 1e-8) {
            EXPECT_NEAR(srgbToLinear(linearToSrgb(x)), x, 1e-12) << x;
        }
        if (std::abs(x - 0.04045) > 1e-7) {
            EXPECT_NEAR(linearToSrgb(srgbToLinear(x)), x, 1e-12) << x;
        }
    }
    // ...except next to the breakpoints. The standard's rounded constants make the curve
    // branch at 0.0031308 start 2.9e-8 below the end of the linear toe, so the encoding is not
    // one-to-one there: linear values in a ~2.3e-9 window above 0.0031308 come back through the
    // inverse's toe, and encoded values in (0.040449936, 0.04045] through the other branch.
    // The error is bounded by those windows: 2.3e-9 in linear, the 2.9e-8 jump in encoded.
    for (double x = 0.0031308 - 1e-8; x < 0.0031308 + 1e-8; x += 1e-10) {
        EXPECT_NEAR(srgbToLinear(linearToSrgb(x)), x, 3e-9) << x;
    }
    for (double x = 0.04045 - 1e-7; x < 0.04045 + 1e-7; x += 1e-9) {
        EXPECT_NEAR(linearToSrgb(srgbToLinear(x)), x, 3e-8) << x;
    }
}

TEST(ToneMapping, PixelPipeline)
{
    // exposure -> curve -> sRGB per channel, each checked through the public pieces.
    const glm::dvec3 hdr(0.125, 2.0, -1.0);
    const glm::dvec3 out = toneMapPixel(hdr, 2.0, ToneMap::Reinhard);
    EXPECT_NEAR(out.r, linearToSrgb(0.5 / 1.5), 1e-15);
    EXPECT_NEAR(out.g, linearToSrgb(8.0 / 9.0), 1e-15);
    EXPECT_EQ(out.b, 0.0);  // negative HDR clamps to black
    // Linear at exposure 0 is plain sRGB encoding of the clamped value.
    const glm::dvec3 lin = toneMapPixel({0.5, 1.5, 0.0}, 0.0, ToneMap::Linear);
    EXPECT_NEAR(lin.r, 0.7353569830524495, 1e-15);
    EXPECT_NEAR(lin.g, 1.0, 1e-15);
    EXPECT_EQ(lin.b, 0.0);
    // One stop down halves the linear input.
    EXPECT_NEAR(toneMapPixel(glm::dvec3(1.0), -1.0, ToneMap::Linear).r, linearToSrgb(0.5), 1e-15);
}
