// render.resolution_scale: the scene drawn at a fraction of the image size and up-sampled by
// the post-process must still be the same picture, only softer.

#include <gtest/gtest.h>

#include <cmath>

#include "GlTestSupport.h"
#include "render/core/SceneRenderer.h"

namespace nebula::test {
namespace {

double relativeRmse(const HdrImage& a, const HdrImage& b)
{
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        num += (a.rgba[i] - b.rgba[i]) * (a.rgba[i] - b.rgba[i]);
        den += b.rgba[i] * b.rgba[i];
    }
    return std::sqrt(num / den);
}

TEST(ResolutionScale, HalfResolutionIsTheSamePictureSofter)
{
    ASSERT_TRUE(haveGlContext());
    Scene scene = loadTestScene("scenes/outside.toml");
    const FrameImages full = SceneRenderer(scene).render(0);
    scene.render.resolutionScale = 0.5;
    const FrameImages half = SceneRenderer(scene).render(0);

    ASSERT_EQ(half.hdr.width, full.hdr.width);  // outputs keep the image size
    ASSERT_EQ(half.ldr.height, full.ldr.height);
    const double error = relativeRmse(half.hdr, full.hdr);
    std::printf("[ResolutionScale] 0.5 vs 1.0: relative RMSE %.4f\n", error);
    // Not identical (it really rendered fewer pixels) ...
    EXPECT_GT(error, 1e-3);
    // ... but close: halving the sampling rate of a 64^3 nebula that spans ~90 px blurs detail
    // of 1-2 px; measured 0.17 here. Beyond 0.25 the picture is shifted or mis-scaled.
    EXPECT_LT(error, 0.25);
}

}  // namespace
}  // namespace nebula::test
