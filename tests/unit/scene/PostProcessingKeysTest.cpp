// The [render] post-processing keys (thesis 3.4.3): band_exposure, histogram_normalization, the
// percentiles and histogram_overlay, read into RenderSettings and refused when wrong.

#include <gtest/gtest.h>

#include "scene/SceneLoader.h"

namespace nebula {
namespace {

SceneLoadResult load(const std::string& renderBody)
{
    return loadSceneString("[render]\n" + renderBody + "[camera]\n", "post.toml");
}

std::string firstError(const SceneLoadResult& result)
{
    return result.errors.empty() ? "" : result.errors[0].format();
}

TEST(PostProcessingKeys, DefaultsChangeNothing)
{
    const SceneLoadResult r = load("");
    ASSERT_TRUE(r.errors.empty()) << firstError(r);
    EXPECT_EQ(r.scene.render.histogramNormalization, HistogramNormalization::Off);
    EXPECT_EQ(r.scene.render.bandExposure, glm::dvec3(0.0));
    EXPECT_EQ(r.scene.render.histogramLowPercentile, 0.1);
    EXPECT_EQ(r.scene.render.histogramHighPercentile, 99.9);
    EXPECT_FALSE(r.scene.render.histogramOverlay);
}

TEST(PostProcessingKeys, ReadsEveryKey)
{
    const SceneLoadResult r = load(
        "band_exposure = [1.0, 0.0, -0.5]\nhistogram_normalization = \"per_band\"\n"
        "histogram_low_percentile = 1\nhistogram_high_percentile = 98.5\n"
        "histogram_overlay = true\n");
    ASSERT_TRUE(r.errors.empty()) << firstError(r);
    EXPECT_EQ(r.scene.render.bandExposure, glm::dvec3(1.0, 0.0, -0.5));
    EXPECT_EQ(r.scene.render.histogramNormalization, HistogramNormalization::PerBand);
    EXPECT_EQ(r.scene.render.histogramLowPercentile, 1.0);
    EXPECT_EQ(r.scene.render.histogramHighPercentile, 98.5);
    EXPECT_TRUE(r.scene.render.histogramOverlay);
}

TEST(PostProcessingKeys, RefusesBadValuesWithTheirLocation)
{
    struct Case {
        const char* body;
        const char* message;
    };
    const Case cases[] = {
        {"histogram_normalization = \"auto\"\n", "post.toml:2:27: render.histogram_normalization"},
        {"band_exposure = [1.0, 0.0]\n", "render.band_exposure"},
        {"band_exposure = [0.0, 30.0, 0.0]\n", "from -20 to 20"},
        {"histogram_low_percentile = -1\n", "render.histogram_low_percentile"},
        {"histogram_high_percentile = 101\n", "from 0 to 100"},
        {"histogram_low_percentile = 60\nhistogram_high_percentile = 40\n",
         "expected histogram_low_percentile < histogram_high_percentile, got 60.0 >= 40.0"},
        {"histogram_overlay = 1\n", "render.histogram_overlay"},
    };
    for (const Case& c : cases) {
        const SceneLoadResult r = load(c.body);
        ASSERT_FALSE(r.errors.empty()) << c.body;
        EXPECT_NE(firstError(r).find(c.message), std::string::npos)
            << c.body << " -> " << firstError(r);
    }
}

}  // namespace
}  // namespace nebula
