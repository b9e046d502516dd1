// Emission-absorption compositing (thesis eqs. 2.1-2.3) and the per-pixel jitter hash.
#include "physics/compositing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

using nebula::pcgHash;
using nebula::pixelJitter;
using nebula::RadianceAccumulator;
using nebula::segmentEscapeFraction;

TEST(SegmentEscapeFraction, ExactAtZero)
{
    EXPECT_EQ(segmentEscapeFraction(0.0), 1.0);  // the series' constant term, exactly
}

TEST(SegmentEscapeFraction, ContinuousAcrossSeriesSwitch)
{
    // The series is used below |x| = 1e-4 where its truncation error is x^3/24 ~ 4e-14; the
    // two sides of the switch must agree to that plus a few ulps.
    for (double edge : {1e-4, -1e-4}) {
        const double below = segmentEscapeFraction(std::nextafter(edge, 0.0));
        const double above = segmentEscapeFraction(std::nextafter(edge, 2.0 * edge));
        EXPECT_NEAR(below, above, 1e-13) << edge;
    }
}

TEST(SegmentEscapeFraction, MatchesDirectFormula)
{
    // Away from 0 the direct formula (1 - e^-x)/x loses only ~1e-16/x to cancellation, so for
    // x >= 1e-3 relative agreement to 1e-12 is what both should reach.
    for (double x : {1e-3, 0.01, 0.1, 0.5, 1.0, 2.0, 10.0, 100.0, 700.0}) {
        const double direct = (1.0 - std::exp(-x)) / x;
        EXPECT_NEAR(segmentEscapeFraction(x), direct, 1e-12 * direct) << x;
    }
    // Near 0 the series must match the Taylor expansion 1 - x/2 + x^2/6 - x^3/24 to its
    // truncation error: the x^3/24 it drops is 1.1e-15 at x = 3e-5, plus ~2 ulps of rounding.
    const double x = 3e-5;
    EXPECT_NEAR(segmentEscapeFraction(x), 1.0 - x / 2 + x * x / 6 - x * x * x / 24, 1.6e-15);
}

TEST(SegmentEscapeFraction, MonotoneDecreasing)
{
    // f is strictly decreasing on the reals; a kink at the series switch would show here.
    double previous = segmentEscapeFraction(-1.0);
    for (double x = -1.0 + 1e-5; x < 1.0; x += 1e-5) {
        const double f = segmentEscapeFraction(x);
        EXPECT_LE(f, previous) << x;
        previous = f;
    }
}

namespace {

const glm::dvec3 kSource(0.8, 0.5, 0.2);
const glm::dvec3 kSigma(3.0, 1.5, 0.25);

}  // namespace

TEST(RadianceAccumulator, SplittingHomogeneousMediumIsExact)
{
    // addSegment is the exact solution over a constant segment, so 1000 pieces must equal one
    // piece. The only error is rounding accumulated over 1000 steps (~1000 * 1e-16).
    const double length = 1.7;
    RadianceAccumulator one;
    one.addSegment(kSource, kSigma, length);
    RadianceAccumulator many;
    for (int i = 0; i < 1000; ++i) many.addSegment(kSource, kSigma, length / 1000);
    for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR(many.transmittance[b], one.transmittance[b], 1e-12);
        EXPECT_NEAR(many.radiance[b], one.radiance[b], 1e-12);
    }
}

TEST(RadianceAccumulator, TransmittanceMultiplies)
{
    // Beer-Lambert: T(a + b) = T(a) T(b); a product of two exps, a few ulps apart.
    const double a = 0.37;
    const double b = 1.21;
    RadianceAccumulator split;
    split.addSegment(kSource, kSigma, a);
    const glm::dvec3 ta = split.transmittance;
    split.addSegment(kSource, kSigma, b);
    RadianceAccumulator whole;
    whole.addSegment(kSource, kSigma, a + b);
    RadianceAccumulator onlyB;
    onlyB.addSegment(kSource, kSigma, b);
    for (int b2 = 0; b2 < 3; ++b2) {
        EXPECT_NEAR(whole.transmittance[b2], ta[b2] * onlyB.transmittance[b2], 1e-15);
        EXPECT_NEAR(split.transmittance[b2], whole.transmittance[b2], 1e-15);
    }
}

TEST(RadianceAccumulator, AnalyticConstantMedium)
{
    // Eq. 2.1 with constant j, sigma and no background: C = j/sigma (1 - e^-(sigma L)),
    // T = e^-(sigma L). One addSegment evaluates the same expression: agreement to ~1e-15.
    const double length = 2.3;
    RadianceAccumulator acc;
    acc.addSegment(kSource, kSigma, length);
    for (int b = 0; b < 3; ++b) {
        const double expected = kSource[b] / kSigma[b] * (1.0 - std::exp(-kSigma[b] * length));
        EXPECT_NEAR(acc.radiance[b], expected, 1e-14);
        EXPECT_NEAR(acc.transmittance[b], std::exp(-kSigma[b] * length), 1e-15);
    }
}

TEST(RadianceAccumulator, PureEmissionGivesSourceTimesLength)
{
    // sigma = 0 (ionised gas with no dust): the limit j L, exactly, and nothing absorbed.
    RadianceAccumulator acc;
    acc.addSegment(kSource, glm::dvec3(0.0), 0.6);
    acc.addSegment(kSource, glm::dvec3(0.0), 0.4);
    for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR(acc.radiance[b], kSource[b] * 1.0, 1e-15);  // two adds: one rounding each
        EXPECT_EQ(acc.transmittance[b], 1.0);
    }
}

TEST(RadianceAccumulator, FrontSegmentAttenuatesBack)
{
    // Eq. 2.2 order: the second segment is seen through the first. With an absorber in front
    // (no emission) the radiance is exactly T_front * C_back.
    RadianceAccumulator acc;
    acc.addSegment(glm::dvec3(0.0), kSigma, 0.5);
    acc.addSegment(kSource, kSigma, 1.0);
    RadianceAccumulator back;
    back.addSegment(kSource, kSigma, 1.0);
    for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR(acc.radiance[b], std::exp(-kSigma[b] * 0.5) * back.radiance[b], 1e-15);
    }
}

TEST(RadianceAccumulator, OpaqueNeedsAllBands)
{
    RadianceAccumulator acc;
    acc.transmittance = {1e-4, 1e-4, 2e-3};
    EXPECT_FALSE(acc.opaque(1e-3));  // blue still sees through
    acc.transmittance.b = 5e-4;
    EXPECT_TRUE(acc.opaque(1e-3));
    acc.transmittance = glm::dvec3(1e-3);
    EXPECT_FALSE(acc.opaque(1e-3));  // strictly below
}

TEST(PcgHash, KnownValues)
{
    // Computed outside C++ (Python, explicit & 0xffffffff after every product and sum) from
    // Jarzynski & Olano 2020's listing; pins the constants the GLSL copy must also use.
    EXPECT_EQ(pcgHash(0u), 129708002u);
    EXPECT_EQ(pcgHash(1u), 2831084092u);
    EXPECT_EQ(pcgHash(12345u), 4099845390u);
    EXPECT_EQ(pcgHash(0xffffffffu), 3861530882u);
}

namespace {

constexpr int kSide = 256;
constexpr double kCount = kSide * kSide;

}  // namespace

TEST(PixelJitter, UniformOnUnitInterval)
{
    double sum = 0.0;
    double sumSq = 0.0;
    double lo = 1.0;
    double hi = 0.0;
    for (uint32_t y = 0; y < kSide; ++y) {
        for (uint32_t x = 0; x < kSide; ++x) {
            const double u = pixelJitter(x, y, 7u);
            lo = std::min(lo, u);
            hi = std::max(hi, u);
            sum += u;
            sumSq += u * u;
        }
    }
    EXPECT_GE(lo, 0.0);
    EXPECT_LT(hi, 1.0);
    // For U(0,1): sd of the mean is sqrt(1/12 / N) = 1.1e-3 at N = 65536; allow 5 sd.
    const double mean = sum / kCount;
    EXPECT_NEAR(mean, 0.5, 5.6e-3);
    // sd of the sample variance is sqrt((1/80 - 1/144) / N) = 2.9e-4; allow 5 sd.
    const double variance = sumSq / kCount - mean * mean;
    EXPECT_NEAR(variance, 1.0 / 12.0, 1.5e-3);
    // A hash that ignored part of its input would not fill the interval: over 65536 draws the
    // extremes of U(0,1) lie within ~1e-4 of the ends (P(miss 1e-3) = e^-65).
    EXPECT_LT(lo, 1e-3);
    EXPECT_GT(hi, 1.0 - 1e-3);
}

namespace {

// Pearson correlation of pixelJitter under two index mappings over the 256^2 grid.
template <typename F>
double correlation(F pair)
{
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (uint32_t y = 0; y < kSide; ++y) {
        for (uint32_t x = 0; x < kSide; ++x) {
            const auto [a, b] = pair(x, y);
            sa += a;
            sb += b;
            saa += a * a;
            sbb += b * b;
            sab += a * b;
        }
    }
    const double cov = sab / kCount - sa / kCount * sb / kCount;
    const double va = saa / kCount - sa / kCount * sa / kCount;
    const double vb = sbb / kCount - sb / kCount * sb / kCount;
    return cov / std::sqrt(va * vb);
}

}  // namespace

// For independent draws the sample correlation has sd 1/sqrt(N) = 3.9e-3; 5 sd = 0.02.
constexpr double kMaxCorrelation = 0.02;

TEST(PixelJitter, SeedsDecorrelate)
{
    const double r = correlation([](uint32_t x, uint32_t y) {
        return std::pair{pixelJitter(x, y, 0u), pixelJitter(x, y, 1u)};
    });
    EXPECT_LT(std::abs(r), kMaxCorrelation);
    // And a seed actually changes the values (a hash that ignored it would give r = 1).
    EXPECT_NE(pixelJitter(3, 4, 0u), pixelJitter(3, 4, 1u));
}

TEST(PixelJitter, NeighboursDecorrelate)
{
    // Correlated neighbours would leave visible structure instead of noise in a jittered image.
    const double rx = correlation([](uint32_t x, uint32_t y) {
        return std::pair{pixelJitter(x, y, 5u), pixelJitter(x + 1, y, 5u)};
    });
    const double ry = correlation([](uint32_t x, uint32_t y) {
        return std::pair{pixelJitter(x, y, 5u), pixelJitter(x, y + 1, 5u)};
    });
    // Swapping x and y must not give the same value (the nesting breaks that symmetry).
    const double rs = correlation([](uint32_t x, uint32_t y) {
        return std::pair{pixelJitter(x, y, 5u), pixelJitter(y, x, 5u)};
    });
    EXPECT_LT(std::abs(rx), kMaxCorrelation);
    EXPECT_LT(std::abs(ry), kMaxCorrelation);
    // The diagonal x == y (256 of 65536 pairs) is identical in both, adding ~256/65536 = 4e-3.
    EXPECT_LT(std::abs(rs), kMaxCorrelation + 4e-3);
}

TEST(PixelJitter, Deterministic)
{
    // The GL image is reproduced pixel by pixel from (x, y, seed) alone.
    EXPECT_EQ(pixelJitter(10, 20, 3u), pixelJitter(10, 20, 3u));
    // Top 24 bits of the hash over 2^24, exactly what shaders/common/jitter.glsl computes in float.
    EXPECT_EQ(pixelJitter(10, 20, 3u),
              (pcgHash(10u + pcgHash(20u + pcgHash(3u))) >> 8) / 16777216.0);
}
