// The [overlay] (issue 20; render/sky/SkyOverlay.h): a constellation line between two catalogue
// stars lands on both stars' sprites, and the overlay changes the display image only, never the
// HDR radiance the EXR is written from. Orion from the Sun (tests/scenes/overlay_orion.toml),
// Stellarium's catalogue and western sky culture (tools/fetch-stellarium-data).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>

#include "GlTestSupport.h"
#include "SkyProjection.h"
#include "data/SkyCulture.h"
#include "render/core/SceneRenderer.h"
#include "scene/SceneStarCatalog.h"

namespace nebula::test {
namespace {

bool haveStellarium()
{
    return std::filesystem::is_directory(std::string(NEBULA_TESTS_DIR) +
                                         "/../catalogs/stellarium/stars");
}

// 0.5 px: the bound. The ends are projected on the CPU in double, the sprites on the GPU
// from the same positions (StarField's camera-relative high/low floats): what is left is the
// centroid of a sprite next to fainter neighbours within 4 px (< 0.05 px for these bright stars).
TEST(SkyOverlay, AConstellationLineLandsOnBothItsStars)
{
    ASSERT_TRUE(haveGlContext());
    if (!haveStellarium())
        GTEST_SKIP() << "catalogs/stellarium/stars missing: run tools/fetch-stellarium-data";
    const Scene scene = loadTestScene("scenes/overlay_orion.toml");
    SceneRenderer renderer(scene);
    const CameraPose pose{scene.camera.position, scene.camera.lookAt, scene.camera.up};
    renderer.renderFrame(0, pose);
    const HdrImage image = renderer.renderer().readHdr();
    const SkyOverlay* overlay = renderer.renderer().skyOverlay();
    ASSERT_NE(overlay, nullptr);

    // Betelgeuse (HIP 27989) - Bellatrix (25336): a segment of Orion's figure.
    const std::shared_ptr<const StarCatalogLoad> stars = sharedStarCatalog(
        std::string(NEBULA_TESTS_DIR) + "/scenes/../../catalogs/stellarium/stars");
    ASSERT_TRUE(stars->ok) << stars->error;
    glm::dvec3 betelgeuse(0.0), bellatrix(0.0);
    for (const Star& s : stars->catalog.stars()) {
        if (s.hip == 27989) betelgeuse = s.positionPc;
        if (s.hip == 25336) bellatrix = s.positionPc;
    }
    ASSERT_GT(glm::length(betelgeuse), 0.0);
    ASSERT_GT(glm::length(bellatrix), 0.0);
    OverlayView view;
    view.pose = pose;
    view.fovYDegrees = scene.camera.fovDegrees;
    int landed = 0;
    for (const glm::dvec3& star : {betelgeuse, bellatrix}) {
        const std::optional<glm::dvec2> want =
            overlayPixelOf(view, image.width, image.height, star);
        ASSERT_TRUE(want);
        const glm::dvec2 seen = centroidNear(image, *want, 4);
        std::printf("[SkyOverlay] star at (%.3f, %.3f) px, sprite centroid (%.3f, %.3f)\n", want->x,
                    want->y, seen.x, seen.y);
        EXPECT_LT(glm::length(seen - *want), 0.5);
        // A drawn line piece ends there.
        double nearest = 1e9;
        for (const glm::dvec2& v : overlay->lineVertices())
            nearest = std::min(nearest, glm::length(v - *want));
        EXPECT_LT(nearest, 1e-6);
        landed += nearest < 1e-6;
    }
    EXPECT_EQ(landed, 2);
}

// The overlay is drawn into the display image after tone mapping: the HDR (EXR) image of the
// same frame is bitwise the one without it, and the display image is not.
TEST(SkyOverlay, TouchesTheDisplayImageOnly)
{
    ASSERT_TRUE(haveGlContext());
    if (!haveStellarium())
        GTEST_SKIP() << "catalogs/stellarium/stars missing: run tools/fetch-stellarium-data";
    Scene with = loadTestScene("scenes/overlay_orion.toml");
    Scene without = with;
    without.overlay = OverlaySettings{};
    SceneRenderer a(with), b(without);
    a.renderFrame(0);
    b.renderFrame(0);
    EXPECT_TRUE(a.renderer().readHdr().rgba == b.renderer().readHdr().rgba);
    const LdrImage la = a.renderer().readLdr(), lb = b.renderer().readLdr();
    long changed = 0;
    for (size_t i = 0; i < la.rgba.size(); ++i) changed += la.rgba[i] != lb.rgba[i];
    EXPECT_GT(changed, 1000);  // lines and letters
}

// A flight's keyed `overlay` fades it: at 0 the display image is bitwise the one without an
// overlay (alpha 0 blends to the destination exactly), halfway it is drawn, and more strongly
// at 1.
TEST(SkyOverlay, AFlightFadesItIn)
{
    ASSERT_TRUE(haveGlContext());
    if (!haveStellarium())
        GTEST_SKIP() << "catalogs/stellarium/stars missing: run tools/fetch-stellarium-data";
    Scene with = loadTestScene("scenes/overlay_fade.toml");
    Scene without = with;
    without.overlay = OverlaySettings{};
    SceneRenderer a(with), b(without);
    auto changedAt = [&](int frame) {
        a.renderFrame(frame);
        b.renderFrame(frame);
        const LdrImage la = a.renderer().readLdr(), lb = b.renderer().readLdr();
        long sum = 0;
        for (size_t i = 0; i < la.rgba.size(); ++i) sum += std::abs(int(la.rgba[i]) - lb.rgba[i]);
        return sum;
    };
    EXPECT_EQ(changedAt(0), 0);  // overlay = 0
    const long half = changedAt(1), full = changedAt(3);
    EXPECT_GT(half, 0);
    EXPECT_GT(full, half);
}

}  // namespace
}  // namespace nebula::test
