// [stars] epoch (issue 20): the catalogue's sprites move by their proper motions. Barnard's star
// (HIP 87937, 10.4"/yr, the fastest) and Kapteyn's star (HIP 24186, 8.7"/yr) from Stellarium's
// catalogue (J2000 positions), carried to J1991.25, against where Hipparcos measured them then
// (ESA 1997, SP-1200; Kapteyn's star: van Leeuwen 2007, A&A 474, 653).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>

#include "physics/coordinates.h"
#include "render/core/SceneGraphBuilder.h"
#include "scene/SceneStarCatalog.h"

namespace nebula {
namespace {

constexpr double kMasPerRad = 180.0 / 3.14159265358979323846 * 3.6e6;

TEST(StarEpoch, FastStarsAreWhereHipparcosSawThem)
{
    const std::string folder = std::string(NEBULA_TESTS_DIR) + "/../catalogs/stellarium/stars";
    if (!std::filesystem::is_directory(folder))
        GTEST_SKIP() << folder << " missing: run tools/fetch-stellarium-data";
    const std::shared_ptr<const StarCatalogLoad> load = sharedStarCatalog(folder);
    ASSERT_TRUE(load->ok) << load->error;
    struct Case {
        int hip;
        double raDeg, decDeg;  // Hipparcos, epoch J1991.25
    } cases[] = {{87937, 269.45402305, 4.66828815}, {24186, 77.89672072, -45.00448692}};
    for (const Case& c : cases) {
        const Star* star = nullptr;
        for (const Star& s : load->catalog.stars())
            if (s.hip == c.hip) star = &s;
        ASSERT_NE(star, nullptr) << "HIP " << c.hip;
        const glm::dvec3 then = glm::normalize(starPositionAtEpoch(*star, 1991.25));
        const glm::dvec3 want = unitVectorFromRaDec(c.raDeg, c.decDeg);
        const double errorMas = 2.0 * std::asin(glm::length(then - want) / 2.0) * kMasPerRad;
        const double movedMas =
            2.0 * std::asin(glm::length(glm::normalize(star->positionPc) - want) / 2.0) *
            kMasPerRad;
        std::printf(
            "[StarEpoch] HIP %d: J2000 is %.0f mas from its J1991.25 place; carried "
            "back, %.1f mas\n",
            c.hip, movedMas, errorMas);
        EXPECT_GT(movedMas, 50000.0);  // it really moved (> 50")
        // 60 mas: Stellarium stores positions to a few mas and its J2000 positions were carried
        // from 1991.25 with the catalogue's own rounding; a wrong sign or unit is > 1000 mas.
        EXPECT_LT(errorMas, 60.0) << "HIP " << c.hip;
    }
}

TEST(StarEpoch, SpritesFollowTheSceneEpoch)
{
    const std::string folder = std::string(NEBULA_TESTS_DIR) + "/../catalogs/stellarium/stars";
    if (!std::filesystem::is_directory(folder))
        GTEST_SKIP() << folder << " missing: run tools/fetch-stellarium-data";
    Scene scene;
    scene.stars.present = true;
    scene.stars.catalog = folder;
    scene.stars.magLimit = 2.0;  // a few dozen stars
    const std::vector<StarSprite> j2000 = catalogStarSprites(scene);
    scene.stars.epoch = 3000.0;
    const std::vector<StarSprite> j3000 = catalogStarSprites(scene);
    ASSERT_EQ(j2000.size(), j3000.size());
    int moved = 0;
    for (size_t i = 0; i < j2000.size(); ++i) {
        EXPECT_EQ(j2000[i].absMag, j3000[i].absMag);
        moved += glm::length(j2000[i].positionPc - j3000[i].positionPc) > 1e-6;
    }
    EXPECT_GT(moved, int(j2000.size()) / 2);  // nearly every bright star has a proper motion
}

}  // namespace
}  // namespace nebula
