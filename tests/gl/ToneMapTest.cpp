// The GPU post-process (exposure, tone curve, sRGB) against src/physics/tone_mapping on the
// frame's own HDR readback.

#include <gtest/gtest.h>

#include <cmath>

#include "GlTestSupport.h"
#include "render/core/SceneRenderer.h"

namespace nebula::test {
namespace {

TEST(GpuToneMap, MatchesCpuWithinOneLevel)
{
    ASSERT_TRUE(haveGlContext());
    for (ToneMap op : {ToneMap::Linear, ToneMap::Reinhard, ToneMap::Aces}) {
        Scene scene = loadTestScene("scenes/outside.toml");
        scene.render.toneMap = op;
        scene.render.exposure = 1.5;
        SceneRenderer renderer(scene);
        const FrameImages images = renderer.render(0);
        int worst = 0;
        for (size_t p = 0; p < images.ldr.rgba.size() / 4; ++p) {
            const glm::dvec3 hdr(images.hdr.rgba[4 * p], images.hdr.rgba[4 * p + 1],
                                 images.hdr.rgba[4 * p + 2]);
            const glm::dvec3 expected = toneMapPixel(hdr, scene.render.exposure, op);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(int(images.ldr.rgba[4 * p + c]) -
                                                 int(std::lround(255.0 * expected[c]))));
        }
        // GL converts to 8 bits by rounding, as lround does; float vs double pow() and the
        // conversion's own rounding may move a value across a level boundary: at most 1.
        EXPECT_LE(worst, 1) << toneMapName(op);
    }
}

}  // namespace
}  // namespace nebula::test
