// Automatic exposure (scene/AutoExposure.h): the brightness measure on images with known
// answers, and the adaptation against the analytic first-order filter it samples.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "scene/AutoExposure.h"

namespace nebula {
namespace {

HdrImage uniformImage(int w, int h, float value)
{
    HdrImage image;
    image.width = w;
    image.height = h;
    image.rgba.assign(size_t(w) * h * 4, value);
    return image;
}

TEST(AutoExposure, BrightnessIsTheMeanLogLuminanceOfTheLitPixels)
{
    // Grey 0.25: luminance 0.25 exactly (the Rec.709 weights sum to 1).
    EXPECT_NEAR(*frameLog2Luminance(uniformImage(8, 8, 0.25f)), -2.0, 1e-6);
    EXPECT_FALSE(frameLog2Luminance(uniformImage(8, 8, 0.0f)));
    // Three quarters black sky: the lit quarter alone sets it.
    HdrImage sky = uniformImage(8, 8, 0.0f);
    for (int i = 0; i < 16; ++i)
        for (int c = 0; c < 3; ++c) sky.rgba[size_t(i) * 4 + c] = 4.0f;
    EXPECT_NEAR(*frameLog2Luminance(sky), 2.0, 1e-6);
    // Two levels 2 stops apart, half the pixels each: the mean of the logs.
    HdrImage two = uniformImage(10, 10, 1.0f);
    for (int i = 0; i < 50; ++i)
        for (int c = 0; c < 3; ++c) two.rgba[size_t(i) * 4 + c] = 4.0f;
    EXPECT_NEAR(*frameLog2Luminance(two), 1.0, 1e-6);
    // A faint halo 12 stops below the bright pixels is left out; NaN is ignored.
    HdrImage halo = uniformImage(10, 10, 1.0f);
    for (int i = 0; i < 30; ++i)
        for (int c = 0; c < 3; ++c) halo.rgba[size_t(i) * 4 + c] = std::exp2(-12.0f);
    halo.rgba[size_t(40) * 4] = std::nanf("");
    EXPECT_NEAR(*frameLog2Luminance(halo), 0.0, 1e-6);
}

TEST(AutoExposure, ConstantBrightnessIsExposedToTheKey)
{
    const AutoExposure auto_(0.18, 1.0, 30.0);
    for (const int frame : {0, 1, 7, 8, 100, 1001})
        EXPECT_NEAR(auto_.exposureStops(frame, [](int) { return std::optional<double>(3.0); }),
                    std::log2(0.18) - 3.0, 1e-12);
    // Nothing lit: exposed as if at the key (no change), and clamped to +-20 stops.
    EXPECT_NEAR(auto_.exposureStops(5, [](int) { return std::optional<double>(); }), 0.0, 1e-12);
    EXPECT_EQ(auto_.exposureStops(5, [](int) { return std::optional<double>(-40.0); }), 20.0);
}

TEST(AutoExposure, AStepIsFollowedLikeAFirstOrderEyeAdaptation)
{
    // 1 s at 40 frames/s: probes every 10 frames. The view brightens by 6 stops at frame 200.
    const double fps = 40.0, tau = 1.0;
    const AutoExposure auto_(0.18, tau, fps);
    ASSERT_EQ(auto_.stepFrames(), 10);
    std::map<int, int> reads;
    auto probe = [&](int p) {
        ++reads[p];
        EXPECT_EQ(p % 10, 0) << "probe off the grid";
        return std::optional<double>(p >= 200 ? 6.0 : 0.0);
    };
    double previous = auto_.exposureStops(199, probe);
    EXPECT_NEAR(previous, std::log2(0.18), 1e-12);
    double largestFrameStep = 0.0;
    for (int f = 200; f <= 400; ++f) {
        const double e = auto_.exposureStops(f, probe);
        EXPECT_LE(e, previous + 1e-12) << "frame " << f;  // monotone: no overshoot, no ringing
        largestFrameStep = std::max(largestFrameStep, previous - e);
        previous = e;
        // Causal: nothing after the frame is read.
        for (const int p : auto_.probeFrames(f)) EXPECT_LE(p, f);
        // At the grid points f = 200 + j G the value is the first-order filter of the step
        // sampled on the grid (rectangle rule, weights w^age, w = e^(-G / (fps tau)), W points):
        // 6 (1 - w^j) / (1 - w^W), exactly (to rounding); the continuous filter
        // 6 (1 - e^(-t / tau)) is the same without the window's normalisation, so it stays within
        // 6 w^W / (1 - w^W) = 0.25 stops of it (the 4 % the three-time-constant window leaves out).
        if ((f - 200) % 10 == 0) {
            const int j = (f - 200) / 10;
            const double w = std::exp(-10.0 / (fps * tau));
            const int window = int(std::ceil(3.0 * tau * fps / 10.0)) + 1;
            const double sampled =
                j >= window ? 6.0 : 6.0 * (1.0 - std::pow(w, j)) / (1.0 - std::pow(w, window));
            const double adapted = std::log2(0.18) - e;
            EXPECT_NEAR(adapted, sampled, 1e-9) << "frame " << f;
            const double continuous = 6.0 * (1.0 - std::exp(-(f - 200) / fps / tau));
            EXPECT_NEAR(adapted, continuous,
                        6.0 * std::pow(w, window) / (1.0 - std::pow(w, window)) + 1e-9)
                << "frame " << f;
        }
    }
    // Three adaptation times after the step: within 5 % of the new level (plus the lag).
    EXPECT_NEAR(std::log2(0.18) - auto_.exposureStops(200 + 130, probe), 6.0, 0.05 * 6.0);
    // Smooth: one frame moves the exposure by at most a grid step's share of the jump.
    EXPECT_LT(largestFrameStep, 6.0 * (1.0 - std::exp(-10.0 / fps / tau)) / 10.0 * 1.5);
}

TEST(AutoExposure, BeforeTheFirstFrameTheFirstProbeStandsIn)
{
    const AutoExposure auto_(0.18, 0.5, 24.0);
    const auto frames = auto_.probeFrames(3);
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.front(), 0);
    EXPECT_NEAR(
        auto_.exposureStops(0, [](int p) { return std::optional<double>(p == 0 ? -1.0 : 9.0); }),
        std::log2(0.18) + 1.0, 1e-12);
}

}  // namespace
}  // namespace nebula
