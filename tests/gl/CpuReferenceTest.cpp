// GL ray caster against the double-precision CPU reference integrator (src/physics), on the
// very volume that was uploaded (half-rounded) and the same camera, step rule and jitter.

#include <gtest/gtest.h>

#include <cmath>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "physics/reference_integrator.h"
#include "render/core/SceneRenderer.h"
#include "scene/CameraPath.h"
#include "scene/NebulaPlacement.h"

namespace nebula::test {
namespace {

// A sampler over the half-rounded channels, as the 16-bit float texture holds them.
VolumeSampleFunction halfSampler(const VolumeLevel& level)
{
    auto density = std::make_shared<GridF>(level.density);
    auto emission = std::make_shared<GridF>(level.emission);
    quantizeToHalf(*density);
    quantizeToHalf(*emission);
    return [density, emission](const glm::dvec3& p) {
        return VoxelSample{sampleTrilinear(*density, p.x, p.y, p.z),
                           sampleTrilinear(*emission, p.x, p.y, p.z)};
    };
}

HdrImage cpuReference(const SceneRenderer& renderer, int stepsPerUnit)
{
    const Scene& scene = renderer.scene();
    std::vector<ReferenceVolume> volumes;
    for (size_t i = 0; i < scene.nebulae.size(); ++i) {
        const NebulaSettings& settings = scene.nebulae[i];
        volumes.push_back({halfSampler(renderer.built().nebulae[i].volume->finest()),
                           worldFromTexture(settings), settings.optics});
    }
    const PinholeCamera camera = sceneCamera(scene);
    IntegratorOptions options;
    options.stepsPerUnit = stepsPerUnit;
    options.jitter = scene.render.jitter;
    options.jitterSeed = scene.render.jitterSeed;
    return renderReference(volumes, camera, options);
}

struct RadianceError {
    double relativeRmse = 0.0;  // sqrt(sum |gl - ref|^2 / sum |ref|^2) over all RGB values
    double meanReference = 0.0;
    double coverage = 0.0;  // fraction of pixels with reference radiance > 1e-4
};

RadianceError radianceError(const HdrImage& gl, const HdrImage& ref)
{
    RadianceError e;
    double num = 0.0, den = 0.0, sum = 0.0;
    size_t covered = 0;
    const size_t pixels = size_t(ref.width) * ref.height;
    for (size_t p = 0; p < pixels; ++p) {
        double pixelSum = 0.0;
        for (int c = 0; c < 3; ++c) {
            const double r = ref.rgba[4 * p + c], g = gl.rgba[4 * p + c];
            num += (g - r) * (g - r);
            den += r * r;
            pixelSum += r;
        }
        sum += pixelSum;
        if (pixelSum > 1e-4) ++covered;
    }
    e.relativeRmse = std::sqrt(num / std::max(den, 1e-30));
    e.meanReference = sum / (3.0 * pixels);
    e.coverage = double(covered) / pixels;
    return e;
}

class CpuReference : public ::testing::TestWithParam<const char*> {};

// Same discretisation on both sides (segments, sample points, jitter, half-rounded voxels), so
// what remains is float vs double arithmetic along the ray and texture filtering. On llvmpipe,
// which interpolates float textures in float, we measured a relative RMSE of 3-6e-6 on all four
// scenes; the bound 1e-4 leaves a margin for other CPUs' JIT code while any real mismatch (a
// step rule, jitter, transform or blending difference) gives 1e-2 or more. Hardware GPUs
// interpolate with 8-bit fractional weights (moving a sample by up to 1/512 of a voxel
// difference), for which 1 % is the bound.
TEST_P(CpuReference, SameDiscretisationAgrees)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = loadTestScene(std::string("scenes/") + GetParam() + ".toml");
    SceneRenderer renderer(scene);
    const HdrImage gl = renderer.render(0).hdr;
    const HdrImage ref = cpuReference(renderer, scene.render.steps);
    const RadianceError e = radianceError(gl, ref);
    // Guards against a vacuous pass: the view must actually show the nebula.
    EXPECT_GT(e.coverage, 0.1) << GetParam();
    EXPECT_GT(e.meanReference, 1e-3) << GetParam();
    EXPECT_LT(e.relativeRmse, isLlvmpipe() ? 1e-4 : 1e-2) << GetParam();
    std::printf("[CpuReference] %s: relative RMSE %.3e, coverage %.2f\n", GetParam(),
                e.relativeRmse, e.coverage);
}

INSTANTIATE_TEST_SUITE_P(Scenes, CpuReference,
                         ::testing::Values("outside", "inside", "grazing", "two_nebulae"),
                         [](const auto& info) { return std::string(info.param); });

// The GL image at the scene's 96 segments per edge against a converged CPU integral (8x the
// segments): the discretisation error of that quality setting, stated here so a change of step
// rule that makes it worse is caught. Measured 1.3 % on this 64^3 nebula (one segment per
// 0.67 voxel; the error comes from sampling each segment at one point of a trilinear field);
// bound 3 %.
TEST(CpuReferenceConvergence, NinetySixStepsWithinThreePercentOfConverged)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = loadTestScene("scenes/outside.toml");
    SceneRenderer renderer(scene);
    const HdrImage gl = renderer.render(0).hdr;
    const HdrImage converged = cpuReference(renderer, 8 * scene.render.steps);
    const RadianceError e = radianceError(gl, converged);
    std::printf("[CpuReferenceConvergence] relative RMSE vs 8x steps: %.5f\n", e.relativeRmse);
    EXPECT_LT(e.relativeRmse, 0.03);
}

}  // namespace
}  // namespace nebula::test
