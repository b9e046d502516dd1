#include "physics/histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nebula {

bool parseHistogramNormalization(const std::string& name, HistogramNormalization& out)
{
    if (name == "off")
        out = HistogramNormalization::Off;
    else if (name == "luminance")
        out = HistogramNormalization::Luminance;
    else if (name == "per_band")
        out = HistogramNormalization::PerBand;
    else
        return false;
    return true;
}

const char* histogramNormalizationName(HistogramNormalization mode)
{
    switch (mode) {
        case HistogramNormalization::Off:
            return "off";
        case HistogramNormalization::Luminance:
            return "luminance";
        case HistogramNormalization::PerBand:
            return "per_band";
    }
    return "unknown";
}

double luminance(const glm::dvec3& rgb)
{
    return kLuminanceWeightR * rgb.r + kLuminanceWeightV * rgb.g + kLuminanceWeightB * rgb.b;
}

double percentileOfSorted(const std::vector<double>& sorted, double percent)
{
    const double rank = (double(sorted.size()) - 1.0) * std::clamp(percent, 0.0, 100.0) / 100.0;
    const size_t below = size_t(std::floor(rank));
    if (below + 1 >= sorted.size()) return sorted.back();
    const double t = rank - double(below);
    return sorted[below] + t * (sorted[below + 1] - sorted[below]);
}

ImageHistogram measureHistogram(const float* rgba, size_t pixelCount,
                                const HistogramSettings& settings)
{
    ImageHistogram h;
    h.settings = settings;
    h.sampleCount = uint32_t(pixelCount);
    std::array<std::vector<double>, kHistogramChannels> positive;
    for (auto& values : positive) values.reserve(pixelCount);
    for (size_t p = 0; p < pixelCount; ++p) {
        const glm::dvec3 rgb(rgba[4 * p], rgba[4 * p + 1], rgba[4 * p + 2]);
        const double channel[kHistogramChannels] = {rgb.r, rgb.g, rgb.b, luminance(rgb)};
        for (int c = 0; c < kHistogramChannels; ++c) {
            // `!(v > 0)` also catches NaN: a broken pixel must not become K_min.
            if (!(channel[c] > 0.0) || !std::isfinite(channel[c]))
                ++h.blackCounts[c];
            else
                positive[c].push_back(channel[c]);
        }
    }

    double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
    for (int c = 0; c < kHistogramChannels; ++c) {
        std::vector<double>& values = positive[c];
        if (values.empty()) continue;
        std::sort(values.begin(), values.end());
        smallest = std::min(smallest, values.front());
        largest = std::max(largest, values.back());
        h.low[c] = percentileOfSorted(values, settings.lowPercentile);
        h.high[c] = percentileOfSorted(values, settings.highPercentile);
    }

    // Bins equal in log2 (radiance spans decades); a flat or empty image still gets a valid,
    // non-empty span so the edges are always increasing.
    if (!(largest > 0.0)) smallest = largest = 1.0;
    double log2Lo = std::log2(smallest), log2Hi = std::log2(largest);
    if (log2Hi - log2Lo < 1e-6) {
        log2Lo -= 0.5;
        log2Hi += 0.5;
    }
    const double step = (log2Hi - log2Lo) / kHistogramBins;
    h.binEdges.resize(kHistogramBins + 1);
    for (int i = 0; i <= kHistogramBins; ++i) h.binEdges[i] = std::exp2(log2Lo + i * step);
    for (int c = 0; c < kHistogramChannels; ++c) {
        h.counts[c].assign(kHistogramBins, 0);
        for (double v : positive[c]) {
            const int bin = int(std::floor((std::log2(v) - log2Lo) / step));
            ++h.counts[c][std::clamp(bin, 0, kHistogramBins - 1)];
        }
    }
    return h;
}

NormalizationMap normalizationMap(double Kmin, double Kmax)
{
    NormalizationMap map;
    if (!(Kmax > 0.0)) return map;  // nothing to normalise: identity
    // A range narrower than float noise is a flat image: eq. 3.1 would divide by ~0.
    if (Kmax - Kmin > 1e-6 * Kmax) {
        map.offset = Kmin;
        map.scale = 1.0 / (Kmax - Kmin);
    } else {
        map.scale = 1.0 / Kmax;
    }
    return map;
}

NormalizationRange normalizationRange(const ImageHistogram& histogram)
{
    NormalizationRange range;
    for (int c = 0; c < kHistogramChannels; ++c) {
        range.Kmin[c] = histogram.low[c];
        range.Kmax[c] = histogram.high[c];
        range.maps[c] = normalizationMap(histogram.low[c], histogram.high[c]);
    }
    return range;
}

glm::dvec3 normalizePixel(const glm::dvec3& rgb, HistogramNormalization mode,
                          const NormalizationRange& range)
{
    switch (mode) {
        case HistogramNormalization::Off:
            return rgb;
        case HistogramNormalization::PerBand:
            return glm::dvec3(std::max(range.maps[kChannelR].apply(rgb.r), 0.0),
                              std::max(range.maps[kChannelV].apply(rgb.g), 0.0),
                              std::max(range.maps[kChannelB].apply(rgb.b), 0.0));
        case HistogramNormalization::Luminance: {
            const double L = luminance(rgb);
            if (!(L > 0.0)) return glm::dvec3(0.0);
            const double Lout = std::max(range.maps[kChannelLuminance].apply(L), 0.0);
            return rgb * (Lout / L);
        }
    }
    return rgb;
}

glm::dvec3 bandExposureScale(const glm::dvec3& stops)
{
    return glm::dvec3(std::exp2(stops.r), std::exp2(stops.g), std::exp2(stops.b));
}

}  // namespace nebula
