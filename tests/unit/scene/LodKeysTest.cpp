// The [lod] table: values land in LodSettings, its absence leaves LOD off, and bad values are
// errors at their line naming the key.

#include <gtest/gtest.h>

#include <string>

#include "SceneTestUtil.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

using test::allErrors;

SceneLoadResult load(const std::string& lodTable)
{
    return loadSceneString("[camera]\nposition = [0.0, -10.0, 0.0]\n" + lodTable, "lod.toml");
}

TEST(LodTable, AbsentTableMeansEveryNebulaInFull)
{
    const SceneLoadResult r = load("");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_FALSE(r.scene.lod.present);
}

TEST(LodTable, EveryKeyIsStored)
{
    const SceneLoadResult r = load(
        "[lod]\nenabled = false\nimpostor_below_px = 40.0\nfade_px = 20.0\nhysteresis_px = 4.0\n"
        "impostor_size = 128\nimpostor_level = 16\nrefresh_angle_deg = 0.5\n"
        "refresh_distance_fraction = 0.1\nrefreshes_per_frame = 3\n"
        "full_resolution_budget_mib = 256.5\npreload_px = 4.0\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const LodSettings& lod = r.scene.lod;
    EXPECT_TRUE(lod.present);
    EXPECT_FALSE(lod.enabled);
    EXPECT_DOUBLE_EQ(lod.impostorBelowPx, 40.0);
    EXPECT_DOUBLE_EQ(lod.fadePx, 20.0);
    EXPECT_DOUBLE_EQ(lod.hysteresisPx, 4.0);
    EXPECT_EQ(lod.impostorSize, 128);
    EXPECT_EQ(lod.impostorLevel, 16);
    EXPECT_DOUBLE_EQ(lod.refreshAngleDeg, 0.5);
    EXPECT_DOUBLE_EQ(lod.refreshDistanceFraction, 0.1);
    EXPECT_EQ(lod.refreshesPerFrame, 3);
    EXPECT_DOUBLE_EQ(lod.fullResolutionBudgetMib, 256.5);
    EXPECT_DOUBLE_EQ(lod.preloadPx, 4.0);
}

TEST(LodTable, DefaultsAreTheIssuesNumbers)
{
    const SceneLoadResult r = load("[lod]\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_TRUE(r.scene.lod.present);
    EXPECT_TRUE(r.scene.lod.enabled);
    EXPECT_EQ(r.scene.lod.impostorSize, 64);
    EXPECT_EQ(r.scene.lod.impostorLevel, 32);
    EXPECT_DOUBLE_EQ(r.scene.lod.refreshAngleDeg, 1.0);
    EXPECT_DOUBLE_EQ(r.scene.lod.fullResolutionBudgetMib, 1024.0);
    EXPECT_DOUBLE_EQ(r.scene.lod.preloadPx, 16.0);
}

TEST(LodTable, BadValuesNameTheKeyAndLine)
{
    const SceneLoadResult r =
        load("[lod]\nimpostor_size = 48\nrefresh_angle_deg = 0.0\nfade_px = -1.0\nspeed = 2\n");
    ASSERT_FALSE(r.ok());
    const std::string errors = allErrors(r);
    EXPECT_NE(errors.find("lod.toml:4:17: lod.impostor_size: expected a power of two"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("lod.refresh_angle_deg: expected a number > 0"), std::string::npos)
        << errors;
    EXPECT_NE(errors.find("lod.fade_px"), std::string::npos) << errors;
    EXPECT_NE(errors.find("speed"), std::string::npos) << errors;
}

TEST(LodTable, ANegativeBudgetIsAnError)
{
    const SceneLoadResult r = load("[lod]\nfull_resolution_budget_mib = -1.0\npreload_px = -2.0\n");
    ASSERT_FALSE(r.ok());
    const std::string errors = allErrors(r);
    EXPECT_NE(
        errors.find("lod.toml:4:30: lod.full_resolution_budget_mib: expected a number from 0"),
        std::string::npos)
        << errors;
    EXPECT_NE(errors.find("lod.preload_px: expected a number from 0"), std::string::npos) << errors;
}

}  // namespace
}  // namespace nebula
