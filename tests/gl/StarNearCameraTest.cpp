// Stars near the camera (issue 20, docs/precision.md): a catalogue star 400 pc from the Sun, seen
// from 1e-3 pc and from 1e-5 pc while the camera moves across its line of sight, must move
// smoothly where the double-precision projection puts it. The catalogue field's origin is the
// Sun, so a sprite position formed as (float star position) x (a model-view matrix carrying the
// 400 pc translation) is quantised to ~3e-5 pc: at 1e-3 pc that is a jump of pixels and a fixed
// offset, the failure this test was written against (it measured 0.5-10 px errors before the
// star pass became camera-relative).
//
// Built through buildSceneGraph from the real catalogue (catalogs/stars/stars.dat, fetched by
// tools/fetch-star-catalog), as `nebula render` builds it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>

#include "GlTestSupport.h"
#include "SkyProjection.h"
#include "data/StarCatalog.h"
#include "render/core/OffscreenRenderer.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/core/ShaderLibrary.h"

namespace nebula::test {
namespace {

constexpr int kWidth = 256;
constexpr int kHeight = 192;
constexpr double kFovDeg = 40.0;

std::string catalogPath() { return std::string(NEBULA_TESTS_DIR) + "/../catalogs/stars/stars.dat"; }

// 0.05 px: the bound. What is left once positions are camera-relative: the float
// rounding of the star-minus-camera difference (~1e-7 relative), the float view rotation
// (~1e-7 rad, 1e-5 px here) and the truncation of the sprite's halo at its box (< 1e-3 px).
TEST(StarNearCamera, MovesSmoothlyWherePredictedAt1e3And1e5Pc)
{
    ASSERT_TRUE(haveGlContext());
    ASSERT_TRUE(std::filesystem::is_regular_file(catalogPath()))
        << catalogPath() << " is missing: run tools/fetch-star-catalog";
    const StarCatalogLoad load = loadStarCatalog(catalogPath());
    ASSERT_TRUE(load.ok) << load.error;
    const Star* iotaOri = load.catalog.findByName("iot Ori");
    ASSERT_NE(iotaOri, nullptr);
    ASSERT_GT(glm::length(iotaOri->positionPc), 300.0);  // Hipparcos puts it ~400 pc out

    Scene scene;
    scene.stars.present = true;
    scene.stars.catalog = catalogPath();
    scene.stars.magLimit = 7.0;
    ShaderLibrary shaders;
    BuiltScene built = buildSceneGraph(scene, preferredVolumeTextureFormat(), shaders);
    OffscreenRenderer renderer(kWidth, kHeight, 1.0, shaders);
    renderer.setSceneContent(built.root.get());

    const glm::dvec3 star = iotaOri->positionPc;
    const glm::dvec3 out = glm::normalize(star);  // camera on the Sun's side of the star
    const glm::dvec3 across = glm::normalize(glm::cross(out, glm::dvec3(0.0, 0.0, 1.0)));
    for (double distance : {1e-3, 1e-5}) {
        double worst = 0.0;
        // 24 frames, each moving the camera 1/200 of the distance across the line of sight: the
        // star sweeps ~30 px, through many sub-pixel phases; the view direction is fixed and a
        // little off the star, so the star crosses the image off its centre.
        for (int frame = 0; frame < 24; ++frame) {
            const double shift = distance * (frame - 12) / 200.0;
            CameraPose pose;
            pose.eye = star - distance * out + shift * across;
            pose.lookAt = pose.eye + out + 0.15 * across + 0.1 * glm::dvec3(0.0, 0.0, 1.0);
            pose.up = glm::dvec3(0.0, 0.0, 1.0);
            renderer.setCamera(pose, kFovDeg);
            renderer.renderFrame();
            const HdrImage image = renderer.readHdr();
            const ScreenPoint want = projectPoint(pose, kFovDeg, kWidth, kHeight, star);
            ASSERT_TRUE(want.inFront);
            const glm::dvec2 seen = centroidNear(image, want.pixel, 16);
            const double error = glm::length(seen - want.pixel);
            worst = std::max(worst, error);
            EXPECT_LT(error, 0.05)
                << "at " << distance << " pc, frame " << frame << ": seen (" << seen.x << ", "
                << seen.y << "), predicted (" << want.pixel.x << ", " << want.pixel.y << ")";
        }
        std::printf("[StarNearCamera] %g pc from iot Ori: worst error %.4f px over 24 frames\n",
                    distance, worst);
    }
}

}  // namespace
}  // namespace nebula::test
