// The star octree drawn (render/sky/StarOctreeField) is the flat catalogue drawn (issue 20): the
// same stars, written by `nebula stars octree` from a CSV catalogue, render the same HDR image
// from the Sun (where mag_limit means the same for both) and from inside the stars with every
// star drawn; and a budget smaller than the stars keeps the brightest nodes and never more
// than the budget.
//
// Tolerance: per channel |octree - flat| <= 2e-4 * max(flat, peak * 1e-3), measured 5e-5. Both
// take colours from the same table (tabulatedStarColourFromBv); what differs is each star's
// position split about its node's centre instead of the Sun (~1e-7 of the distance, a shift
// below 1e-4 px) and the order stars are added in (float sums). A missing or extra star,
// or a star in the wrong place, changes pixels by their whole value (relative error 1).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>

#include "GlTestSupport.h"
#include "render/core/SceneRenderer.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;
using test::haveGlContext;

// One folder a test: ctest -j runs each test in a process of its own, and two writing the same
// catalogue and scene files at once raced.
fs::path workFolder()
{
    const fs::path folder = fs::path(NEBULA_TEST_OUTPUT_DIR) / "star_octree_image" /
                            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(folder);
    return folder;
}

// 6000 stars within 60 pc of the Sun (V -1.5 .. 11, B-V -0.3 .. 1.8, some unknown), and 400 at
// "infinity" (no parallax), as a CSV catalogue; then the octree of it through the CLI.
void writeCatalogues()
{
    static bool written = false;
    if (written) return;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::ofstream csv(workFolder() / "stars.csv");
    csv << "name,ra,dec,parallax_mas,vmag,bv\n";
    csv.precision(17);
    for (int i = 0; i < 6400; ++i) {
        const double ra = 360.0 * u(rng);
        const double dec = std::asin(2.0 * u(rng) - 1.0) * 180.0 / M_PI;
        const double distance = 1.5 + 58.5 * std::cbrt(u(rng));
        const double v = -1.5 + 12.5 * u(rng) * u(rng);  // more faint stars than bright
        csv << "s" << i << "," << ra << "," << dec << ",";
        if (i % 16 != 0) csv << 1000.0 / distance;
        csv << "," << v << ",";
        if (i % 9 != 0) csv << -0.3 + 2.1 * u(rng);
        csv << "\n";
    }
    csv.close();
    const std::string log = (workFolder() / "nebula.log").string();
    ASSERT_EQ(test::runNebulaLogged(log, "stars octree '" + (workFolder() / "stars.csv").string() +
                                             "' -o '" + (workFolder() / "stars.octree").string() +
                                             "' --capacity 200"),
              0);
    written = true;
}

Scene sceneFor(const std::string& catalog, const std::string& camera, double magLimit,
               const std::string& extra = "", const std::string& sections = "",
               double fovDeg = 100.0)
{
    const fs::path path = workFolder() / ("scene_" + catalog + ".toml");
    std::ofstream toml(path);
    toml << "format = 1\n[render]\nwidth = 160\nheight = 120\nexposure = 0.0\n"
         << "[stars]\ncatalog = \"" << catalog << "\"\nmag_limit = " << magLimit
         << "\nbrightness = 3.0\n"
         << extra << "\n[camera]\n"
         << camera << "\nfov_deg = " << fovDeg << "\n"
         << sections;
    toml.close();
    const SceneLoadResult loaded = loadSceneFile(path.string());
    EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? std::string()
                                                       : loaded.errors.front().format());
    return loaded.scene;
}

struct Comparison {
    double worst = 0.0;  // max relative difference under the tolerance's floor
    double peak = 0.0;
    size_t litPixels = 0;
};

Comparison compare(const HdrImage& flat, const HdrImage& octree)
{
    Comparison c;
    EXPECT_EQ(flat.rgba.size(), octree.rgba.size());
    for (size_t k = 0; k < flat.rgba.size(); ++k)
        if (k % 4 != 3) c.peak = std::max(c.peak, double(flat.rgba[k]));
    for (size_t k = 0; k < flat.rgba.size() && k < octree.rgba.size(); ++k) {
        if (k % 4 == 3) continue;
        const double a = flat.rgba[k], b = octree.rgba[k];
        if (a > c.peak * 1e-3) ++c.litPixels;
        c.worst = std::max(c.worst, std::abs(a - b) / std::max(a, c.peak * 1e-3));
    }
    return c;
}

// Neither limit moves with the field of view here (mag_limit_fov_deg = 0: the comparison is of
// the stars, not of the law, which FlatCatalogueLimitTest tests for the flat catalogue).
// `octreeLimit` / `octreeExtra` test the octree's law against the fixed flat limit instead.
void expectSameImage(const std::string& camera, double magLimit, const char* what,
                     const std::string& sections = "",
                     std::optional<double> octreeLimit = std::nullopt,
                     const std::string& octreeExtra = "mag_limit_fov_deg = 0")
{
    writeCatalogues();
    const Scene flatScene =
        sceneFor("stars.csv", camera, magLimit, "mag_limit_fov_deg = 0", sections);
    const Scene octreeScene =
        sceneFor("stars.octree", camera, octreeLimit.value_or(magLimit), octreeExtra, sections);
    SceneRenderer flat(flatScene);
    SceneRenderer octree(octreeScene);
    ASSERT_TRUE(octree.built().starOctree);
    const HdrImage a = flat.render(0).hdr;
    const HdrImage b = octree.render(0).hdr;
    const Comparison c = compare(a, b);
    EXPECT_GT(c.litPixels, 300u) << what << ": the view should show many stars";
    EXPECT_LT(c.worst, 2e-4) << what;
    const StarOctreeStreamStats s = octree.built().starOctree->stats();
    EXPECT_EQ(s.overBudgetNodes, 0u);
    std::printf(
        "[StarOctreeImage] %s: worst relative difference %.2e over %zu lit values, %u "
        "nodes, %llu stars resident\n",
        what, c.worst, c.litPixels, s.wantedNodes, (unsigned long long)s.residentStars);
}

TEST(StarOctreeImage, SameImageAsTheFlatCatalogueFromTheSun)
{
    ASSERT_TRUE(haveGlContext());
    expectSameImage("position = [0.0, 0.0, 0.0]\nlook_at = [1.0, 0.3, 0.2]", 6.5, "from the Sun");
}

// [stars] mag_limit_fov_deg: a limit of 6.5 - 5 log10(2) at a 200-degree reference field is 6.5
// at the scene's 100 degrees, so from the Sun the octree draws what the flat catalogue cut at 6.5
// draws; without the law it draws 1.5 magnitudes less (so the comparison can fail).
TEST(StarOctreeImage, TheLimitDeepensAsTheFieldNarrows)
{
    ASSERT_TRUE(haveGlContext());
    const std::string sun = "position = [0.0, 0.0, 0.0]\nlook_at = [1.0, 0.3, 0.2]";
    const double shallower = 6.5 - 5.0 * std::log10(2.0);
    EXPECT_NEAR(starMagLimitAtField(shallower, 200.0, 100.0), 6.5, 1e-12);
    EXPECT_EQ(starMagLimitAtField(6.5, 0.0, 100.0), 6.5);  // off
    EXPECT_EQ(starMagLimitAtField(6.5, 60.0, 0.0), 6.5);   // no field (orthographic)
    expectSameImage(sun, 6.5, "limit 6.5 at a 100 deg field, from 4.995 at 200 deg", "", shallower,
                    "mag_limit_fov_deg = 200");
    writeCatalogues();
    SceneRenderer fixed(sceneFor("stars.octree", sun, shallower, "mag_limit_fov_deg = 0"));
    SceneRenderer flat(sceneFor("stars.csv", sun, 6.5, "mag_limit_fov_deg = 0"));
    EXPECT_GT(compare(flat.render(0).hdr, fixed.render(0).hdr).worst, 0.1)
        << "without the field's law the octree should draw fewer stars";
}

TEST(StarOctreeImage, SameImageFromAmongTheStarsWithEveryStarDrawn)
{
    ASSERT_TRUE(haveGlContext());
    // Beyond the faintest star's magnitude from anywhere here: both draw every star, so the
    // limit's meaning (from the Sun, from the camera) does not matter.
    expectSameImage("position = [20.0, -12.0, 5.0]\nlook_at = [-30.0, 10.0, 0.0]", 30.0,
                    "from 24 pc");
}

// A dusty nebula in front of the stars, its full resolution deferred by [lod] and made resident
// before the frame (the residency swaps its texture into the star fields): the octree's nodes
// are dimmed through the same texture as the flat catalogue's field.
TEST(StarOctreeImage, SameImageBehindANebulaWhoseFullResolutionStreamsIn)
{
    ASSERT_TRUE(haveGlContext());
    const std::string nebula =
        "[lod]\nimpostor_below_px = 4.0\n"
        "[[nebula]]\nname = \"dust\"\nposition = [20.0, 6.0, 2.0]\nsize_pc = 18.0\n"
        "[nebula.generator]\nseed = 5\nresolution = 64\n";
    expectSameImage("position = [0.0, 0.0, 0.0]\nlook_at = [1.0, 0.3, 0.1]", 30.0,
                    "behind a nebula", nebula);
}

// Culled to the view (the default), a 30-degree view from among the stars draws the image that
// every node gives (cull_to_view = false) exactly, stars whose sprites reach in from outside the
// frame included, from fewer nodes. (Every other test here culls too, against the flat
// catalogue, which is never culled.)
TEST(StarOctreeImage, CullingToTheViewKeepsTheImageFromFewerNodes)
{
    ASSERT_TRUE(haveGlContext());
    writeCatalogues();
    const std::string camera = "position = [0.0, 0.0, 0.0]\nlook_at = [1.0, 0.3, 0.2]";
    SceneRenderer culled(sceneFor("stars.octree", camera, 30.0, "bloom = true", "", 30.0));
    SceneRenderer every(
        sceneFor("stars.octree", camera, 30.0, "bloom = true\ncull_to_view = false", "", 30.0));
    const HdrImage a = culled.render(0).hdr;
    const HdrImage b = every.render(0).hdr;
    const Comparison c = compare(b, a);
    EXPECT_GT(c.litPixels, 100u);
    EXPECT_EQ(c.worst, 0.0) << "the same stars, drawn the same way";
    const uint32_t culledNodes = culled.built().starOctree->stats().wantedNodes;
    const uint32_t everyNode = every.built().starOctree->stats().wantedNodes;
    EXPECT_LT(culledNodes, everyNode);
    std::printf("[StarOctreeImage] culled to a 30 deg view: %u of %u nodes, %zu lit values equal\n",
                culledNodes, everyNode, c.litPixels);
}

TEST(StarOctreeImage, BudgetKeepsTheBrightestNodesAndNeverMore)
{
    ASSERT_TRUE(haveGlContext());
    writeCatalogues();
    // 0.25 MiB: 3276 of the 6400 stars.
    const Scene scene =
        sceneFor("stars.octree", "position = [0.0, 0.0, 0.0]\nlook_at = [1.0, 0.3, 0.2]", 30.0,
                 "memory_budget_mib = 0.25\n");
    SceneRenderer renderer(scene);
    const HdrImage image = renderer.render(0).hdr;
    const StarOctreeStreamStats s = renderer.built().starOctree->stats();
    EXPECT_LE(s.peakAdmittedBytes, s.budgetBytes);
    EXPECT_EQ(s.budgetBytes, uint64_t(0.25 * 1024 * 1024));
    EXPECT_GT(s.overBudgetNodes, 0u) << "the stars should not all fit";
    EXPECT_LE(s.residentStars * StarOctreeStreamer::kBytesPerStar, s.budgetBytes);
    EXPECT_GT(s.residentStars * StarOctreeStreamer::kBytesPerStar, s.budgetBytes / 2);
    // The root (the brightest 200 stars) is always among what is kept.
    double sum = 0.0;
    for (size_t k = 0; k < image.rgba.size(); ++k)
        if (k % 4 != 3) sum += image.rgba[k];
    EXPECT_GT(sum, 0.0);
    std::printf(
        "[StarOctreeImage] budget %llu bytes: %llu stars resident, peak %llu bytes, %u "
        "of %u wanted nodes over budget\n",
        (unsigned long long)s.budgetBytes, (unsigned long long)s.residentStars,
        (unsigned long long)s.peakAdmittedBytes, s.overBudgetNodes, s.wantedNodes);
}

}  // namespace
}  // namespace nebula
