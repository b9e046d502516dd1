// Post-processing of thesis 3.4.3 on the GPU: histogram normalisation (eq. 3.1) with K_min/K_max
// measured on demand from a sampled HDR frame and cached (HistogramCache), per-band exposure and
// the histogram overlay. Scenes are small emission_absorption ones: the whole file runs in
// seconds on llvmpipe.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include "GlTestSupport.h"
#include "render/core/HistogramCache.h"
#include "render/core/HistogramOverlay.h"
#include "render/core/SceneRenderer.h"

namespace nebula::test {
namespace {

Scene histogramScene(HistogramNormalization mode)
{
    Scene scene =
        loadTestScene("scenes/outside.toml");  // 160 x 128, one emission_absorption nebula
    scene.render.toneMap = ToneMap::Linear;  // the PNG then shows eq. 3.1 itself: 0 -> 0, 1 -> 255
    scene.render.exposure = 0.0;
    scene.render.histogramNormalization = mode;
    return scene;
}

glm::dvec3 rgbAt(const HdrImage& image, size_t p)
{
    return glm::dvec3(image.rgba[4 * p], image.rgba[4 * p + 1], image.rgba[4 * p + 2]);
}

double channelOf(const glm::dvec3& rgb, int channel)
{
    return channel == kChannelLuminance ? luminance(rgb) : rgb[channel];
}

// Fractions of the full frame's non-black values of `channel` below `lo` and above `hi`.
void fractionsOutside(const HdrImage& image, int channel, double lo, double hi, double& below,
                      double& above)
{
    size_t nonBlack = 0, under = 0, over = 0;
    for (size_t p = 0; p < image.rgba.size() / 4; ++p) {
        const double v = channelOf(rgbAt(image, p), channel);
        if (!(v > 0.0)) continue;
        ++nonBlack;
        under += v < lo;
        over += v > hi;
    }
    below = double(under) / double(nonBlack);
    above = double(over) / double(nonBlack);
}

TEST(HistogramNormalization, MapsTheMeasuredPercentilesToZeroAndOne)
{
    ASSERT_TRUE(haveGlContext());
    for (HistogramNormalization mode :
         {HistogramNormalization::Luminance, HistogramNormalization::PerBand}) {
        SCOPED_TRACE(histogramNormalizationName(mode));
        // 5 % and 95 % rather than the default 0.1 % / 99.9 %: a wrong range (plain min/max, a
        // mean) then misses by far more than the sampling error allowed below.
        Scene scene = histogramScene(mode);
        scene.render.histogramLowPercentile = 5.0;
        scene.render.histogramHighPercentile = 95.0;
        Scene rawScene = histogramScene(HistogramNormalization::Off);

        SceneRenderer rawRenderer(rawScene);
        const FrameImages raw = rawRenderer.render(0);
        SceneRenderer renderer(scene);
        const FrameImages normalised = renderer.render(0);
        const HistogramCache& cache = renderer.renderer().histogramCache();
        ASSERT_TRUE(cache.hasRange());
        const NormalizationRange& range = cache.range();

        // 1. The post pass applies eq. 3.1 with the cached range: its HDR output is the CPU's
        // normalizePixel of the un-normalised frame. float32 arithmetic on the GPU against
        // double here: a few ulps of values up to ~K_max / (K_max - K_min), hence 1e-5.
        double worst = 0.0;
        size_t zeros = 0, ones = 0, nonBlack = 0;
        for (size_t p = 0; p < raw.hdr.rgba.size() / 4; ++p) {
            const glm::dvec3 expected = normalizePixel(rgbAt(raw.hdr, p), mode, range);
            const glm::dvec3 got = rgbAt(normalised.hdr, p);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(got[c] - expected[c]) / (1.0 + expected[c]));
            // 2. In the PNG (linear curve): at or below K_min is 0, at or above K_max is 255.
            if (!(luminance(rgbAt(raw.hdr, p)) > 0.0)) continue;
            ++nonBlack;
            const uint8_t* ldr = &normalised.ldr.rgba[4 * p];
            const double v = mode == HistogramNormalization::Luminance
                                 ? luminance(expected)
                                 : std::min({expected.r, expected.g, expected.b});
            if (v <= 0.0) zeros += ldr[0] == 0 && ldr[1] == 0 && ldr[2] == 0;
            if (mode == HistogramNormalization::PerBand && v >= 1.0)
                ones += ldr[0] == 255 && ldr[1] == 255 && ldr[2] == 255;
        }
        EXPECT_LE(worst, 1e-5);
        EXPECT_GT(zeros, 0u);
        if (mode == HistogramNormalization::PerBand) {
            EXPECT_GT(ones, 0u);
        }

        // 3. The cached K_min, K_max are the 5 % / 95 % points of the full frame although only a
        // sample was read back (one texel per 2 x 2 block here): the fraction of the full
        // frame's non-black pixels outside each may differ from 5 % by the sampling error.
        // Random sampling of ~5000 texels has sigma = sqrt(0.05 * 0.95 / 5000) = 0.3 points;
        // 1 point (3 sigma) still tells a percentile from a min or max (0 %) or a 10 % point.
        const std::vector<int> checked = mode == HistogramNormalization::Luminance
                                             ? std::vector<int>{kChannelLuminance}
                                             : std::vector<int>{kChannelR, kChannelV, kChannelB};
        for (int c : checked) {
            double below = 0.0, above = 0.0;
            fractionsOutside(raw.hdr, c, range.Kmin[c], range.Kmax[c], below, above);
            std::cout << "[HistogramTest] " << histogramNormalizationName(mode) << " channel " << c
                      << ": K_min " << range.Kmin[c] << " K_max " << range.Kmax[c]
                      << "; full frame " << 100 * below << " % below, " << 100 * above
                      << " % above (" << cache.sampleWidth() << "x" << cache.sampleHeight()
                      << " samples of " << nonBlack << " non-black pixels)\n";
            EXPECT_NEAR(below, 0.05, 0.01) << "channel " << c;
            EXPECT_NEAR(above, 0.05, 0.01) << "channel " << c;
        }
    }
}

TEST(HistogramCache, MeasuresOnceThenOnlyWhenAsked)
{
    ASSERT_TRUE(haveGlContext());
    Scene scene = histogramScene(HistogramNormalization::Luminance);
    scene.animation.frames = 2;
    scene.animation.orbitDegrees =
        120.0;  // frame 1 sees the nebula from elsewhere: another histogram
    SceneRenderer renderer(scene);
    HistogramCache& cache = renderer.renderer().histogramCache();
    EXPECT_EQ(cache.readbackCount(), 0);

    auto timed = [&](int frame) {
        const auto start = std::chrono::steady_clock::now();
        renderer.renderFrame(frame);
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count();
    };
    timed(0);
    EXPECT_EQ(cache.readbackCount(), 1);  // the first frame measures
    const double firstKmin = cache.range().Kmin[kChannelLuminance];
    const double measureMs = cache.lastMeasurementMs();
    const double steadyMs = timed(1);
    EXPECT_EQ(cache.readbackCount(), 1);  // a steady frame does not, even from a new viewpoint
    EXPECT_EQ(cache.range().Kmin[kChannelLuminance], firstKmin);  // and the range is kept

    cache.requestHistogramUpdate();
    const double measuredMs = timed(1);
    EXPECT_EQ(cache.readbackCount(), 2);
    EXPECT_NE(cache.range().Kmin[kChannelLuminance], firstKmin);  // frame 1's own range
    timed(1);
    EXPECT_EQ(cache.readbackCount(), 2);
    std::cout << "[HistogramTest] frame with measurement " << measuredMs << " ms (readback + CPU "
              << "histogram " << measureMs << " ms), steady frame " << steadyMs << " ms\n";

    // Nothing uses the histogram: never measured.
    SceneRenderer plain(histogramScene(HistogramNormalization::Off));
    plain.renderFrame(1);
    plain.renderFrame(1);
    EXPECT_EQ(plain.renderer().histogramCache().readbackCount(), 0);

    // What steady normalised frames cost against plain ones (reported, not asserted: timings
    // on shared CI cores are noise; the readback count above is the contract).
    auto medianMs = [](SceneRenderer& r) {
        std::vector<double> ms;
        for (int i = 0; i < 7; ++i) {
            const auto start = std::chrono::steady_clock::now();
            r.renderFrame(1);
            ms.push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count());
        }
        std::nth_element(ms.begin(), ms.begin() + 3, ms.end());
        return ms[3];
    };
    const double plainMs = medianMs(plain), normalisedMs = medianMs(renderer);
    EXPECT_EQ(cache.readbackCount(), 2);
    std::cout << "[HistogramTest] median steady frame: normalised " << normalisedMs << " ms, plain "
              << plainMs << " ms\n";
}

TEST(BandExposure, ScalesEachBandByTwoToTheStops)
{
    ASSERT_TRUE(haveGlContext());
    Scene plainScene = histogramScene(HistogramNormalization::Off);
    Scene scene = plainScene;
    scene.render.bandExposure = glm::dvec3(1.0, -2.0, 0.5);
    SceneRenderer plainRenderer(plainScene), renderer(scene);
    const HdrImage plain = plainRenderer.render(0).hdr;
    const HdrImage graded = renderer.render(0).hdr;
    ASSERT_EQ(plain.rgba.size(), graded.rgba.size());
    const float scale[3] = {2.0f, 0.25f, float(std::sqrt(2.0))};
    size_t lit = 0;
    double worstB = 0.0;
    for (size_t p = 0; p < plain.rgba.size() / 4; ++p) {
        // Powers of two scale a float exactly; 2^0.5 is one float multiply, which GL rounds as
        // IEEE does on llvmpipe (equal) and within 1 ulp on hardware: 2^-23 relative.
        ASSERT_EQ(graded.rgba[4 * p + 0], plain.rgba[4 * p + 0] * scale[0]) << p;
        ASSERT_EQ(graded.rgba[4 * p + 1], plain.rgba[4 * p + 1] * scale[1]) << p;
        const float expectedB = plain.rgba[4 * p + 2] * scale[2];
        if (expectedB != 0.0f)
            worstB = std::max(worstB, std::abs(double(graded.rgba[4 * p + 2]) / expectedB - 1.0));
        else
            ASSERT_EQ(graded.rgba[4 * p + 2], 0.0f);
        ASSERT_EQ(graded.rgba[4 * p + 3], plain.rgba[4 * p + 3]);  // coverage untouched
        lit += plain.rgba[4 * p] > 0.0f;
    }
    EXPECT_LE(worstB, 1.2e-7);
    EXPECT_GT(lit, plain.rgba.size() / 16);  // the check saw a nebula, not an empty frame
}

TEST(HistogramOverlay, ChangesOnlyTheCorner)
{
    ASSERT_TRUE(haveGlContext());
    Scene plainScene = histogramScene(HistogramNormalization::Luminance);
    Scene scene = plainScene;
    scene.render.histogramOverlay = true;
    SceneRenderer plainRenderer(plainScene), renderer(scene);
    const FrameImages plain = plainRenderer.render(0);
    const FrameImages overlaid = renderer.render(0);
    const PixelRect rect = histogramOverlayRect(scene.render.width, scene.render.height);
    ASSERT_GT(rect.width, 0);
    size_t changedInside = 0, changedOutside = 0;
    for (int y = 0; y < plain.ldr.height; ++y)
        for (int x = 0; x < plain.ldr.width; ++x) {
            const size_t i = 4 * (size_t(y) * plain.ldr.width + x);
            const bool changed =
                !std::equal(&plain.ldr.rgba[i], &plain.ldr.rgba[i] + 3, &overlaid.ldr.rgba[i]);
            (rect.contains(x, y) ? changedInside : changedOutside) += changed;
        }
    EXPECT_EQ(changedOutside, 0u);
    // Bars, markers and the darkened backdrop: most of the rectangle, certainly a tenth.
    EXPECT_GT(changedInside, size_t(rect.width) * rect.height / 10);
    EXPECT_EQ(plain.hdr.rgba, overlaid.hdr.rgba);  // never in the EXR
    std::cout << "[HistogramTest] overlay " << rect.width << "x" << rect.height << " at (" << rect.x
              << ", " << rect.y << "): " << changedInside << " pixels changed\n";
}

}  // namespace
}  // namespace nebula::test
