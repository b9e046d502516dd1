#pragma once
// What the post pass does to the linear frame before exposure and the tone curve (thesis
// 3.4.3): per-band exposure, then histogram normalisation (eq. 3.1) from a cached, on-demand
// measurement; and whether the histogram graph is drawn over the display image.

#include <glm/vec3.hpp>

#include "physics/histogram.h"
#include "scene/Scene.h"

namespace nebula {

struct PostGrading {
    glm::dvec3 bandExposureStops{0.0};  // R, V, B; on top of the scene exposure
    HistogramNormalization normalization = HistogramNormalization::Off;
    HistogramSettings histogram;  // the percentiles that become K_min and K_max
    bool overlay = false;         // histogram graph in the LDR image's corner
};

inline PostGrading postGradingFrom(const RenderSettings& render)
{
    PostGrading grading;
    grading.bandExposureStops = render.bandExposure;
    grading.normalization = render.histogramNormalization;
    grading.histogram.lowPercentile = render.histogramLowPercentile;
    grading.histogram.highPercentile = render.histogramHighPercentile;
    grading.overlay = render.histogramOverlay;
    return grading;
}

}  // namespace nebula
