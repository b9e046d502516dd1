// Histogram normalisation (thesis eq. 3.1) on analytic images whose percentiles, bins and
// normalised values are known in closed form.

#include "physics/histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace nebula {
namespace {

void pushPixel(std::vector<float>& rgba, float r, float g, float b)
{
    rgba.insert(rgba.end(), {r, g, b, 1.0f});
}

// Grey ramp 1, 2, ..., n plus `black` zero pixels.
std::vector<float> greyRamp(int n, int black)
{
    std::vector<float> rgba;
    for (int i = 0; i < black; ++i) pushPixel(rgba, 0, 0, 0);
    for (int i = 1; i <= n; ++i) pushPixel(rgba, float(i), float(i), float(i));
    return rgba;
}

TEST(Histogram, PercentilesOfARampIgnoreBlackPixels)
{
    const std::vector<float> image = greyRamp(1000, 500);
    const ImageHistogram h = measureHistogram(image.data(), image.size() / 4, {0.1, 99.9});
    // Rank (n - 1) p / 100 = 0.999 and 998.001 between the values 1..1000: 1.999 and 999.001.
    // The weights sum to 1 only up to double rounding (~1e-16), hence 1e-9 relative.
    for (int c = 0; c < kHistogramChannels; ++c) {
        EXPECT_NEAR(h.low[c], 1.999, 1.999e-9) << c;
        EXPECT_NEAR(h.high[c], 999.001, 999.001e-9) << c;
        EXPECT_EQ(h.blackCounts[c], 500u);
        EXPECT_EQ(std::accumulate(h.counts[c].begin(), h.counts[c].end(), 0u), 1000u);
    }
    EXPECT_EQ(h.sampleCount, 1500u);
}

TEST(Histogram, OneHotPixelDoesNotSetTheRange)
{
    std::vector<float> image;
    for (int i = 0; i < 100000; ++i) pushPixel(image, 1.0f + i * 1e-5f, 1.0f, 1.0f);
    pushPixel(image, 1e6f, 1e6f, 1e6f);
    const ImageHistogram h = measureHistogram(image.data(), image.size() / 4);
    EXPECT_LT(h.high[kChannelR], 2.0);
    EXPECT_GT(h.high[kChannelR], 1.99);  // 99.9 % of a uniform 1..2 ramp
}

TEST(Histogram, PowersOfTwoFallIntoOneBinEach)
{
    // 2^0 .. 2^63 span log2 0..63 in 64 equal bins: value 2^k lies in bin k (the last edge is
    // inclusive), so every bin counts exactly one.
    std::vector<float> image;
    for (int k = 0; k < kHistogramBins; ++k) {
        const float v = std::ldexp(1.0f, k);
        pushPixel(image, v, v, v);
    }
    const ImageHistogram h = measureHistogram(image.data(), image.size() / 4);
    ASSERT_EQ(h.binEdges.size(), size_t(kHistogramBins + 1));
    EXPECT_NEAR(h.binEdges.front(), 1.0, 1e-12);
    EXPECT_NEAR(h.binEdges.back() / std::ldexp(1.0, 63), 1.0, 1e-12);
    for (int b = 0; b < kHistogramBins; ++b) EXPECT_EQ(h.counts[kChannelR][b], 1u) << b;
}

TEST(Histogram, NotFiniteSamplesCountAsBlack)
{
    std::vector<float> image = greyRamp(10, 0);
    pushPixel(image, std::numeric_limits<float>::quiet_NaN(), -1.0f,
              std::numeric_limits<float>::infinity());
    const ImageHistogram h = measureHistogram(image.data(), image.size() / 4);
    EXPECT_EQ(h.blackCounts[kChannelR], 1u);
    EXPECT_EQ(h.blackCounts[kChannelV], 1u);
    EXPECT_EQ(h.blackCounts[kChannelB], 1u);
    EXPECT_LE(h.high[kChannelB], 10.0);
}

TEST(Normalization, MapsThePercentilesToZeroAndOne)
{
    const std::vector<float> image = greyRamp(1000, 20);
    const ImageHistogram h = measureHistogram(image.data(), image.size() / 4, {1.0, 99.0});
    const NormalizationRange range = normalizationRange(h);
    for (HistogramNormalization mode :
         {HistogramNormalization::Luminance, HistogramNormalization::PerBand}) {
        const double lo = h.low[kChannelLuminance], hi = h.high[kChannelLuminance];
        const glm::dvec3 atMin = normalizePixel(glm::dvec3(lo), mode, range);
        const glm::dvec3 atMax = normalizePixel(glm::dvec3(hi), mode, range);
        const glm::dvec3 mid = normalizePixel(glm::dvec3(0.5 * (lo + hi)), mode, range);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(atMin[c], 0.0, 1e-9);  // eq. 3.1 in double precision
            EXPECT_NEAR(atMax[c], 1.0, 1e-9);
            EXPECT_NEAR(mid[c], 0.5, 1e-9);
        }
        // Below K_min is clamped, not negative.
        EXPECT_EQ(normalizePixel(glm::dvec3(0.5), mode, range), glm::dvec3(0.0));
    }
}

TEST(Normalization, LuminanceKeepsChromaticityPerBandDoesNot)
{
    // One colour at many brightnesses: a red nebula. Luminance mode keeps R:V:B; per band maps
    // every band of the ramp onto the same [0, 1] and turns it grey (the reason it is not the
    // default).
    const glm::dvec3 colour(0.8, 0.2, 0.05);
    std::vector<float> image;
    for (int i = 1; i <= 1000; ++i)
        pushPixel(image, float(colour.r * i), float(colour.g * i), float(colour.b * i));
    const ImageHistogram h = measureHistogram(image.data(), image.size() / 4);
    const NormalizationRange range = normalizationRange(h);
    const glm::dvec3 pixel = colour * 600.0;
    const glm::dvec3 lum = normalizePixel(pixel, HistogramNormalization::Luminance, range);
    EXPECT_NEAR(lum.g / lum.r, colour.g / colour.r, 1e-12);
    EXPECT_NEAR(lum.b / lum.r, colour.b / colour.r, 1e-12);
    const glm::dvec3 band = normalizePixel(pixel, HistogramNormalization::PerBand, range);
    // Float pixels (1e-7 relative) make the bands' percentiles differ slightly.
    EXPECT_NEAR(band.g, band.r, 1e-5);
    EXPECT_NEAR(band.b, band.r, 1e-5);
}

TEST(Normalization, DegenerateRanges)
{
    const NormalizationMap flat = normalizationMap(3.0, 3.0);
    EXPECT_DOUBLE_EQ(flat.apply(3.0), 1.0);  // a flat image maps to white, not to inf/NaN
    const NormalizationMap black = normalizationMap(0.0, 0.0);
    EXPECT_DOUBLE_EQ(black.apply(0.25), 0.25);  // all black: identity
    EXPECT_EQ(normalizePixel(glm::dvec3(0.0), HistogramNormalization::Luminance, {}),
              glm::dvec3(0.0));
    EXPECT_EQ(normalizePixel(glm::dvec3(2.0, 1.0, 0.5), HistogramNormalization::Off, {}),
              glm::dvec3(2.0, 1.0, 0.5));
}

TEST(Normalization, NamesRoundTrip)
{
    for (HistogramNormalization mode :
         {HistogramNormalization::Off, HistogramNormalization::Luminance,
          HistogramNormalization::PerBand}) {
        HistogramNormalization parsed = HistogramNormalization::Off;
        ASSERT_TRUE(parseHistogramNormalization(histogramNormalizationName(mode), parsed));
        EXPECT_EQ(parsed, mode);
    }
    HistogramNormalization unused;
    EXPECT_FALSE(parseHistogramNormalization("auto", unused));
}

TEST(BandExposure, IsTwoToTheStopsPerBand)
{
    const glm::dvec3 scale = bandExposureScale(glm::dvec3(1.0, -2.0, 0.5));
    EXPECT_EQ(scale.r, 2.0);
    EXPECT_EQ(scale.g, 0.25);
    EXPECT_DOUBLE_EQ(scale.b, std::sqrt(2.0));
}

}  // namespace
}  // namespace nebula
