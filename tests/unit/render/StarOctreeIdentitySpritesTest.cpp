// A star octree's sprites with star identity (issue 20), no GL: moved to the scene's epoch as
// the node is read (starOctreeSprites), and a named star the scene places (one that lights a
// nebula) drawn once, where it is placed, by the flat field, and hidden in the octree's.
// Uses the Stellarium fixture (tests/data/stars/stellarium: Sirius, Barnard's star, ...).

#include <gtest/gtest.h>

#include <algorithm>
#include <glm/geometric.hpp>

#include "data/StarOctreeCatalog.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/stream/StarOctreeStreamer.h"
#include "scene/SceneLoader.h"
#include "scene/SceneStarCatalog.h"

namespace nebula {
namespace {

const std::string& fixtureOctree()
{
    static const std::string path = [] {
        const std::string out = std::string(NEBULA_TEST_OUTPUT_DIR) + "/identity_fixture.octree";
        const StarCatalogLoad flat =
            loadStarCatalog(std::string(NEBULA_TESTS_DIR) + "/data/stars/stellarium");
        EXPECT_TRUE(flat.ok) << flat.error;
        writeCatalogStarOctree(out, flat.catalog, 4);  // capacity 4: a root and children
        return out;
    }();
    return path;
}

TEST(StarOctreeIdentitySprites, NodesAreReadAtTheEpochAndWithoutHiddenRecords)
{
    const StarOctreeOpen open = StarOctreeFile::open(fixtureOctree());
    ASSERT_TRUE(open.ok()) << open.error;
    const std::shared_ptr<const StarCatalogLoad> named = sharedStarCatalog(fixtureOctree());
    ASSERT_TRUE(named->ok) << named->error;
    const Star* barnard = named->catalog.findByName("Barnard's Star");
    ASSERT_NE(barnard, nullptr);
    const uint64_t record = named->octreeRecords[size_t(barnard - named->catalog.stars().data())];
    int sawBarnard = 0;
    for (uint32_t i = 0; i < open.file->nodes().size(); ++i) {
        const StarOctreeNode& node = open.file->nodes()[i];
        std::vector<StarOctreeStar> block;
        std::string error;
        ASSERT_TRUE(open.file->readStars(i, block, error)) << error;
        StarOctreeSpriteOptions options;
        options.epochJulianYear = 3000.0;
        const std::vector<StarSprite> moved = starOctreeSprites(node, block, options);
        ASSERT_EQ(moved.size(), block.size());
        for (size_t k = 0; k < block.size(); ++k) {
            EXPECT_EQ(moved[k].positionPc, starOctreePositionAtEpoch(node, block[k], 3000.0));
            if (node.firstStar + k != record) continue;
            ++sawBarnard;
            // The flat catalogue's Barnard's star at J3000, 2.86 deg from J2000: the same place
            // to the float proper motion's 0.3 mas (StarOctreeSceneTest states it).
            const glm::dvec3 flat = starPositionAtEpoch(*barnard, 3000.0);
            EXPECT_LT(glm::length(moved[k].positionPc - flat), 1e-8);
            EXPECT_GT(glm::length(moved[k].positionPc - barnard->positionPc), 0.05);
        }
        options.hiddenRecords = {record};
        const std::vector<StarSprite> hidden = starOctreeSprites(node, block, options);
        const bool holds = record >= node.firstStar && record < node.firstStar + block.size();
        EXPECT_EQ(hidden.size(), block.size() - (holds ? 1 : 0));
    }
    EXPECT_EQ(sawBarnard, 1);
}

TEST(StarOctreeIdentitySprites, APlacedNamedStarIsDrawnOnceWhereItIsPlaced)
{
    const std::string text =
        "format = 1\n[camera]\nposition = [0.0, 0.0, 0.0]\n"
        "look_at = [1.0, 0.0, 0.0]\n[stars]\ncatalog = \"" +
        fixtureOctree() + R"("
mag_limit = 12.0
epoch = 2500.0
[[nebula]]
catalog = "IC 2118"
size_pc = 24.0
[[nebula.star]]
name = "Sirius"
catalog = "Sirius"
distance_pc = 3.0
)";
    const SceneLoadResult r =
        loadSceneString(text, "test.toml", std::string(NEBULA_TESTS_DIR) + "/../scenes");
    ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0].format());
    ASSERT_EQ(r.scene.catalogStars.size(), 1u);
    const CatalogStarPlacement& placed = r.scene.catalogStars[0];
    // The flat field draws just the placed star, at its placement (J2000 direction, 3 pc).
    const std::vector<StarSprite> flat = catalogStarSprites(r.scene);
    ASSERT_EQ(flat.size(), 1u);
    EXPECT_EQ(flat[0].positionPc, placed.positionPc);
    EXPECT_NEAR(glm::length(flat[0].positionPc), 3.0, 1e-12);
    // ... and the octree's field hides that record.
    const std::shared_ptr<const StarCatalogLoad> named = sharedStarCatalog(fixtureOctree());
    EXPECT_EQ(starOctreeHiddenRecords(r.scene),
              std::vector<uint64_t>{named->octreeRecords[placed.index]});
}

}  // namespace
}  // namespace nebula
