// The [milky_way] table: values land in MilkyWaySettings, the image is found (written path
// relative to the scene file, or catalogs/sky/milkyway.png searched upward), and every wrong
// value is an error at its line naming the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "SceneTestUtil.h"
#include "scene/MilkyWayImagePath.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;
using test::allErrors;

const std::string kCamera = "[camera]\nposition = [0.0, -10.0, 0.0]\n";

// A folder tree made for one test and removed after it: root/catalogs/sky/milkyway.png (only its
// existence matters to the loader) and root/scenes/deeper/ to search upward from.
class MilkyWayTable : public ::testing::Test {
protected:
    void SetUp() override
    {
        const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        root = fs::temp_directory_path() / ("nebula-milky-way-" + name);
        fs::remove_all(root);
        fs::create_directories(root / "catalogs" / "sky");
        fs::create_directories(root / "scenes" / "deeper");
        std::ofstream(root / "catalogs" / "sky" / "milkyway.png") << "placeholder";
        std::ofstream(root / "scenes" / "own.png") << "placeholder";
    }
    void TearDown() override { fs::remove_all(root); }

    SceneLoadResult load(const std::string& milkyWayTable, const fs::path& base) const
    {
        return loadSceneString(kCamera + milkyWayTable, "sky.toml", base.string());
    }

    fs::path root;
};

TEST_F(MilkyWayTable, AbsentTableMeansNoBackground)
{
    const SceneLoadResult r = load("", root / "scenes");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_FALSE(r.scene.milkyWay.present);
}

TEST_F(MilkyWayTable, EveryKeyIsStored)
{
    const SceneLoadResult r = load(
        "[milky_way]\nimage = \"own.png\"\nbrightness = -2.5\nenabled = true\n", root / "scenes");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_TRUE(r.scene.milkyWay.present);
    EXPECT_EQ(r.scene.milkyWay.image, "own.png");
    EXPECT_DOUBLE_EQ(r.scene.milkyWay.brightness, -2.5);
    EXPECT_TRUE(r.scene.milkyWay.enabled);
    EXPECT_EQ(findMilkyWayImage(r.scene).path, (root / "scenes" / "own.png").string());
}

TEST_F(MilkyWayTable, DefaultsAreDimAndOn)
{
    const SceneLoadResult r = load("[milky_way]\n", root / "scenes");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const MilkyWaySettings defaults;
    EXPECT_TRUE(r.scene.milkyWay.present);
    EXPECT_TRUE(r.scene.milkyWay.enabled);
    EXPECT_EQ(r.scene.milkyWay.image, "");
    EXPECT_DOUBLE_EQ(r.scene.milkyWay.brightness, defaults.brightness);
    EXPECT_LT(defaults.brightness, 0.0);  // dim: below the image's own values
}

TEST_F(MilkyWayTable, EmptyImageFindsTheFetchedPanoramaInAFolderAbove)
{
    const SceneLoadResult r = load("[milky_way]\n", root / "scenes" / "deeper");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    EXPECT_EQ(fs::path(findMilkyWayImage(r.scene).path),
              (root / "catalogs" / "sky" / "milkyway.png").lexically_normal());
}

TEST_F(MilkyWayTable, NoPanoramaAnywhereAboveIsAnErrorSayingHowToGetOne)
{
    fs::remove(root / "catalogs" / "sky" / "milkyway.png");
    const SceneLoadResult r = load("[milky_way]\nbrightness = -3.0\n", root / "scenes");
    ASSERT_EQ(r.errors.size(), 1u) << allErrors(r);
    EXPECT_EQ(r.errors[0].keyPath, "milky_way");
    EXPECT_NE(r.errors[0].message.find("no Milky Way image found"), std::string::npos);
    EXPECT_NE(r.errors[0].message.find("tools/fetch-milky-way"), std::string::npos);
}

TEST_F(MilkyWayTable, MissingImageFileIsAnErrorAtItsLine)
{
    const SceneLoadResult r = load("[milky_way]\nimage = \"no-such-sky.png\"\n", root / "scenes");
    ASSERT_EQ(r.errors.size(), 1u) << allErrors(r);
    EXPECT_EQ(r.errors[0].line, 4);
    EXPECT_EQ(r.errors[0].keyPath, "milky_way.image");
    EXPECT_NE(r.errors[0].message.find(
                  "expected an existing image file, got \"no-such-sky.png\" (looked for "),
              std::string::npos)
        << r.errors[0].message;
}

TEST_F(MilkyWayTable, DisabledBackgroundNeedsNoImage)
{
    const SceneLoadResult r =
        load("[milky_way]\nimage = \"no-such-sky.png\"\nenabled = false\n", root / "scenes");
    EXPECT_TRUE(r.ok()) << allErrors(r);
    EXPECT_FALSE(r.scene.milkyWay.enabled);
}

TEST_F(MilkyWayTable, WrongValuesAreReportedWithTheirKey)
{
    struct Case {
        std::string table, keyPath, fragment;
    };
    const Case cases[] = {
        {"brightness = 40.0", "milky_way.brightness", "expected a number from -30 to 10, got 40"},
        {"brightness = \"dim\"", "milky_way.brightness", "got a string"},
        {"image = 3", "milky_way.image", "expected a string, got an integer (3)"},
        {"enabled = 1", "milky_way.enabled", "expected true or false"},
        {"exposure = 1.0", "milky_way", "exposure"},
    };
    for (const Case& c : cases) {
        const SceneLoadResult r = load("[milky_way]\n" + c.table + "\n", root / "scenes");
        ASSERT_FALSE(r.ok()) << c.table;
        EXPECT_EQ(r.errors[0].keyPath.rfind(c.keyPath, 0), 0u) << c.table << "\n" << allErrors(r);
        EXPECT_NE(r.errors[0].message.find(c.fragment), std::string::npos) << c.table << "\n"
                                                                           << allErrors(r);
    }
}

TEST(MilkyWayScene, NotATableIsAnError)
{
    const SceneLoadResult r = loadSceneString("milky_way = true\n" + kCamera, "sky.toml");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.errors[0].message.find("expected a table [milky_way]"), std::string::npos)
        << allErrors(r);
}

}  // namespace
}  // namespace nebula
