// Min/max picking on the histogram overlay (render/core/HistogramOverlay.h): a click where the
// graph draws K_min or K_max gives back the percentile that put it there, so picking the
// markers' own places changes nothing; picking elsewhere moves them where it was clicked.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "render/core/HistogramOverlay.h"

namespace nebula {
namespace {

// A frame of log-normally distributed grey radiance with a black sky around it.
ImageHistogram exampleHistogram(const HistogramSettings& settings)
{
    std::mt19937 rng(5);
    std::normal_distribution<double> logRadiance(0.0, 2.0);
    std::vector<float> rgba;
    for (int i = 0; i < 40000; ++i) {
        const float v = i % 4 == 0 ? 0.0f : float(std::exp2(logRadiance(rng)));
        rgba.insert(rgba.end(), {v, v, v, 1.0f});
    }
    return measureHistogram(rgba.data(), rgba.size() / 4, settings);
}

TEST(HistogramPicking, PickingAMarkersPlaceGivesItsPercentileBack)
{
    for (const HistogramSettings settings :
         {HistogramSettings{0.1, 99.9}, HistogramSettings{5.0, 80.0}, HistogramSettings{30, 60}}) {
        const ImageHistogram h = exampleHistogram(settings);
        const OverlayGraph graph = histogramOverlayGraph(h, normalizationRange(h));
        // Within a bin the samples are taken as spread evenly in log radiance: off by at most
        // the part of one bin's samples the true distribution puts elsewhere in it (measured:
        // at most 0.067 percentage points for these 30000 samples in 64 bins; 0.15 allowed).
        EXPECT_NEAR(percentileAtOverlay(h, graph.markerMin), settings.lowPercentile, 0.15);
        EXPECT_NEAR(percentileAtOverlay(h, graph.markerMax), settings.highPercentile, 0.15);
    }
}

TEST(HistogramPicking, EdgesAndEmptyHistograms)
{
    const ImageHistogram h = exampleHistogram(HistogramSettings{});
    EXPECT_EQ(percentileAtOverlay(h, 0.0), 0.0);
    EXPECT_EQ(percentileAtOverlay(h, 1.0), 100.0);
    EXPECT_EQ(percentileAtOverlay(h, -3.0), 0.0);
    EXPECT_EQ(percentileAtOverlay(h, 7.0), 100.0);
    EXPECT_NEAR(percentileAtOverlay(h, 0.5), 50.0, 5.0);  // the distribution is symmetric in log
    EXPECT_EQ(percentileAtOverlay(ImageHistogram{}, 0.5), 0.0);
}

}  // namespace
}  // namespace nebula
