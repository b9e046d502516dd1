// Scientific views: the orthographic camera (parallel rays, [camera] projection =
// "orthographic") against the semi-analytic single-scattering sphere along the same parallel
// rays, and a telescope's field of 0.01 deg from 400 pc against the orthographic view of the
// same height, which it must approach (its rays spread by 0.01 deg).

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "physics/photometry.h"
#include "physics/single_scattering_sphere.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"

namespace nebula::test {
namespace {

TEST(Orthographic, SphereProfileAlongParallelRaysMatchesExactSingleScattering)
{
    ASSERT_TRUE(haveGlContext());
    const std::string file = writeAnalyticNebula("sphere64.h5", 64, sphereDensity);
    constexpr int kSize = 64;
    constexpr double kHeightPc = 1.8;
    const Scene scene = sceneFromText(
        "[render]\nwidth = 64\nheight = 64\nsteps = 128\njitter = false\ntone_map = \"linear\"\n"
        "[camera]\nposition = [0.0, -6.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\n"
        "projection = \"orthographic\"\northo_height_pc = 1.8\n"
        "[[nebula]]\nname = \"sphere\"\nsize_pc = 2.0\ndata = \"" +
        file +
        "\"\n"
        "[nebula.dust]\ndensity_scale = 2.0\nalbedo = 0.6\ng = 0.6\n"
        "[[nebula.star]]\ntemperature_k = 10000.0\nluminosity_lsun = 100.0\nvisible = false\n");
    const HdrImage gl = renderHdr(scene);

    HomogeneousSphereScene exact;
    exact.radius = kSphereRadius;
    exact.sizePc = 2.0;
    exact.luminosityRgb = starSpectrumRgb(10000.0, 100.0);
    exact.rMinPc = 0.5 / 64 * 2.0;
    exact.optics = reflectionOptics(scene.nebulae[0]);
    const glm::dmat4 toTex = glm::inverse(worldFromTexture(scene.nebulae[0]));
    const glm::dvec3 forward(0.0, 1.0, 0.0), up(0.0, 0.0, 1.0), right = glm::cross(forward, up);
    const glm::dvec3 dirTex = glm::normalize(glm::dvec3(toTex * glm::dvec4(forward, 0.0)));

    constexpr int kBins = 6;
    glm::dvec3 sumGl[kBins] = {}, sumExact[kBins] = {};
    for (int row = 0; row < kSize; ++row)
        for (int x = 0; x < kSize; ++x) {
            const double sx = ((x + 0.5) / kSize - 0.5) * kHeightPc;
            const double sy = (0.5 - (row + 0.5) / kSize) * kHeightPc;
            const glm::dvec3 origin = glm::dvec3(0.0, -6.0, 0.0) + sx * right + sy * up;
            const glm::dvec3 originTex(toTex * glm::dvec4(origin, 1.0));
            // Parallel rays: the impact parameter is the pixel's distance from the axis.
            const double b = std::sqrt(sx * sx + sy * sy) / 2.0;  // cube edges
            const double f = (b / kSphereRadius - 0.1) / 0.75;
            if (f < 0.0 || f >= 1.0) continue;
            sumGl[int(f * kBins)] += gl.pixel(x, row);
            sumExact[int(f * kBins)] += singleScatteringSphereRadiance(exact, originTex, dirTex);
        }
    for (int bin = 0; bin < kBins; ++bin)
        for (int c = 0; c < 3; ++c) {
            const double ratio = sumGl[bin][c] / sumExact[bin][c];
            std::cout << "[Orthographic] ring " << bin << " band " << c
                      << ": rendered / exact = " << ratio << "\n";
            // 6 %, as the perspective sphere test (ReflectionOpticsTest): the 64^3 staircase,
            // 128 steps, the sweep's interpolation. Rays through the eye instead of parallel
            // ones are 10-30 % off in the outer rings (the chord seen from 6 pc is tilted).
            EXPECT_NEAR(ratio, 1.0, 0.06) << "ring " << bin << " band " << c;
        }
}

// A generated nebula 400 pc away through a 0.01 deg field (0.07 pc of it across 64 pixels), and
// the orthographic view of the same height: the perspective rays spread by 0.01 deg, 1.7e-4 pc
// over the 2 pc cube, a sixth of a pixel; float precision breaking down at such a field (the eye
// 200 cube edges from the volume) would show as noise of whole pixels.
TEST(Orthographic, ATelescopesFieldOfAHundredthOfADegreeApproachesTheOrthographicView)
{
    ASSERT_TRUE(haveGlContext());
    const double heightPc = 2.0 * 400.0 * std::tan(0.005 * 3.14159265358979 / 180.0);
    auto scene = [&](const std::string& projection) {
        return sceneFromText(
            "[render]\nwidth = 64\nheight = 64\nsteps = 128\njitter = false\ntone_map = "
            "\"linear\"\n"
            "[camera]\nposition = [0.1, -400.0, 0.05]\nlook_at = [0.1, 0.0, 0.05]\n" +
            projection +
            "[[nebula]]\nname = \"cloud\"\nsize_pc = 2.0\n"
            "[nebula.generator]\nseed = 7\nresolution = 64\n"
            "[nebula.dust]\ndensity_scale = 3.0\n"
            "[[nebula.star]]\noffset_pc = [0.3, -0.2, 0.1]\ntemperature_k = 20000.0\n"
            "luminosity_lsun = 1000.0\nvisible = false\n");
    };
    const HdrImage narrow = renderHdr(scene("fov_deg = 0.01\n"));
    const HdrImage parallel = renderHdr(scene(
        "projection = \"orthographic\"\northo_height_pc = " + std::to_string(heightPc) + "\n"));
    const double error = peakRelativeRmse(narrow, parallel);
    double brightest = 0.0;
    for (float v : parallel.rgba) brightest = std::max(brightest, double(v));
    std::cout << "[Orthographic] fov 0.01 deg vs orthographic: peak-relative RMSE " << error
              << ", peak " << brightest << "\n";
    EXPECT_GT(brightest, 0.0);
    EXPECT_LT(error, 0.02);
}

}  // namespace
}  // namespace nebula::test
