// The procedural nebula: contract (levels, errors), determinism, and that its statistics are
// those of a wind-blown emission nebula rather than of a blob.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "data/NebulaGenerator.h"

namespace nebula {
namespace {

// FNV-1a over the bits of every value of every level: equal hashes <=> bit-identical volumes
// (for our purposes).
uint64_t hashVolume(const NebulaVolume& volume)
{
    uint64_t h = 1469598103934665603ull;
    auto add = [&](const GridF& g) {
        for (float v : g.values()) {
            uint32_t bits;
            std::memcpy(&bits, &v, sizeof bits);
            for (int b = 0; b < 4; ++b) {
                h ^= (bits >> (8 * b)) & 0xffu;
                h *= 1099511628211ull;
            }
        }
    };
    for (const VolumeLevel& level : volume.levels) {
        add(level.density);
        add(level.emission);
    }
    return h;
}

double correlation(const GridF& a, const GridF& b)
{
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    const double n = double(a.voxelCount());
    for (size_t i = 0; i < a.voxelCount(); ++i) {
        const double x = a.values()[i], y = b.values()[i];
        sa += x;
        sb += y;
        saa += x * x;
        sbb += y * y;
        sab += x * y;
    }
    const double cov = sab / n - (sa / n) * (sb / n);
    return cov / std::sqrt((saa / n - sa * sa / (n * n)) * (sbb / n - sb * sb / (n * n)));
}

double radiusOf(int i, int n) { return (i + 0.5) / n - 0.5; }

// One 128^3 nebula with default parameters, shared: generating it costs ~1 s of CPU.
class GeneratedNebula : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        s_params = GeneratorParams{};
        s_volume = new NebulaVolume(generateNebula(s_params));
    }
    static void TearDownTestSuite()
    {
        delete s_volume;
        s_volume = nullptr;
    }
    static const VolumeLevel& finest() { return s_volume->finest(); }

    static GeneratorParams s_params;
    static NebulaVolume* s_volume;
};
GeneratorParams GeneratedNebula::s_params;
NebulaVolume* GeneratedNebula::s_volume = nullptr;

TEST_F(GeneratedNebula, HasLevelsFromTheResolutionDownTo16)
{
    ASSERT_EQ(s_volume->levels.size(), 4u);
    const int expected[4] = {128, 64, 32, 16};
    for (int i = 0; i < 4; ++i) {
        const VolumeLevel& level = s_volume->levels[size_t(i)];
        EXPECT_EQ(level.density.nx(), expected[i]);
        EXPECT_EQ(level.density.nz(), expected[i]);
        EXPECT_EQ(level.emission.ny(), expected[i]);
    }
}

TEST_F(GeneratedNebula, ValuesAreFiniteNonNegativeAndInARendererFriendlyRange)
{
    double sumRho = 0.0, sumE = 0.0, maxRho = 0.0;
    size_t above2 = 0;
    const auto& rho = finest().density.values();
    const auto& e = finest().emission.values();
    for (size_t i = 0; i < rho.size(); ++i) {
        ASSERT_TRUE(std::isfinite(rho[i]) && rho[i] >= 0.0f) << i;
        ASSERT_TRUE(std::isfinite(e[i]) && e[i] >= 0.0f) << i;
        sumRho += rho[i];
        sumE += e[i];
        maxRho = std::max(maxRho, double(rho[i]));
        above2 += rho[i] > 2.0f;
    }
    const double meanRho = sumRho / double(rho.size()), meanE = sumE / double(e.size());
    // Mostly empty space around clumpy gas: mean well below 1 (0.09 measured), but not empty.
    EXPECT_GT(meanRho, 0.02);
    EXPECT_LT(meanRho, 0.3);
    // The soft ceiling keeps every density below 3, and only the densest knots above 2
    // (~1% measured; 3% would mean the ceiling no longer acts softly).
    EXPECT_LT(maxRho, 3.0);
    EXPECT_LT(double(above2) / double(rho.size()), 0.03);
    // Emission of the same order as density (0.03 measured): neither negligible nor dominant.
    EXPECT_GT(meanE, 0.1 * meanRho);
    EXPECT_LT(meanE, 2.0 * meanRho);
}

TEST_F(GeneratedNebula, FacesAreEmptySoTheBoxNeverShows)
{
    const GridF& rho = finest().density;
    const GridF& e = finest().emission;
    const int n = rho.nx();
    double maxAll = 0.0, maxFace = 0.0, maxFaceE = 0.0, maxE = 0.0;
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                maxAll = std::max(maxAll, double(rho.at(x, y, z)));
                maxE = std::max(maxE, double(e.at(x, y, z)));
                if (x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1) {
                    maxFace = std::max(maxFace, double(rho.at(x, y, z)));
                    maxFaceE = std::max(maxFaceE, double(e.at(x, y, z)));
                }
            }
        }
    }
    // The face fade is (smoothstep)^2 of the distance to the face, ~1e-5 at the outermost
    // voxel centres of 128^3 even at full density; 1e-3 of the maximum is invisible.
    EXPECT_LT(maxFace, 1e-3 * maxAll);
    EXPECT_LT(maxFaceE, 1e-3 * maxE);
}

TEST_F(GeneratedNebula, CavityIsEmptierThanTheShell)
{
    const GridF& rho = finest().density;
    const int n = rho.nx();
    double cavity = 0.0, shell = 0.0;
    int cavityCount = 0, shellCount = 0;
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const double r =
                    std::sqrt(radiusOf(x, n) * radiusOf(x, n) + radiusOf(y, n) * radiusOf(y, n) +
                              radiusOf(z, n) * radiusOf(z, n));
                if (r < 0.5 * s_params.cavityRadius) {
                    cavity += rho.at(x, y, z);
                    ++cavityCount;
                } else if (std::fabs(r - s_params.shellRadius) < 0.5 * s_params.shellThickness) {
                    shell += rho.at(x, y, z);
                    ++shellCount;
                }
            }
        }
    }
    ASSERT_GT(cavityCount, 0);
    ASSERT_GT(shellCount, 0);
    // Measured ratio ~0.07 (wind-blown gas at 5% of ambient); 0.25 allows other shapes of the
    // same kind but fails for a filled ball or a flat cloud (ratio ~1).
    EXPECT_LT(cavity / cavityCount, 0.25 * (shell / shellCount));
}

TEST_F(GeneratedNebula, EmissionComesFromInsideTheShell)
{
    const GridF& e = finest().emission;
    const int n = e.nx();
    double inside = 0.0, total = 0.0, farOut = 0.0, weightedR = 0.0;
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const double r =
                    std::sqrt(radiusOf(x, n) * radiusOf(x, n) + radiusOf(y, n) * radiusOf(y, n) +
                              radiusOf(z, n) * radiusOf(z, n));
                const double v = e.at(x, y, z);
                total += v;
                weightedR += v * r;
                if (r < s_params.shellRadius + s_params.shellThickness) inside += v;
                if (r > 0.45) farOut += v;
            }
        }
    }
    ASSERT_GT(total, 0.0);
    // The ionisation front sits on the inner face of the shell (92% inside measured; the rest
    // where the shell is broken and the front runs out into the cloud).
    EXPECT_GT(inside / total, 0.7);
    // The far outer cloud (beyond r = 0.45; the envelope is at ~0.39) is neutral: it must not
    // glow. 0.1-0.4% measured over four seeds, from rays that escape through a broken shell.
    EXPECT_LT(farOut / total, 0.01);
    // And the glow is a rim, not a filled ball: its mean radius lies between the cavity and
    // the shell's outer edge (0.26 measured; a uniform ball of radius 0.3 would give 0.22,
    // gas at the centre ~0).
    const double meanR = weightedR / total;
    EXPECT_GT(meanR, s_params.cavityRadius);
    EXPECT_LT(meanR, s_params.shellRadius + s_params.shellThickness);
}

TEST_F(GeneratedNebula, DenseGasBeyondTheFrontStaysNeutral)
{
    // Emission is not merely a function of density: the star ionises only what its photons
    // reach, so most of the dense cloud (outside the shell, behind clumps) must stay dark.
    const auto& rho = finest().density.values();
    const auto& e = finest().emission.values();
    size_t dense = 0, neutral = 0;
    for (size_t i = 0; i < rho.size(); ++i) {
        if (rho[i] <= 0.3f) continue;
        ++dense;
        // Under 1% of what fully ionised gas of this density would emit (2.5 per rho^2 is
        // the generator's emission scale).
        neutral += e[i] < 0.01 * s_params.emissionStrength * 2.5 * rho[i] * rho[i];
    }
    ASSERT_GT(dense, 0u);
    // 72-78% measured over four seeds; an ionisation-blind generator gives 0%.
    EXPECT_GT(double(neutral) / double(dense), 0.4);
    EXPECT_LT(double(neutral) / double(dense), 0.98);  // and the front is not in the cavity
}

TEST_F(GeneratedNebula, DirectCoarseGenerationMatchesTheDownsampledFineOne)
{
    GeneratorParams coarse = s_params;
    coarse.resolution = 64;
    const NebulaVolume direct = generateNebula(coarse);
    const VolumeLevel& downsampled = s_volume->levels[1];
    // Both are the same continuous field, point-sampled with a 64^3 band limit vs box-filtered
    // from 128^3. Density differs only by the finest octave: 0.997 measured.
    EXPECT_GT(correlation(direct.finest().density, downsampled.density), 0.95);
    // Emission ~ rho^2 in a skin one or two 64^3 voxels thick aliases more under point
    // sampling: 0.93 measured over several seeds.
    EXPECT_GT(correlation(direct.finest().emission, downsampled.emission), 0.9);
}

TEST(NebulaGenerator, FacesStayEmptyEvenWhenTheNebulaFillsTheCube)
{
    // A shell reaching the faces: now only the face fade keeps the box edges invisible.
    GeneratorParams p;
    p.resolution = 64;
    p.shellRadius = 0.45;
    const NebulaVolume volume = generateNebula(p);
    const GridF& rho = volume.finest().density;
    const int n = rho.nx();
    double maxAll = 0.0, maxFace = 0.0;
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                maxAll = std::max(maxAll, double(rho.at(x, y, z)));
                if (x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1) {
                    maxFace = std::max(maxFace, double(rho.at(x, y, z)));
                }
            }
        }
    }
    // At 64^3 the outermost centres lie 1/128 from the face: (smoothstep)^2 there is ~2e-5.
    EXPECT_LT(maxFace, 1e-3 * maxAll);
    EXPECT_GT(maxAll, 0.5);  // and the nebula is really there
}

TEST(NebulaGenerator, SameParametersGiveBitIdenticalVolumes)
{
    GeneratorParams p;
    p.resolution = 64;
    EXPECT_EQ(hashVolume(generateNebula(p)), hashVolume(generateNebula(p)));
}

TEST(NebulaGenerator, SameBitsOnEveryMachine)
{
    // Integer hashing and correctly rounded float operations only, so this hash must hold
    // wherever the code is built without floating-point contraction (FMA) or fast-math. If
    // you change the generator on purpose, update it; if it changes on another machine or
    // compiler, the claim in NebulaGenerator.h is broken there.
    GeneratorParams p;
    p.resolution = 16;
    EXPECT_EQ(hashVolume(generateNebula(p)), 0x448066670fa90fa0ull);
}

TEST(NebulaGenerator, DifferentSeedsGiveDifferentNebulae)
{
    GeneratorParams a, b;
    a.resolution = b.resolution = 32;
    b.seed = a.seed + 1;
    const NebulaVolume va = generateNebula(a), vb = generateNebula(b);
    EXPECT_NE(hashVolume(va), hashVolume(vb));
    // Not merely a few bits: the common radial layout correlates two seeds by ~0.3 at most
    // (measured 0.2-0.4 at 128^3); 0.8 would mean the seed barely matters.
    EXPECT_LT(correlation(va.finest().density, vb.finest().density), 0.8);
    EXPECT_LT(correlation(va.finest().emission, vb.finest().emission), 0.8);
}

TEST(NebulaGenerator, ParametersShapeTheNebula)
{
    GeneratorParams base;
    base.resolution = 32;
    GeneratorParams bright = base;
    bright.emissionStrength = 2.0;
    const NebulaVolume a = generateNebula(base), b = generateNebula(bright);
    // emissionStrength scales emission linearly and leaves density alone.
    EXPECT_EQ(a.finest().density.values(), b.finest().density.values());
    for (size_t i = 0; i < a.finest().emission.voxelCount(); i += 97) {
        EXPECT_NEAR(b.finest().emission.values()[i], 2.0f * a.finest().emission.values()[i],
                    1e-6f * (1.0f + a.finest().emission.values()[i]));
    }
}

TEST(NebulaGenerator, RejectsResolutionsThatAreNotPowersOfTwoIn16To512)
{
    for (int n : {0, -16, 8, 15, 17, 100, 513, 1024}) {
        GeneratorParams p;
        p.resolution = n;
        try {
            generateNebula(p);
            ADD_FAILURE() << "no exception for resolution " << n;
        } catch (const std::invalid_argument& e) {
            // The message names the rule and the offending value.
            EXPECT_NE(std::string(e.what()).find("power of two"), std::string::npos);
            EXPECT_NE(std::string(e.what()).find(std::to_string(n)), std::string::npos);
        }
    }
    GeneratorParams smallest;
    smallest.resolution = 16;
    EXPECT_EQ(generateNebula(smallest).levels.size(), 1u);
}

TEST(NebulaGenerator, RejectsParametersOutsideTheirDomain)
{
    auto throwsFor = [](auto change) {
        GeneratorParams p;
        p.resolution = 16;
        change(p);
        try {
            generateNebula(p);
        } catch (const std::invalid_argument&) {
            return true;
        }
        return false;
    };
    EXPECT_TRUE(throwsFor([](GeneratorParams& p) { p.shellThickness = -0.01; }));
    EXPECT_TRUE(throwsFor([](GeneratorParams& p) { p.shellRadius = -0.1; }));
    EXPECT_TRUE(throwsFor([](GeneratorParams& p) { p.octaves = 0; }));
    EXPECT_TRUE(throwsFor([](GeneratorParams& p) { p.baseFrequency = std::nan(""); }));
    EXPECT_TRUE(throwsFor([](GeneratorParams& p) { p.emissionStrength = -1.0; }));
    EXPECT_FALSE(throwsFor([](GeneratorParams& p) { p.turbulence = 0.0; }));
}

TEST(NebulaGenerator, DegenerateButValidShapesGiveFiniteVolumes)
{
    // The scene schema allows zero radii and thickness; they must not produce NaN or inf.
    for (int c = 0; c < 3; ++c) {
        GeneratorParams p;
        p.resolution = 16;
        if (c == 0) p.shellThickness = 0.0;
        if (c == 1) p.shellRadius = 0.0;
        if (c == 2) p.cavityRadius = 0.0;
        const NebulaVolume v = generateNebula(p);
        for (size_t i = 0; i < v.finest().density.voxelCount(); ++i) {
            ASSERT_TRUE(std::isfinite(v.finest().density.values()[i])) << c;
            ASSERT_TRUE(std::isfinite(v.finest().emission.values()[i])) << c;
        }
    }
}

}  // namespace
}  // namespace nebula
