// The opacity control ([render] opacity; physics/reflection_optics.h) against what it must equal
// exactly: for emission-absorption, where no star light is swept, opacity k is density_scale
// times k; for reflection/emission, opacity 0 removes the dust from the view (only the gas
// emission is left), as a dust-free nebula shows. The shader against the CPU mirror at 0.5 and
// the star behind a slab are in ReflectionOpticsTest.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "ReflectionTestSupport.h"

namespace nebula::test {
namespace {

std::string sceneText(const std::string& opticsModel, const std::string& nebulaTables,
                      double opacity)
{
    return "[render]\nwidth = 80\nheight = 64\nsteps = 64\njitter = true\njitter_seed = 5\n"
           "background = [0.05, 0.05, 0.05]\nopacity = " +
           std::to_string(opacity) +
           "\n"
           "[camera]\nposition = [4.0, -18.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 40.0\n"
           "[[nebula]]\nname = \"cloud\"\nsize_pc = 10.0\noptics_model = \"" +
           opticsModel +
           "\"\n"
           "[nebula.generator]\nseed = 17\nresolution = 32\n" +
           nebulaTables;
}

TEST(Opacity, EmissionAbsorptionOpacityIsItsDensityScale)
{
    ASSERT_TRUE(haveGlContext());
    const HdrImage thinned = renderHdr(sceneFromText(
        sceneText("emission_absorption",
                  "[nebula.optics]\ndensity_scale = 6.0\nemission_strength = 3.0\n", 0.25)));
    const HdrImage reference = renderHdr(sceneFromText(
        sceneText("emission_absorption",
                  "[nebula.optics]\ndensity_scale = 1.5\nemission_strength = 3.0\n", 1.0)));
    const HdrImage physical = renderHdr(sceneFromText(
        sceneText("emission_absorption",
                  "[nebula.optics]\ndensity_scale = 6.0\nemission_strength = 3.0\n", 1.0)));
    const double error = peakRelativeRmse(thinned, reference);
    std::cout << "[ OPACITY ] emission-absorption, 0.25 x 6 vs 1.5: relative RMSE " << error
              << " (vs opacity 1: " << peakRelativeRmse(physical, reference) << ")\n";
    // (6 * rho * 0.25) against (1.5 * rho) in float: a few ulps per sample.
    EXPECT_LE(error, 1e-6);
    EXPECT_GT(peakRelativeRmse(physical, reference), 0.01);
}

TEST(Opacity, ZeroOpacityLeavesOnlyTheGasEmission)
{
    ASSERT_TRUE(haveGlContext());
    const std::string light =
        "[nebula.emission]\nhalpha_strength = 20.0\noiii_strength = 5.0\n"
        "[[nebula.star]]\noffset_pc = [0.5, -0.3, 0.2]\nluminosity_lsun = 20000.0\nvisible = "
        "false\n";
    const HdrImage none = renderHdr(sceneFromText(
        sceneText("reflection_emission", "[nebula.dust]\ndensity_scale = 5.0\n" + light, 0.0)));
    const HdrImage dustFree = renderHdr(sceneFromText(
        sceneText("reflection_emission", "[nebula.dust]\ndensity_scale = 0.0\n" + light, 1.0)));
    const HdrImage physical = renderHdr(sceneFromText(
        sceneText("reflection_emission", "[nebula.dust]\ndensity_scale = 5.0\n" + light, 1.0)));
    const double error = peakRelativeRmse(none, dustFree);
    std::cout << "[ OPACITY ] reflection, opacity 0 vs dust-free: relative RMSE " << error
              << " (vs opacity 1: " << peakRelativeRmse(physical, dustFree) << ")\n";
    // Both evaluate source = emission, sigma = 0 at every sample: the same numbers.
    EXPECT_LE(error, 1e-6);
    EXPECT_GT(peakRelativeRmse(physical, dustFree), 0.05);
}

}  // namespace
}  // namespace nebula::test
