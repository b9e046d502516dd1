// The [nebula.hii_region] table: values land in HiiRegionSettings, its presence is recorded,
// and bad values or combinations are errors at their line naming the key.

#include <gtest/gtest.h>

#include <string>

#include "SceneTestUtil.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

using test::allErrors;

SceneLoadResult load(const std::string& nebulaTables)
{
    return loadSceneString(
        "[camera]\nposition = [0.0, -30.0, 0.0]\n[[nebula]]\nname = \"h\"\n" + nebulaTables,
        "hii.toml");
}

TEST(HiiRegionTable, AbsentTableMeansTheStaticGenerator)
{
    const SceneLoadResult r = load("");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_FALSE(r.scene.nebulae[0].hiiRegion.present);
}

TEST(HiiRegionTable, EveryKeyIsStored)
{
    const SceneLoadResult r = load(
        "[nebula.hii_region]\nseed = 7\nresolution = 64\nphoton_rate_per_s = 3e49\n"
        "cloud_density_cm3 = 800.0\nmach = 2.5\nspectral_slope = 3.0\nsound_speed_kms = 11.0\n"
        "shell_sound_speed_kms = 2.0\ncloud_radius = 0.4\noiii_fraction = 0.5\n"
        "emission_strength = 2.0\ntime_steps = 40\nstart_myr = 0.1\ntime_span_myr = 0.7\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const HiiRegionSettings& h = r.scene.nebulae[0].hiiRegion;
    EXPECT_TRUE(h.present);
    EXPECT_EQ(h.params.seed, 7u);
    EXPECT_EQ(h.params.resolution, 64);
    EXPECT_DOUBLE_EQ(h.params.ionizingPhotonRate, 3e49);
    EXPECT_DOUBLE_EQ(h.params.cloudDensity, 800.0);
    EXPECT_DOUBLE_EQ(h.params.mach, 2.5);
    EXPECT_DOUBLE_EQ(h.params.spectralSlope, 3.0);
    EXPECT_DOUBLE_EQ(h.params.soundSpeedKms, 11.0);
    EXPECT_DOUBLE_EQ(h.params.shellSoundSpeedKms, 2.0);
    EXPECT_DOUBLE_EQ(h.params.cloudRadius, 0.4);
    EXPECT_DOUBLE_EQ(h.params.oiiiFraction, 0.5);
    EXPECT_DOUBLE_EQ(h.params.emissionStrength, 2.0);
    EXPECT_EQ(h.timeSteps, 40);
    EXPECT_DOUBLE_EQ(h.startMyr, 0.1);
    EXPECT_DOUBLE_EQ(h.timeSpanMyr, 0.7);
}

TEST(HiiRegionTable, BadValuesNameTheKeyAndLine)
{
    const SceneLoadResult r =
        load("[nebula.hii_region]\nresolution = 48\nphoton_rate_per_s = 1e60\ntime_steps = 0\n");
    ASSERT_FALSE(r.ok());
    const std::string errors = allErrors(r);
    EXPECT_NE(
        errors.find("hii.toml:6:14: nebula[0].hii_region.resolution: expected a power of two"),
        std::string::npos)
        << errors;
    EXPECT_NE(errors.find("nebula[0].hii_region.photon_rate_per_s"), std::string::npos) << errors;
    EXPECT_NE(errors.find("nebula[0].hii_region.time_steps"), std::string::npos) << errors;
}

TEST(HiiRegionTable, ManyStepsNeedATimeSpan)
{
    const SceneLoadResult r = load("[nebula.hii_region]\ntime_steps = 10\ntime_span_myr = 0.0\n");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(allErrors(r).find("expected time_span_myr > 0 for 10 time steps"), std::string::npos)
        << allErrors(r);
}

TEST(HiiRegionTable, TheShellIsNoHotterThanTheIonisedGas)
{
    const SceneLoadResult r =
        load("[nebula.hii_region]\nsound_speed_kms = 5.0\nshell_sound_speed_kms = 6.0\n");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(allErrors(r).find("expected shell_sound_speed_kms <= sound_speed_kms"),
              std::string::npos)
        << allErrors(r);
}

TEST(HiiRegionTable, DataAndAnHiiRegionExcludeEachOther)
{
    const SceneLoadResult r = load("data = \"x.h5\"\n[nebula.hii_region]\nseed = 2\n");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(allErrors(r).find("nebula[0].data: expected either `data` or [nebula.hii_region]"),
              std::string::npos)
        << allErrors(r);
}

}  // namespace
}  // namespace nebula
