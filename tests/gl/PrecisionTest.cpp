// Scale and precision (docs/precision.md): one scene rendered from the Sun toward M42 (414 pc),
// from 0.3 pc inside M42, and from 10 kpc away. Checks: finite pixels everywhere; M42 where its
// catalogue RA/Dec and distance put it (within 1 px); inside the nebula, moving the camera by
// 1e-6 pc changes the image by a float rounding, not by a visible jump (no jitter from float
// world coordinates: every per-object transform is camera-relative and formed in double).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "GlTestSupport.h"
#include "SkyProjection.h"
#include "physics/coordinates.h"
#include "render/core/SceneRenderer.h"
#include "scene/NebulaPlacement.h"

namespace nebula::test {
namespace {

Scene m42Scene() { return loadTestScene("scenes/precision_m42.toml"); }

HdrImage renderFrom(SceneRenderer& renderer, const CameraPose& pose)
{
    renderer.renderer().setCamera(pose, renderer.scene().camera.fovDegrees);
    renderer.renderer().renderFrame();
    return renderer.renderer().readHdr();
}

bool allFinite(const HdrImage& image)
{
    return std::all_of(image.rgba.begin(), image.rgba.end(),
                       [](float v) { return std::isfinite(v); });
}

double maxRed(const HdrImage& image)
{
    double m = 0.0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) m = std::max(m, double(image.rgba[i]));
    return m;
}

// Where the thin nebula's light is centred on screen: the emission of every voxel, weighted by
// 1/r^2 from the eye (its share of a pixel's solid angle), projected through the camera.
glm::dvec2 predictedCentroid(const SceneRenderer& renderer, const CameraPose& pose)
{
    const Scene& scene = renderer.scene();
    const VolumeLevel& level = renderer.built().nebulae[0].volume->finest();
    const glm::dmat4 world = worldFromTexture(scene.nebulae[0]);
    const int n = level.resolution();
    glm::dvec2 sum(0.0);
    double weight = 0.0;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double e = level.emission.at(x, y, z);
                if (e <= 0.0) continue;
                const glm::dvec3 p(world *
                                   glm::dvec4((x + 0.5) / n, (y + 0.5) / n, (z + 0.5) / n, 1.0));
                const double r2 = glm::dot(p - pose.eye, p - pose.eye);
                const ScreenPoint s = projectPoint(pose, scene.camera.fovDegrees,
                                                   scene.render.width, scene.render.height, p);
                sum += (e / r2) * s.pixel;
                weight += e / r2;
            }
    return sum / weight;
}

void expectM42WherePredicted(SceneRenderer& renderer, const CameraPose& pose, const char* what)
{
    const HdrImage image = renderFrom(renderer, pose);
    ASSERT_TRUE(allFinite(image)) << what;
    double weight = 0.0;
    const glm::dvec2 seen = brightCentroid(image, 0, 0.0, weight);
    const glm::dvec2 want = predictedCentroid(renderer, pose);
    const ScreenPoint centre = projectPoint(pose, renderer.scene().camera.fovDegrees, image.width,
                                            image.height, renderer.scene().nebulae[0].position);
    std::printf(
        "[Precision] %s: cube centre at (%.2f, %.2f), emission centroid predicted (%.2f, "
        "%.2f), rendered (%.2f, %.2f)\n",
        what, centre.pixel.x, centre.pixel.y, want.x, want.y, seen.x, seen.y);
    ASSERT_GT(weight, 0.0) << what << ": nothing drawn";
    // The tolerance. The ray caster's 64 steps per edge and the 32^3 voxels make the
    // rendered light a sampled version of the predicted one; measured error < 0.25 px.
    EXPECT_NEAR(seen.x, want.x, 1.0) << what;
    EXPECT_NEAR(seen.y, want.y, 1.0) << what;
}

TEST(Precision, FromTheSunM42IsWhereItsRaDecPutsIt)
{
    ASSERT_TRUE(haveGlContext());
    Scene scene = m42Scene();
    ASSERT_EQ(scene.nebulae.size(), 1u);
    // M42's place, from the catalogue: RA 83.8221, Dec -5.3911, 414 pc.
    EXPECT_LT(
        glm::distance(scene.nebulae[0].position, positionPcFromRaDec(83.8221, -5.3911, 414.0)),
        1e-9);
    SceneRenderer renderer(scene);
    // Looking 2.5 deg east and 1.5 deg north of it, so M42 sits off-centre, where a wrong axis
    // or sign would move it.
    const CameraPose pose{glm::dvec3(0.0), positionPcFromRaDec(86.3, -3.9, 414.0),
                          glm::dvec3(0.0, 0.0, 1.0)};
    expectM42WherePredicted(renderer, pose, "from the Sun");
}

TEST(Precision, FromTenKiloparsecsM42StillRendersWherePredicted)
{
    ASSERT_TRUE(haveGlContext());
    Scene scene = m42Scene();
    scene.camera.fovDegrees = 0.08;  // the 8 pc cube spans ~0.046 deg from here
    SceneRenderer renderer(scene);
    const glm::dvec3 m42 = scene.nebulae[0].position;
    // 10 kpc beyond M42 on the Sun-M42 line's far side and off it, looking back past M42.
    const glm::dvec3 eye = m42 + 10000.0 * glm::normalize(glm::dvec3(0.3, 1.0, 0.2));
    const CameraPose pose{eye, m42 + glm::dvec3(1.5, 0.0, 1.0), glm::dvec3(0.0, 0.0, 1.0)};
    expectM42WherePredicted(renderer, pose, "from 10 kpc");
}

TEST(Precision, InsideM42TheImageIsStableUnderMicroparsecMoves)
{
    ASSERT_TRUE(haveGlContext());
    Scene scene = m42Scene();
    scene.camera.fovDegrees = 60.0;
    SceneRenderer renderer(scene);
    const glm::dvec3 centre = scene.nebulae[0].position;
    const glm::dvec3 eye = centre + glm::dvec3(0.3, 0.0, 0.0);  // 0.3 pc from the centre
    const CameraPose pose{eye, centre + glm::dvec3(0.0, 2.0, 0.5), glm::dvec3(0.0, 0.0, 1.0)};
    const HdrImage here = renderFrom(renderer, pose);
    ASSERT_TRUE(allFinite(here));
    const double peak = maxRed(here);
    size_t lit = 0;
    for (size_t i = 0; i < here.rgba.size(); i += 4) lit += here.rgba[i] > 1e-3 * peak;
    // From inside, the gas is all around: nearly every pixel has some.
    EXPECT_GT(peak, 0.0);
    EXPECT_GT(double(lit) / (here.rgba.size() / 4), 0.9);

    CameraPose moved = pose;
    const glm::dvec3 step = 1e-6 * glm::normalize(glm::dvec3(1.0, 1.0, 1.0));
    moved.eye += step;
    moved.lookAt += step;
    const HdrImage there = renderFrom(renderer, moved);
    ASSERT_TRUE(allFinite(there));
    double worst = 0.0;
    for (size_t i = 0; i < here.rgba.size(); ++i)
        worst = std::max(worst, double(std::fabs(here.rgba[i] - there.rgba[i])));
    std::printf(
        "[Precision] inside M42: peak %.4g, lit fraction %.3f, largest change for a 1e-6 pc "
        "move %.3g (%.3g of the peak)\n",
        peak, double(lit) / (here.rgba.size() / 4), worst, worst / peak);
    // 1e-6 pc is 1.25e-7 cube edges: about one float ulp of the camera in texture space, so
    // at most the last bits of some samples change. A camera stored in float world
    // coordinates at 414 pc (ulp 3e-5 pc) would instead move every ray by 30 times the step.
    EXPECT_LT(worst, 1e-4 * peak);
}

}  // namespace
}  // namespace nebula::test
