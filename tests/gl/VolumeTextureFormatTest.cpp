// Half and float volume textures hold the same half-rounded values, so the choice made per
// renderer (preferredVolumeTextureFormat) must not change a single pixel beyond filtering noise.

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "GlTestSupport.h"
#include "render/OffscreenRenderer.h"
#include "render/SceneGraphBuilder.h"
#include "render/ShaderLibrary.h"
#include "scene/CameraPath.h"

namespace nebula::test {
namespace {

HdrImage renderWith(const Scene& scene, VolumeTextureFormat format)
{
    ShaderLibrary shaders;
    BuiltScene built = buildSceneGraph(scene, format, shaders);
    OffscreenRenderer renderer(scene.render.width, scene.render.height, 1.0, shaders);
    renderer.setSceneContent(built.root.get());
    renderer.setCamera(cameraPoseAtFrame(scene, 0), scene.camera.fovDegrees);
    renderer.renderFrame();
    return renderer.readHdr();
}

TEST(VolumeTextureFormat, HalfAndFloatRenderTheSameImage)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = loadTestScene("scenes/outside.toml");
    const HdrImage half = renderWith(scene, VolumeTextureFormat::Half);
    const HdrImage full = renderWith(scene, VolumeTextureFormat::Float);
    double worst = 0.0, peak = 0.0;
    for (size_t i = 0; i < half.rgba.size(); ++i) {
        worst = std::max(worst, double(std::abs(half.rgba[i] - full.rgba[i])));
        peak = std::max(peak, double(std::abs(full.rgba[i])));
    }
    ASSERT_GT(peak, 0.01);  // the view shows the nebula
    // Same texel values, same sample points; the filter unit may convert half texels to float
    // in a different order of operations than float ones: allow 1e-5 of the peak (float noise
    // accumulated over ~100 segments), far below one 8-bit level.
    EXPECT_LT(worst, 1e-5 * peak);
}

}  // namespace
}  // namespace nebula::test

namespace nebula::test {
namespace {

// The fast rounding streamed steps use must be the reference rounding bit for bit, at every
// edge of its fast path (the normal-half range) and across random values.
TEST(VolumeTextureFormat, FastHalfRoundingIsTheReferenceRounding)
{
    auto same = [](float v) {
        const float fast = roundedToHalf(v);
        const float reference = halfBitsToFloat(floatToHalfBits(v));
        return std::memcmp(&fast, &reference, 4) == 0 || (std::isnan(fast) && std::isnan(reference));
    };
    for (float v : {0.0f, -0.0f, 6.1035156e-5f, 6.1035e-5f, 6.10352e-5f, 65504.0f, 65519.0f,
                    65520.0f, 1e30f, -1e30f, 1.0f, 1.00048828125f, 1.000732421875f,
                    std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::denorm_min()})
        EXPECT_TRUE(same(v)) << v;
    uint32_t state = 12345u;
    for (int i = 0; i < 2000000; ++i) {
        state = state * 1664525u + 1013904223u;
        float v;
        std::memcpy(&v, &state, 4);
        ASSERT_TRUE(same(v)) << "bits " << std::hex << state;
    }
}

}  // namespace
}  // namespace nebula::test
