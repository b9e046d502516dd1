// Star light stored by the [nebula.hii_region] cache (scene/HiiRegionCache.h): no GL context
// (moved from tests/gl/StoredStarLightTest.cpp, whose renders need one).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <glm/vec3.hpp>
#include <string>

#include "data/NebulaFile.h"
#include "scene/HiiRegionCache.h"
#include "scene/SceneLoader.h"

namespace nebula::test {
namespace {

std::string outputPath(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
}

Scene sceneFromText(const std::string& text)
{
    SceneLoadResult result = loadSceneString(text, outputPath("scene.toml"));
    for (const SceneError& e : result.errors) ADD_FAILURE() << e.format();
    result.scene.baseDirectory = outputPath("");
    return result.scene;
}

// A scene's [nebula.hii_region] is cached with its stars' light (scene/HiiRegionCache.h), so its
// steps stream without a sweep; the stars are part of the cache key (a star moved is another
// file, lit where it now is).
TEST(StoredStarLight, HiiRegionCacheStoresTheScenesStars)
{
    const char* previous = std::getenv("NEBULA_CACHE_DIR");
    const std::string saved = previous ? previous : "";
    // An empty cache, so that the files are made by this build, now.
    std::filesystem::remove_all(outputPath("stored-light-cache"));
    setenv("NEBULA_CACHE_DIR", outputPath("stored-light-cache").c_str(), 1);
    Scene scene = sceneFromText(
        "[camera]\nposition = [0.0, -30.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\n[[nebula]]\nname = "
        "\"region\"\nsize_pc = 10.0\n[nebula.hii_region]\nresolution = 16\n"
        "time_steps = 2\ntime_span_myr = 0.1\n[[nebula.star]]\noffset_pc = [1.0, 0.0, 0.0]\n");
    const std::string path = hiiRegionFile(scene.nebulae[0], true);
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.info.storedStars.size(), 1u);
    EXPECT_EQ(read.info.storedStars[0].positionTex, glm::dvec3(0.6, 0.5, 0.5));
    EXPECT_EQ(read.volume.finest().starColumns.size(), 1u);
    scene.nebulae[0].stars[0].offsetPc = {-1.0, 0.0, 0.0};
    const std::string moved = hiiRegionFile(scene.nebulae[0], true);
    EXPECT_NE(moved, path);
    const NebulaFileReadResult movedRead = readNebulaFileInfo(moved);
    ASSERT_TRUE(movedRead.ok()) << movedRead.error;
    ASSERT_EQ(movedRead.info.storedStars.size(), 1u);
    EXPECT_EQ(movedRead.info.storedStars[0].positionTex, glm::dvec3(0.4, 0.5, 0.5));
    if (previous)
        setenv("NEBULA_CACHE_DIR", saved.c_str(), 1);
    else
        unsetenv("NEBULA_CACHE_DIR");
}

}  // namespace
}  // namespace nebula::test
