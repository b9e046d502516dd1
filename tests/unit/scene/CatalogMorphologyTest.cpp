// A catalogue nebula whose scene leaves the generator to the catalogue: a seed of its own and
// a shape from its type (scene/CatalogMorphology.h), where the scene gives no value.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "SceneTestUtil.h"
#include "data/NebulaGenerator.h"
#include "scene/CatalogMorphology.h"
#include "scene/NebulaOptics.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

using test::allErrors;

Scene loadText(const std::string& text)
{
    const SceneLoadResult result =
        loadSceneString("[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at_catalog = \"M42\"\n" + text,
                        "morphology.toml", std::string(NEBULA_TESTS_DIR) + "/scenes");
    EXPECT_TRUE(result.ok()) << allErrors(result);
    return result.scene;
}

std::string nebulaEntry(const std::string& id, const std::string& extra = "")
{
    return "[[nebula]]\ncatalog = \"" + id + "\"\nsize_pc = 10.0\n" + extra + "\n";
}

TEST(CatalogMorphology, NebulaeOfOneTypeGetSeedsOfTheirOwn)
{
    // M8 and M16 are both emission nebulae: before, both took seed 1 and were one cloud twice.
    const Scene s = loadText(nebulaEntry("M8") + nebulaEntry("M16"));
    ASSERT_EQ(s.nebulae.size(), 2u);
    EXPECT_NE(s.nebulae[0].generator.seed, s.nebulae[1].generator.seed);
    EXPECT_EQ(s.nebulae[0].generator.seed, catalogSeed("Lagoon Nebula"));
    // Any id of the nebula gives its catalogue name's seed: the same nebula everywhere.
    EXPECT_EQ(loadText(nebulaEntry("NGC 6523")).nebulae[0].generator.seed,
              s.nebulae[0].generator.seed);
    // Pinned: FNV-1a is the same on every machine, so a change of hash shows here, not as a
    // silently different sky.
    EXPECT_EQ(catalogSeed("Lagoon Nebula"), catalogSeed("lagoon nebula"));
    EXPECT_EQ(catalogSeed("Lagoon Nebula"), catalogSeed("LagoonNebula"));
    EXPECT_EQ(catalogSeed("Lagoon Nebula"), 0xabc55b19u);  // FNV-1a of "lagoonnebula", folded

    // Generated, the two clouds differ (the same seed would give identical bits).
    GeneratorParams a = s.nebulae[0].generator, b = s.nebulae[1].generator;
    a.resolution = b.resolution = 16;
    const NebulaVolume va = generateNebula(a), vb = generateNebula(b);
    const GridF &da = va.levels[0].density, &db = vb.levels[0].density;
    double diff = 0.0;
    for (size_t i = 0; i < da.voxelCount(); ++i) diff += std::abs(da.values()[i] - db.values()[i]);
    EXPECT_GT(diff / double(da.voxelCount()), 0.01);
}

TEST(CatalogMorphology, TheScenesOwnValuesWin)
{
    // Only a seed given: the type's shape, the scene's seed.
    const NebulaSettings seeded =
        loadText(nebulaEntry("Helix Nebula", "[nebula.generator]\nseed = 5\nresolution = 32\n"))
            .nebulae[0];
    const CatalogMorphology planetary = catalogMorphology(NebulaType::Planetary);
    EXPECT_EQ(seeded.generator.seed, 5u);
    EXPECT_EQ(seeded.generator.resolution, 32);
    EXPECT_DOUBLE_EQ(seeded.generator.shellRadius, planetary.generator.shellRadius);
    EXPECT_DOUBLE_EQ(seeded.generator.shellDensity, planetary.generator.shellDensity);
    EXPECT_NE(seeded.catalogShape.find("the scene's seed"), std::string::npos);

    // A scene that shapes the generator itself keeps the generator's defaults for the rest
    // (it was tuned against them); the light still follows the type where not given.
    const NebulaSettings n = loadText(nebulaEntry("Helix Nebula",
                                                  "[nebula.generator]\ncavity_radius = 0.1\n"
                                                  "[nebula.emission]\noiii_strength = 0.25\n"))
                                 .nebulae[0];
    EXPECT_EQ(n.generator.seed, catalogSeed("Helix Nebula"));
    EXPECT_DOUBLE_EQ(n.generator.cavityRadius, 0.1);
    EXPECT_DOUBLE_EQ(n.generator.shellRadius, GeneratorParams{}.shellRadius);
    EXPECT_DOUBLE_EQ(n.generator.shellDensity, GeneratorParams{}.shellDensity);
    EXPECT_DOUBLE_EQ(n.emission.o3Strength, 0.25);
    EXPECT_DOUBLE_EQ(n.dust.densityScale, planetary.dustDensityScale);
    EXPECT_NE(n.catalogShape.find("the scene's generator shape"), std::string::npos)
        << n.catalogShape;
}

TEST(CatalogMorphology, EachTypeIsLitAsItsKindIs)
{
    const Scene s =
        loadText(nebulaEntry("M20") + nebulaEntry("NGC 1333") + nebulaEntry("Barnard 68") +
                 nebulaEntry("Ring Nebula") + nebulaEntry("Crab Nebula"));
    ASSERT_EQ(s.nebulae.size(), 5u);
    const NebulaSettings &emission = s.nebulae[0], &reflection = s.nebulae[1], &dark = s.nebulae[2],
                         &planetary = s.nebulae[3], &remnant = s.nebulae[4];
    // Emission: the generator's defaults (tuned on HII regions), the star at the centre.
    EXPECT_DOUBLE_EQ(emission.generator.cavityRadius, GeneratorParams{}.cavityRadius);
    ASSERT_EQ(effectiveIlluminatingStars(emission).size(), 1u);
    EXPECT_EQ(effectiveIlluminatingStars(emission)[0].offsetPc, glm::dvec3(0.0));
    // Every cube gets the light 10^4 L_sun give a 30 pc cube (L / size^2), within the clamp.
    EXPECT_NEAR(effectiveIlluminatingStars(emission)[0].luminosityLsun, 1.0e4 / 9.0, 1e-9);
    EXPECT_DOUBLE_EQ(defaultStarLuminosity(30.0), 1.0e4);
    EXPECT_DOUBLE_EQ(defaultStarLuminosity(3.0), 100.0);
    EXPECT_DOUBLE_EQ(defaultStarLuminosity(0.01), 1.0);
    EXPECT_DOUBLE_EQ(defaultStarLuminosity(1000.0), 1.0e6);
    // Reflection: the star beside the cloud, no ionised gas.
    ASSERT_EQ(effectiveIlluminatingStars(reflection).size(), 1u);
    EXPECT_GT(glm::length(effectiveIlluminatingStars(reflection)[0].offsetPc), 0.3 * 10.0);
    EXPECT_EQ(reflection.generator.emissionStrength, 0.0);
    EXPECT_EQ(reflection.emission.haStrength, 0.0);
    // Dark: no star, thick dust, no gas glow.
    EXPECT_TRUE(effectiveIlluminatingStars(dark).empty());
    EXPECT_GT(dark.dust.densityScale, DustSettings{}.densityScale);
    EXPECT_EQ(dark.emission.haStrength, 0.0);
    // Planetary: [OIII] glows; supernova remnant: H-alpha, no star.
    EXPECT_GT(planetary.emission.o3Strength, 0.0);
    EXPECT_LT(planetary.dust.densityScale, 1.0);  // little dust: the lines' light
    EXPECT_GT(remnant.emission.haStrength, 0.0);
    EXPECT_TRUE(effectiveIlluminatingStars(remnant).empty());
    EXPECT_NE(describeScene(s).find("lit by no star"), std::string::npos);
}

TEST(CatalogMorphology, AFileOrAnHiiRegionKeepsWhatItIs)
{
    const Scene s = loadText(nebulaEntry("Helix Nebula", "data = \"nowhere.h5\"\n"));
    EXPECT_EQ(s.nebulae[0].generator.seed, GeneratorParams{}.seed);
    EXPECT_TRUE(s.nebulae[0].catalogShape.empty());
}

// Mean density in spherical shells about the cube centre, r in cube edges, bins of 1/32.
std::vector<double> radialProfile(const GridF& density)
{
    const int n = density.nx();
    std::vector<double> sum(16, 0.0), count(16, 0.0);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double r =
                    std::sqrt(std::pow((x + 0.5) / n - 0.5, 2) + std::pow((y + 0.5) / n - 0.5, 2) +
                              std::pow((z + 0.5) / n - 0.5, 2));
                const int bin = int(r * 32.0);
                if (bin >= 16) continue;
                sum[bin] += density.at(x, y, z);
                count[bin] += 1.0;
            }
    for (int i = 0; i < 16; ++i) sum[i] = count[i] > 0 ? sum[i] / count[i] : 0.0;
    return sum;
}

int peakBin(const std::vector<double>& profile)
{
    int best = 0;
    for (int i = 1; i < int(profile.size()); ++i)
        if (profile[i] > profile[best]) best = i;
    return best;
}

NebulaVolume generated(NebulaType type)
{
    GeneratorParams p = catalogMorphology(type).generator;
    p.seed = 7;
    p.resolution = 64;
    return generateNebula(p);
}

TEST(CatalogMorphology, TheShapesAreWhatTheTypesSay)
{
    const NebulaVolume emission = generated(NebulaType::Emission);
    const NebulaVolume reflection = generated(NebulaType::Reflection);
    const NebulaVolume planetary = generated(NebulaType::Planetary);
    const NebulaVolume remnant = generated(NebulaType::SupernovaRemnant);
    const NebulaVolume dark = generated(NebulaType::Dark);
    const std::vector<double> e = radialProfile(emission.levels[0].density),
                              r = radialProfile(reflection.levels[0].density),
                              p = radialProfile(planetary.levels[0].density),
                              s = radialProfile(remnant.levels[0].density),
                              d = radialProfile(dark.levels[0].density);
    for (const auto* profile : {&e, &r, &p, &s, &d}) {
        std::string row;
        for (double v : *profile) row += std::to_string(v).substr(0, 5) + " ";
        std::cout << "[profile] " << row << "\n";
    }
    // Radial profiles in bins of 1/32 cube edge (printed above, seed 7 at 64^3). The bounds are
    // what each shape is for, with room for the turbulence of one seed: a cavity is under a
    // tenth of its rim, a filled cloud over half of its peak at its centre.
    const auto centre = [](const std::vector<double>& v) { return (v[0] + v[1] + v[2]) / 3.0; };
    const auto aboveHalf = [](const std::vector<double>& v) {
        const double half = 0.5 * v[size_t(peakBin(v))];
        return std::count_if(v.begin(), v.end(), [&](double x) { return x > half; });
    };
    // Emission: a cavity, the rim at the generator's shell radius 0.27 (bins 7..10).
    EXPECT_LT(centre(e), 0.1 * e[size_t(peakBin(e))]);
    EXPECT_GE(peakBin(e), 7);
    EXPECT_LE(peakBin(e), 10);
    // Planetary: a cavity too, and a thinner shell than the emission nebula's rim.
    EXPECT_LT(centre(p), 0.1 * p[size_t(peakBin(p))]);
    EXPECT_LT(aboveHalf(p), aboveHalf(e));
    // Supernova remnant: the shell far out (0.4 edges: bins 11..14), empty inside.
    EXPECT_GE(peakBin(s), 11);
    EXPECT_LT(centre(s), 0.25 * s[size_t(peakBin(s))]);
    // Reflection: dust without a hole, filling the cube to ~0.3 edges (bin 9 still > 1/3 peak).
    EXPECT_GT(centre(r), 0.5 * r[size_t(peakBin(r))]);
    EXPECT_GT(r[9], r[size_t(peakBin(r))] / 3.0);
    // Dark: a compact globule, densest at its centre, gone by 0.25 edges (bin 8).
    EXPECT_LE(peakBin(d), 2);
    EXPECT_LT(d[8], 0.05 * d[size_t(peakBin(d))]);
    // No ionised gas where the type has none.
    for (const NebulaVolume* none : {&reflection, &dark})
        for (float v : none->levels[0].emission.values()) ASSERT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace nebula
