// Half and float volume textures hold the same half-rounded values, so the choice made per
// renderer (preferredVolumeTextureFormat) must not change a single pixel beyond filtering noise.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "GlTestSupport.h"
#include "render/core/OffscreenRenderer.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/core/ShaderLibrary.h"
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
