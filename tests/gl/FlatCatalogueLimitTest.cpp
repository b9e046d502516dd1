// A flat catalogue's limit follows the frame's field of view ([stars] mag_limit_fov_deg, issue
// 20: "a limiting magnitude that deepens as the field narrows, as Stellarium's does"), as a star
// octree's does: every star to the catalogue's end is in the field, sorted by V, and each frame
// draws those within mag_limit + 5 log10(mag_limit_fov_deg / fov) (StarField::setCutLimit).
//
// Exactness: the same stars drawn in the same order give the same HDR image bit for bit, so the
// comparisons here are exact (0); a star too many or too few changes pixels by its whole value.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "GlTestSupport.h"
#include "physics/star_sprite.h"
#include "render/core/SceneRenderer.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;
using test::haveGlContext;

fs::path workFolder()
{
    const fs::path folder = fs::path(NEBULA_TEST_OUTPUT_DIR) / "flat_catalogue_limit" /
                            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(folder);
    return folder;
}

// 3000 stars within 60 pc, V from -1.5 to 11 (more faint than bright).
std::string writeCatalogue()
{
    const fs::path path = workFolder() / "stars.csv";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::ofstream csv(path);
    csv << "name,ra,dec,parallax_mas,vmag,bv\n";
    csv.precision(17);
    for (int i = 0; i < 3000; ++i) {
        const double ra = 360.0 * u(rng);
        const double dec = std::asin(2.0 * u(rng) - 1.0) * 180.0 / M_PI;
        const double distance = 1.5 + 58.5 * std::cbrt(u(rng));
        csv << "s" << i << "," << ra << "," << dec << "," << 1000.0 / distance << ","
            << -1.5 + 12.5 * u(rng) * u(rng) << "," << -0.3 + 2.1 * u(rng) << "\n";
    }
    return path.string();
}

Scene sceneFor(const std::string& catalog, double magLimit, const std::string& starsExtra,
               double fovDeg, const std::string& projection = "perspective")
{
    static int count = 0;
    const fs::path path = workFolder() / ("scene" + std::to_string(count++) + ".toml");
    std::ofstream toml(path);
    toml << "format = 1\n[render]\nwidth = 160\nheight = 120\nexposure = 0.0\n"
         << "[stars]\ncatalog = \"" << catalog << "\"\nmag_limit = " << magLimit
         << "\nbrightness = 3.0\n"
         << starsExtra << "\n[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [1.0, 0.3, 0.2]\n"
         << "fov_deg = " << fovDeg << "\nprojection = \"" << projection << "\"\n";
    toml.close();
    const SceneLoadResult loaded = loadSceneFile(path.string());
    EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? std::string()
                                                       : loaded.errors.front().format());
    return loaded.scene;
}

size_t differingValues(const HdrImage& a, const HdrImage& b)
{
    EXPECT_EQ(a.rgba.size(), b.rgba.size());
    size_t n = 0;
    for (size_t k = 0; k < a.rgba.size() && k < b.rgba.size(); ++k) n += a.rgba[k] != b.rgba[k];
    return n;
}

// How many stars of the CSV catalogue have V <= limit (its fifth field).
size_t starsAtMostV(const std::string& csvPath, double limit)
{
    size_t n = 0;
    std::ifstream csv(csvPath);
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
        size_t comma = 0;
        for (int field = 0; field < 4; ++field) comma = line.find(',', comma) + 1;
        n += std::stod(line.substr(comma)) <= limit;
    }
    return n;
}

// mag_limit 6.5 at a 200 deg reference is 6.5 + 5 log10 2 at the frame's 100 deg: exactly the
// image of the law switched off at that limit, and not the image of 6.5.
TEST(FlatCatalogueLimit, DeepensAsTheFieldNarrows)
{
    ASSERT_TRUE(haveGlContext());
    const std::string catalog = writeCatalogue();
    const double deeper = starMagLimitAtField(6.5, 200.0, 100.0);
    EXPECT_NEAR(deeper, 6.5 + 5.0 * std::log10(2.0), 1e-12);
    SceneRenderer law(sceneFor(catalog, 6.5, "mag_limit_fov_deg = 200", 100.0));
    SceneRenderer fixedDeeper(sceneFor(catalog, deeper, "mag_limit_fov_deg = 0", 100.0));
    SceneRenderer fixed(sceneFor(catalog, 6.5, "mag_limit_fov_deg = 0", 100.0));
    const HdrImage a = law.render(0).hdr;
    EXPECT_EQ(differingValues(a, fixedDeeper.render(0).hdr), 0u);
    EXPECT_GT(differingValues(a, fixed.render(0).hdr), 100u) << "6.5 should draw fewer stars";
    // What is drawn: every star within the frame's limit, of all that were loaded.
    ASSERT_TRUE(law.built().catalogStarField);
    const StarField& field = *law.built().catalogStarField;
    EXPECT_EQ(field.starCount(), 3000u);  // every star: a later frame may narrow further
    EXPECT_EQ(field.drawnStarCount(), starsAtMostV(catalog, deeper));
    EXPECT_LT(field.drawnStarCount(), 3000u);
    // Switched off, the field holds only the stars within mag_limit.
    EXPECT_EQ(fixed.built().catalogStarField->starCount(), starsAtMostV(catalog, 6.5));
}

// A dome (and a 360 view) keeps mag_limit: its audience sees the sky at its natural scale.
TEST(FlatCatalogueLimit, ADomeKeepsTheLimitAsGiven)
{
    ASSERT_TRUE(haveGlContext());
    const std::string catalog = writeCatalogue();
    SceneRenderer law(sceneFor(catalog, 6.5, "mag_limit_fov_deg = 20", 100.0, "fisheye"));
    SceneRenderer fixed(sceneFor(catalog, 6.5, "mag_limit_fov_deg = 0", 100.0, "fisheye"));
    EXPECT_EQ(differingValues(law.render(0).hdr, fixed.render(0).hdr), 0u);
}

}  // namespace
}  // namespace nebula
