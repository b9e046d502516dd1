// IEEE 754 binary16 conversion, as the GPU stores R16F textures.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "data/Grid3.h"

namespace nebula {
namespace {

TEST(HalfFloat, KnownBitPatterns)
{
    EXPECT_EQ(floatToHalfBits(1.0f), 0x3C00);
    EXPECT_EQ(floatToHalfBits(-2.0f), 0xC000);
    EXPECT_EQ(floatToHalfBits(0.5f), 0x3800);
    EXPECT_EQ(floatToHalfBits(65504.0f), 0x7BFF);  // largest finite half
    EXPECT_EQ(floatToHalfBits(0.1f), 0x2E66);      // 0.0999755859375, nearest to 0.1
    EXPECT_EQ(floatToHalfBits(0.0f), 0x0000);
    EXPECT_EQ(floatToHalfBits(-0.0f), 0x8000);
    EXPECT_EQ(floatToHalfBits(std::ldexp(1.0f, -14)), 0x0400);     // smallest normal
    EXPECT_EQ(floatToHalfBits(std::ldexp(1.0f, -24)), 0x0001);     // smallest subnormal
    EXPECT_EQ(floatToHalfBits(std::ldexp(1023.0f, -24)), 0x03FF);  // largest subnormal
}

TEST(HalfFloat, RoundsToNearestEven)
{
    // 1 + 2^-11 lies exactly between 0x3C00 and 0x3C01: the tie goes to the even 0x3C00.
    EXPECT_EQ(floatToHalfBits(1.0f + std::ldexp(1.0f, -11)), 0x3C00);
    // 1 + 3 * 2^-11 lies between 0x3C01 and 0x3C02: the tie goes to the even 0x3C02.
    EXPECT_EQ(floatToHalfBits(1.0f + 3.0f * std::ldexp(1.0f, -11)), 0x3C02);
    // Just above a tie rounds up.
    EXPECT_EQ(floatToHalfBits(std::nextafter(1.0f + std::ldexp(1.0f, -11), 2.0f)), 0x3C01);
    // Subnormal ties: 2^-25 is half the smallest subnormal, rounds to even (zero); 1.5 * 2^-24
    // rounds to 2 * 2^-24.
    EXPECT_EQ(floatToHalfBits(std::ldexp(1.0f, -25)), 0x0000);
    EXPECT_EQ(floatToHalfBits(std::nextafter(std::ldexp(1.0f, -25), 1.0f)), 0x0001);
    EXPECT_EQ(floatToHalfBits(std::ldexp(3.0f, -25)), 0x0002);
    // A rounding carry out of the subnormals gives the smallest normal.
    EXPECT_EQ(floatToHalfBits(std::ldexp(2047.0f, -25)), 0x0400);
}

TEST(HalfFloat, OverflowUnderflowInfinityAndNaN)
{
    EXPECT_EQ(floatToHalfBits(65519.0f), 0x7BFF);  // below the midpoint to 2^16
    EXPECT_EQ(floatToHalfBits(65520.0f), 0x7C00);  // the midpoint: ties to even, i.e. inf
    EXPECT_EQ(floatToHalfBits(1e10f), 0x7C00);
    EXPECT_EQ(floatToHalfBits(-1e10f), 0xFC00);
    EXPECT_EQ(floatToHalfBits(std::numeric_limits<float>::infinity()), 0x7C00);
    EXPECT_EQ(floatToHalfBits(-std::numeric_limits<float>::infinity()), 0xFC00);
    EXPECT_EQ(floatToHalfBits(1e-30f), 0x0000);
    EXPECT_EQ(floatToHalfBits(-1e-30f), 0x8000);
    EXPECT_EQ(floatToHalfBits(std::numeric_limits<float>::denorm_min()), 0x0000);
    const uint16_t nan = floatToHalfBits(std::numeric_limits<float>::quiet_NaN());
    EXPECT_EQ(nan & 0x7C00, 0x7C00);
    EXPECT_NE(nan & 0x03FF, 0);
    // A signalling NaN whose payload sits only in the low float bits must stay a NaN too.
    uint32_t bits = 0x7F800001u;
    float snan;
    std::memcpy(&snan, &bits, sizeof snan);
    EXPECT_NE(floatToHalfBits(snan) & 0x03FF, 0);
}

TEST(HalfFloat, KnownValuesBack)
{
    EXPECT_EQ(halfBitsToFloat(0x3C00), 1.0f);
    EXPECT_EQ(halfBitsToFloat(0xC000), -2.0f);
    EXPECT_EQ(halfBitsToFloat(0x7BFF), 65504.0f);
    EXPECT_EQ(halfBitsToFloat(0x0001), std::ldexp(1.0f, -24));
    EXPECT_EQ(halfBitsToFloat(0x2E66), 0.0999755859375f);
    EXPECT_TRUE(std::signbit(halfBitsToFloat(0x8000)));
    EXPECT_EQ(halfBitsToFloat(0x7C00), std::numeric_limits<float>::infinity());
    EXPECT_EQ(halfBitsToFloat(0xFC00), -std::numeric_limits<float>::infinity());
    EXPECT_TRUE(std::isnan(halfBitsToFloat(0x7E00)));
    EXPECT_TRUE(std::isnan(halfBitsToFloat(0x7C01)));
}

TEST(HalfFloat, EveryNonNaNPatternRoundTripsExactly)
{
    int checked = 0;
    for (uint32_t b = 0; b <= 0xFFFF; ++b) {
        const uint16_t bits = uint16_t(b);
        const bool isNaN = (bits & 0x7C00) == 0x7C00 && (bits & 0x03FF) != 0;
        const float f = halfBitsToFloat(bits);
        if (isNaN) {
            ASSERT_TRUE(std::isnan(f)) << std::hex << b;
            ASSERT_TRUE(std::isnan(halfBitsToFloat(floatToHalfBits(f)))) << std::hex << b;
            continue;
        }
        ASSERT_EQ(floatToHalfBits(f), bits) << std::hex << b;
        ++checked;
    }
    EXPECT_EQ(checked, 65536 - 2 * 1023);  // all but the 2 x 1023 NaN patterns
}

TEST(HalfFloat, QuantisationErrorInNormalRangeIsAtMostHalfAnUlp)
{
    // A half has 11 significant bits, so rounding to nearest errs by at most 2^-11 relative.
    // Sweep 200k values log-uniformly over the normal range [2^-14, 65504].
    double worst = 0.0;
    const int count = 200000;
    for (int i = 0; i < count; ++i) {
        const double e = -14.0 + (std::log2(65504.0) + 14.0) * i / (count - 1);
        const float v = float(std::exp2(e));
        const float q = halfBitsToFloat(floatToHalfBits(v));
        worst = std::max(worst, std::fabs(double(q) - v) / v);
    }
    EXPECT_LE(worst, std::ldexp(1.0, -11));
    // And the sweep did reach the bound's order, i.e. it tested something.
    EXPECT_GT(worst, std::ldexp(1.0, -12));
}

TEST(HalfFloat, ConversionIsMonotonic)
{
    float previous = -70000.0f;
    for (float v = -70000.0f; v < 70000.0f; v += 3.7f) {
        EXPECT_LE(halfBitsToFloat(floatToHalfBits(previous)), halfBitsToFloat(floatToHalfBits(v)));
        previous = v;
    }
}

TEST(HalfFloat, QuantizeToHalfRoundsEveryValue)
{
    GridF g(3, 2, 1);
    const float values[6] = {0.1f, 1.0f, -2.5e-8f, 70000.0f, 3.14159f, 1e-6f};
    for (int i = 0; i < 6; ++i) g.values()[i] = values[i];
    quantizeToHalf(g);
    for (int i = 0; i < 6; ++i) {
        EXPECT_EQ(g.values()[i], halfBitsToFloat(floatToHalfBits(values[i]))) << i;
    }
    EXPECT_EQ(g.values()[0], 0.0999755859375f);
    EXPECT_TRUE(std::isinf(g.values()[3]));
}

}  // namespace
}  // namespace nebula
