#pragma once
// Where the histogram graph goes in the display image and what it shows: the luminance counts
// as bars (log of the count, so the thin tails that set K_min and K_max stay visible) and the
// positions of K_min and K_max. Drawn by shaders/common/histogram_overlay.glsl; no GL here.

#include <array>

#include "physics/histogram.h"

namespace nebula {

struct PixelRect {
    int x = 0;  // image pixels, top row first (as images are read back)
    int y = 0;
    int width = 0;
    int height = 0;
    bool contains(int px, int py) const
    {
        return px >= x && px < x + width && py >= y && py < y + height;
    }
};

// The bottom-left corner, a quarter of the width and a fifth of the height (at least 64 x 32
// pixels so the 64 bins stay readable, never more than the image).
PixelRect histogramOverlayRect(int imageWidth, int imageHeight);

struct OverlayGraph {
    std::array<float, kHistogramBins> bars{};  // heights in [0, 1]
    float markerMin = 0.0f;                    // K_min, K_max across the graph, in [0, 1]
    float markerMax = 1.0f;
};

OverlayGraph histogramOverlayGraph(const ImageHistogram& histogram,
                                   const NormalizationRange& range);

// Min/max picking on the graph (the viewer): the percentile of the non-black luminance samples
// below the radiance at `across` (0 left edge .. 1 right edge, log-spaced as the bars), what
// [render] histogram_low_percentile or _high_percentile must be for K_min or K_max to land there
// (within the bin: the counts are spread evenly in log radiance inside it). 0 for an empty
// histogram.
double percentileAtOverlay(const ImageHistogram& histogram, double across);

}  // namespace nebula
