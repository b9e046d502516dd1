// Rendering tier: the scene files of tests/scenes rendered headless and compared with the
// reference images in tests/reference. Regenerate references (and say why in the commit) with
//   NEBULA_UPDATE_REFERENCES=1 ctest --test-dir build -L gl -R SceneImage
// which rewrites them and reports these tests as skipped (nothing was compared).
// Candidate and amplified diff images of a failing case land in build/tests/output/.

#include <gtest/gtest.h>

#include "GlTestSupport.h"
#include "app/SceneRenderer.h"

namespace nebula::test {
namespace {

// Each case is tests/scenes/<name>.toml with its reference tests/reference/<name>.png.
class SceneImage : public ::testing::TestWithParam<const char*> {};

// Tolerances, in 8-bit sRGB levels. The references were made with Mesa llvmpipe on this project's
// CI machine kind; llvmpipe is deterministic there, but its JIT may fuse multiply-adds
// differently on another x86 CPU, moving float results by ~1e-7 relative per step. Over ~200
// compounding segments and a steep sRGB curve near black that stays well below one level on
// average and a few levels at worst, so:
//  - RMSE <= 0.75 level: any real change (a step rule, a missed half of the volume, wrong
//    blending order) moves whole regions by many levels and the RMSE by > 2;
//  - at most 0.5 % of pixels may differ by more than 3 levels (isolated edge pixels where a ray
//    just grazes the cube), and no pixel by more than 24.
constexpr double kMaxRmse = 0.75;
constexpr int kPerPixelLevels = 3;
constexpr double kMaxFractionOver = 0.005;
constexpr int kMaxAbs = 24;

TEST_P(SceneImage, MatchesReference)
{
    ASSERT_TRUE(haveGlContext());
    const std::string name = GetParam();
    const Scene scene = loadTestScene("scenes/" + name + ".toml");
    SceneRenderer renderer(scene);
    const FrameImages images = renderer.render(0);
    // Comparing a just-written reference with itself would prove nothing: skipped, not passed.
    if (rewriteReferenceIfAsked(name, images.ldr))
        GTEST_SKIP() << "references rewritten (NEBULA_UPDATE_REFERENCES): " << name;

    bool referenceFound = false;
    const ImageDifference d = compareWithReference(name, images.ldr, kPerPixelLevels, referenceFound);
    ASSERT_TRUE(referenceFound) << "no reference image for " << name << "; candidate written to "
                                << outputPath(name + ".candidate.png");
    EXPECT_LE(d.rmse, kMaxRmse) << name;
    EXPECT_LE(d.fractionOver, kMaxFractionOver) << name;
    EXPECT_LE(d.maxAbs, kMaxAbs) << name;
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneImage,
                         ::testing::Values("outside", "inside", "grazing", "two_nebulae",
                                           // the product's real paths (reflection/emission optics
                                           // with stars, multiple scattering, star sprites by
                                           // depth before the Milky Way, [lod] impostors): images
                                           // no code of ours computes at test time catch a bug
                                           // the GL path and its CPU mirror share
                                           "reflection", "multiple_scattering", "stars_and_sky",
                                           "lod_impostors"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace nebula::test
