#include "render/core/HistogramOverlay.h"

#include <algorithm>
#include <cmath>

namespace nebula {

PixelRect histogramOverlayRect(int imageWidth, int imageHeight)
{
    const int margin = std::max(1, std::min(imageWidth, imageHeight) / 64);
    PixelRect rect;
    rect.width = std::min(imageWidth - 2 * margin, std::max(64, imageWidth / 4));
    rect.height = std::min(imageHeight - 2 * margin, std::max(32, imageHeight / 5));
    rect.width = std::max(rect.width, 1);
    rect.height = std::max(rect.height, 1);
    rect.x = margin;
    rect.y = std::max(0, imageHeight - margin - rect.height);
    return rect;
}

OverlayGraph histogramOverlayGraph(const ImageHistogram& histogram, const NormalizationRange& range)
{
    OverlayGraph graph;
    const auto& counts = histogram.counts[kChannelLuminance];
    if (counts.size() != size_t(kHistogramBins) || histogram.binEdges.size() < 2) return graph;
    const uint32_t most = *std::max_element(counts.begin(), counts.end());
    for (int b = 0; b < kHistogramBins; ++b)
        graph.bars[b] =
            most ? float(std::log1p(double(counts[b])) / std::log1p(double(most))) : 0.0f;
    const double lo = std::log2(histogram.binEdges.front());
    const double span = std::log2(histogram.binEdges.back()) - lo;
    auto across = [&](double K) {
        return K > 0.0 ? float(std::clamp((std::log2(K) - lo) / span, 0.0, 1.0)) : 0.0f;
    };
    graph.markerMin = across(range.Kmin[kChannelLuminance]);
    graph.markerMax = across(range.Kmax[kChannelLuminance]);
    return graph;
}

double percentileAtOverlay(const ImageHistogram& histogram, double across)
{
    const auto& counts = histogram.counts[kChannelLuminance];
    if (counts.size() != size_t(kHistogramBins)) return 0.0;
    double total = 0.0;
    for (const uint32_t c : counts) total += c;
    if (total <= 0.0) return 0.0;
    // Bins are equal steps across the graph (equal in log2 radiance).
    const double x = std::clamp(across, 0.0, 1.0) * kHistogramBins;
    const int whole = std::min(kHistogramBins, int(std::floor(x)));
    double below = 0.0;
    for (int b = 0; b < whole; ++b) below += counts[size_t(b)];
    if (whole < kHistogramBins) below += (x - whole) * counts[size_t(whole)];
    return 100.0 * below / total;
}

}  // namespace nebula
