// [render]: the image and how it is made, including its post-processing (thesis 3.4.3).

#include "scene/SceneSchemaTable.h"
#include "scene/SceneText.h"

namespace nebula {

template <>
struct SchemaPart<RenderSettings> {
    static constexpr SchemaSection section = SchemaSection::Render;
    static RenderSettings& of(Scene& scene, NebulaSettings&) { return scene.render; }
};

namespace {

// [render] post-processing (thesis 3.4.3): src/physics/histogram.h, src/render/core/PostGrading.h.
void addPostProcessingKeys(KeyTable& t)
{
    using T = SchemaType;
    between(t.add(&RenderSettings::opacity, "opacity", T::Number, "",
                  "opacity control (thesis 3.4.3): the dust every view ray (and the star light "
                  "reaching the eye) passes through is this many times as dense, while the light "
                  "of the illuminating stars is left as swept; instant, not physical except at 1"),
            0, 100);
    between(t.add(&RenderSettings::bandExposure, "band_exposure", T::Vec3, "stops",
                  "per-band exposure (R, V, B) of the whole frame: each band is scaled by "
                  "2^stops before normalisation, on top of `exposure`; reaches the EXR too"),
            -20, 20);
    t.add(&RenderSettings::histogramNormalization, "histogram_normalization", T::String, "",
          "thesis eq. 3.1, K_out = (K - K_min) / (K_max - K_min), with K_min and K_max the "
          "percentiles below: \"luminance\" stretches each pixel's luminance and keeps its "
          "colour; \"per_band\" stretches each band on its own (a white balance: colours "
          "shift); measured on the first frame and kept until asked again; reaches the EXR too")
        .choices = histogramNormalizationChoices();
    between(t.add(&RenderSettings::histogramLowPercentile, "histogram_low_percentile", T::Number,
                  "%", "K_min: this percentage of the non-black pixels is darker"),
            0, 100);
    between(t.add(&RenderSettings::histogramHighPercentile, "histogram_high_percentile", T::Number,
                  "%", "K_max: this percentage of the non-black pixels is darker"),
            0, 100);
    t.add(&RenderSettings::histogramOverlay, "histogram_overlay", T::Bool, "",
          "draw the luminance histogram (log counts over log radiance, K_min and K_max marked) "
          "in the bottom-left corner of the PNG; never in the EXR");
}

}  // namespace

void addRenderKeys(KeyTable& t)
{
    using T = SchemaType;
    between(t.add(&RenderSettings::width, "width", T::Int, "px", "image width"), 16, 16384);
    between(t.add(&RenderSettings::height, "height", T::Int, "px", "image height"), 16, 16384);
    between(t.add(&RenderSettings::steps, "steps", T::Int, "",
                  "ray segments per cube edge of each nebula (quality against time)"),
            1, 4096);
    between(t.add(&RenderSettings::resolutionScale, "resolution_scale", T::Number, "",
                  "the scene is rendered at this fraction of width and height, then "
                  "up-sampled (quality against time)"),
            0.125, 1);
    between(t.add(&RenderSettings::exposure, "exposure", T::Number, "stops",
                  "HDR radiance is scaled by 2^exposure before tone mapping"),
            -20, 20);
    t.add(&RenderSettings::autoExposure, "auto_exposure", T::Bool, "",
          "eye adaptation along the animation: the exposure follows the brightness of the view "
          "(the mean log luminance of its lit pixels, measured every quarter of "
          "auto_exposure_seconds and smoothed over that time), a function of the camera path "
          "so that any frame range renders the same frames; `exposure` and a flight key's "
          "exposure then add to it as a compensation");
    positive(t.add(&RenderSettings::autoExposureKey, "auto_exposure_key", T::Number, "",
                   "auto_exposure: the luminance the view's mean log luminance is exposed to "
                   "(0.18: middle grey)"),
             10);
    between(t.add(&RenderSettings::autoExposureSeconds, "auto_exposure_seconds", T::Number, "s",
                  "auto_exposure: the adaptation time: a step in brightness is followed to "
                  "within 37 % after this long, to within 5 % after three times it"),
            0.01, 600);
    t.add(&RenderSettings::toneMap, "tone_map", T::String, "", "tone curve from HDR to display")
        .choices = toneMapChoices();
    t.add(&RenderSettings::jitter, "jitter", T::Bool, "",
          "offset each pixel's ray start to hide wood-grain banding");
    between(t.add(&RenderSettings::jitterSeed, "jitter_seed", T::Int, "",
                  "seed of the jitter pattern; a fixed seed gives identical frames"),
            0, 4294967295.0);
    t.add(&RenderSettings::background, "background", T::Colour, "linear RGB",
          "radiance behind everything");
    addPostProcessingKeys(t);
}

void addRenderRules(std::vector<SchemaRule>& rules)
{
    rules.push_back({SchemaSection::Render,
                     {"histogram_low_percentile", "histogram_high_percentile"},
                     "`histogram_low_percentile` < `histogram_high_percentile`",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const RenderSettings& r = scene.render;
                         if (r.histogramLowPercentile < r.histogramHighPercentile) return {};
                         return "expected histogram_low_percentile < histogram_high_percentile, "
                                "got " +
                                formatNumber(r.histogramLowPercentile) +
                                " >= " + formatNumber(r.histogramHighPercentile);
                     }});
}

}  // namespace nebula
