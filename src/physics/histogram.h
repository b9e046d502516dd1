#pragma once
// Histogram normalisation of an HDR frame (thesis 3.4.3, eq. 3.1):
//     K_out = (K - K_min) / (K_max - K_min)
// with K_min and K_max robust percentiles (default 0.1 % and 99.9 %) of the non-black samples,
// so a few hot pixels (a star, a firefly) or the empty sky cannot set the range. The log-spaced
// histogram the percentiles come from is kept as data (CSV output, the overlay, a GUI later).
// Mirrored on the GPU in shaders/common/histogram_normalization.glsl; tests compare the two.
//
// Two modes, because eq. 3.1 does not say what K is for a colour image:
//  - Luminance (the one to use): K is the pixel's luminance L; the pixel is scaled by L_out / L,
//    so every pixel keeps its chromaticity (the R:V:B ratios the physics computed) and only its
//    brightness is stretched.
//  - PerBand: eq. 3.1 on each band with that band's own K_min/K_max. Each band is stretched to
//    fill [0, 1] on its own, which is an automatic white balance: a red emission nebula comes out
//    grey-ish, and a colour that is darker than K_min in one band and not in the others changes
//    hue. Kept because astronomers stretch filter images this way, not as a default.
// No GL here.

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace nebula {

enum class HistogramNormalization { Off, Luminance, PerBand };

// "off" | "luminance" | "per_band"; returns false for anything else.
bool parseHistogramNormalization(const std::string& name, HistogramNormalization& out);
const char* histogramNormalizationName(HistogramNormalization mode);

// Linear sRGB / Rec. 709 luminance weights; our R, V, B bands are displayed as sRGB primaries.
constexpr double kLuminanceWeightR = 0.2126;
constexpr double kLuminanceWeightV = 0.7152;
constexpr double kLuminanceWeightB = 0.0722;
double luminance(const glm::dvec3& rgb);

// The histogram's channels: the three bands and the luminance.
enum HistogramChannel { kChannelR = 0, kChannelV = 1, kChannelB = 2, kChannelLuminance = 3 };
constexpr int kHistogramChannels = 4;
// Fixed so the overlay shader can hold the bins in a uniform array (histogram_overlay.glsl).
constexpr int kHistogramBins = 64;

struct HistogramSettings {
    double lowPercentile = 0.1;    // percent of the non-black samples below K_min
    double highPercentile = 99.9;  // percent below K_max
};

struct ImageHistogram {
    // kHistogramBins + 1 radiance values, equal steps in log2, spanning the smallest to the
    // largest positive sample of any channel: every positive value of every channel has a bin.
    std::vector<double> binEdges;
    std::array<std::vector<uint32_t>, kHistogramChannels> counts;  // per channel, per bin
    // Samples <= 0 (or not finite) per channel: in no bin and not in the percentiles.
    std::array<uint32_t, kHistogramChannels> blackCounts{};
    // K_min and K_max per channel: the percentiles of that channel's non-black samples
    // (0 when a channel has none).
    std::array<double, kHistogramChannels> low{};
    std::array<double, kHistogramChannels> high{};
    uint32_t sampleCount = 0;
    HistogramSettings settings;
};

// Histogram of `pixelCount` RGBA float pixels (alpha ignored). Percentiles interpolate linearly
// between order statistics (rank (n - 1) p / 100, as numpy's default).
ImageHistogram measureHistogram(const float* rgba, size_t pixelCount,
                                const HistogramSettings& settings = {});

// p percent of the sorted values `sorted` (non-empty), as measureHistogram defines it.
double percentileOfSorted(const std::vector<double>& sorted, double percent);

// Eq. 3.1 as K_out = (K - offset) * scale. A degenerate range (K_max <= K_min, a flat image)
// maps K_max to 1 instead of dividing by zero; an all-black one (K_max <= 0) is the identity.
struct NormalizationMap {
    double offset = 0.0;
    double scale = 1.0;
    double apply(double K) const { return (K - offset) * scale; }
};
NormalizationMap normalizationMap(double Kmin, double Kmax);

// The range the post pass uses: one map per band and one for the luminance.
struct NormalizationRange {
    std::array<NormalizationMap, kHistogramChannels> maps;
    std::array<double, kHistogramChannels> Kmin{};  // as measured, for the CSV and the overlay
    std::array<double, kHistogramChannels> Kmax{};
};
NormalizationRange normalizationRange(const ImageHistogram& histogram);

// The normalised pixel; negative results (below K_min) are clamped to 0: negative radiance is
// not a colour. Off returns rgb unchanged. Luminance: black pixels (L <= 0) stay black.
glm::dvec3 normalizePixel(const glm::dvec3& rgb, HistogramNormalization mode,
                          const NormalizationRange& range);

// 2^stops per band: the per-band exposure of the post pass (on top of [render] exposure).
glm::dvec3 bandExposureScale(const glm::dvec3& stops);

}  // namespace nebula
