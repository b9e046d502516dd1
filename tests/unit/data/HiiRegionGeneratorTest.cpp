// The time-evolving HII region: determinism, the Spitzer law for the front in a uniform cloud,
// mass conservation between steps, shadows behind clumps, and what the channels hold.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "data/HiiRegionGenerator.h"
#include "data/HiiRegionModel.h"

namespace nebula {
namespace {

uint64_t hashVolume(const NebulaVolume& volume)
{
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the bits of every channel and level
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
        add(level.oiii);
    }
    return h;
}

double sum(const GridF& g)
{
    double s = 0.0;
    for (float v : g.values()) s += v;
    return s;
}

// A uniform cloud (u = 1 everywhere, no envelope), 64^3, 8 pc across, Q = 1e49, n0 = 1000:
// R_S = 0.6786 pc = 0.0848 of the edge, 5.4 voxels; R(0.35 Myr) = 2.56 pc = 0.32 of the edge.
HiiRegionParams uniformParams()
{
    HiiRegionParams p;
    p.resolution = 64;
    p.sizePc = 8.0;
    p.ionizingPhotonRate = 1e49;
    p.cloudDensity = 1000.0;
    p.mach = 0.0;
    return p;
}

// The radius (cube edges) where `channel` falls to half its value near the star along the
// direction (dx, dy, dz) in {-1, 0, 1}^3 (an axis), linearly interpolated between voxel centres.
double halfMaxRadius(const GridF& channel, int dx, int dy, int dz)
{
    const int n = channel.nx(), c = n / 2;  // voxel c has its centre half a voxel from the star
    auto at = [&](int i) {
        const int x = dx < 0 ? c - 1 - i : dx > 0 ? c + i : c;
        const int y = dy < 0 ? c - 1 - i : dy > 0 ? c + i : c;
        const int z = dz < 0 ? c - 1 - i : dz > 0 ? c + i : c;
        return double(channel.at(x, y, z));
    };
    const double inside = at(0), half = 0.5 * inside;
    for (int i = 1; i < n / 2; ++i) {
        if (at(i) < half) {
            const double r0 = (i - 0.5) / n, r1 = (i + 0.5) / n;
            return r0 + (r1 - r0) * (at(i - 1) - half) / (at(i - 1) - at(i));
        }
    }
    return 0.5;
}

TEST(HiiRegionGenerator, FrontFollowsTheSpitzerLawInAUniformCloud)
{
    const HiiRegionParams p = uniformParams();
    const HiiRegionGenerator gen(p, GridF(p.resolution, p.resolution, p.resolution, 1.0f));
    const double voxel = 1.0 / p.resolution;
    double worst = 0.0, worstPhotons = 0.0;
    for (double t : {0.0, 0.05, 0.1, 0.2, 0.35}) {
        HiiStepReport report;
        const NebulaVolume v = gen.generate(t, &report);
        // (H2) written out here, so the test does not lean on the code it checks.
        const double rsCm = gen.stromgrenRadiusPc() * hii::kParsecCm;
        const double expected =
            gen.stromgrenRadiusPc() / p.sizePc *
            std::pow(1.0 + 7.0 * 10.0e5 * t * hii::kMyrS / (4.0 * rsCm), 4.0 / 7.0);
        const int axes[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
        for (const auto& a : axes) {
            const double measured = halfMaxRadius(v.finest().emission, a[0], a[1], a[2]);
            worst = std::max(worst, std::fabs(measured - expected) / voxel);
        }
        // Every photon is used inside the cube while the region is ionisation-bounded, so the
        // total emission (sum of (n_e / n0)^2 dV) is the Stromgren sphere's (4 pi / 3) R_S^3 at
        // every time: R^3 n_i^2 is constant (H4). The soft front edge (+-0.75 voxel) adds
        // ~3 (edge / R)^2 / 5 to the volume, 1% for the 5.4-voxel sphere at t = 0.
        const double rs = gen.stromgrenRadiusPc() / p.sizePc;
        const double total = sum(v.finest().emission) * voxel * voxel * voxel;
        const double photonUse = total / (4.0 * M_PI / 3.0 * rs * rs * rs);
        worstPhotons = std::max(worstPhotons, std::fabs(photonUse - 1.0));
        EXPECT_NEAR(photonUse, 1.0, 0.02) << "t " << t;
        // Inside, the ionised gas has the density of (H4).
        EXPECT_NEAR(v.finest().density.at(32, 32, 32), report.ionizedDensityRatio, 1e-6);
    }
    // The ray march (half-voxel midpoint steps), the direction map's interpolation and the
    // half-maximum read between voxel centres each cost a fraction of a voxel: measured worst
    // 0.12 voxel over 5 times x 6 axes (0.7% of the 0.32-edge radius at 0.35 Myr). Using R_S
    // instead of R(t), or t in the wrong unit, moves the front by many voxels.
    RecordProperty("worst_front_error_voxels", std::to_string(worst));
    RecordProperty("worst_photon_balance_error", std::to_string(worstPhotons));
    EXPECT_LT(worst, 0.25);
}

TEST(HiiRegionGenerator, MassIsConservedBetweenSteps)
{
    // Default cloud (Mach 4, Kolmogorov), 64^3, 12 pc: fronts up to ~0.2 of the edge by
    // 0.3 Myr, inside the cloud, so little swept gas reaches the faded faces.
    HiiRegionParams p;
    p.resolution = 64;
    const HiiRegionGenerator gen(p);
    const double cloudMass = sum(gen.cloud());
    double previous = cloudMass, worstStep = 0.0, worstTotal = 0.0, worstPhotons = 0.0;
    for (double t : {0.0, 0.1, 0.2, 0.3}) {
        HiiStepReport report;
        const NebulaVolume v = gen.generate(t, &report);
        const double mass = sum(v.finest().density);
        EXPECT_NEAR(report.massRatio, mass / cloudMass, 1e-9);
        worstStep = std::max(worstStep, std::fabs(mass / previous - 1.0));
        worstTotal = std::max(worstTotal, std::fabs(mass / cloudMass - 1.0));
        previous = mass;
        // Photons: clumps and the opening of thin fingers move fronts, but the budget is
        // handed back to the whole front, so the total emission is still the Stromgren
        // sphere's while (almost) no ray breaks out (0.2% of them by 0.3 Myr here). The ray
        // march samples the cloud trilinearly, the emission at voxel centres (u^2 of an average
        // < average of u^2): measured worst 3.4% over the four steps.
        const double rs = gen.stromgrenRadiusPc() / p.sizePc, voxel = 1.0 / p.resolution;
        const double photonUse =
            sum(v.finest().emission) * voxel * voxel * voxel / (4.0 * M_PI / 3.0 * rs * rs * rs);
        worstPhotons = std::max(worstPhotons, std::fabs(photonUse - 1.0));
        EXPECT_NEAR(photonUse, 1.0, 0.05) << "t " << t;
        EXPECT_LT(report.breakoutFraction, 0.01);
        // The mip pyramid is a box filter: every level holds the same mass per volume.
        const GridF& coarse = v.levels.back().density;
        EXPECT_NEAR(sum(coarse) * std::pow(double(p.resolution / coarse.nx()), 3), mass,
                    1e-4 * mass);
    }
    // The swept-up gas is put back ray by ray; what is lost is the voxelisation of the thin
    // shell and the front's soft edge, and gas pushed into the faded faces. Measured: 0.47%
    // between steps, 0.53% from the cloud by 0.3 Myr. Without the shell 6.6% of the mass would
    // be gone by 0.3 Myr (the ionised region's share), with half of it lost 3.3%: 2% catches
    // both.
    RecordProperty("worst_mass_change_per_step", std::to_string(worstStep));
    RecordProperty("worst_mass_change_total", std::to_string(worstTotal));
    RecordProperty("worst_photon_balance_error", std::to_string(worstPhotons));
    EXPECT_LT(worstStep, 0.02);
    EXPECT_LT(worstTotal, 0.02);
}

TEST(HiiRegionGenerator, SweptUpShellLiesJustOutsideTheFront)
{
    const HiiRegionParams p = uniformParams();
    const int n = p.resolution;
    const HiiRegionGenerator gen(p, GridF(n, n, n, 1.0f));
    const double t = 0.2;
    const NebulaVolume v = gen.generate(t);
    const double front = gen.spitzerRadiusPc(t) / p.sizePc;
    const GridF& rho = v.finest().density;
    // Along +x: low inside, a peak within a few voxels outside, back to the cloud's 1 beyond.
    double peak = 0.0, peakR = 0.0, excess = 0.0;
    for (int i = 0; i < n / 2; ++i) {
        const double r = (i + 0.5) / n;
        const double value = rho.at(n / 2 + i, n / 2, n / 2);
        if (value > peak) peak = value, peakR = r;
        excess += (value - 1.0) * r * r / n;  // mass per steradian relative to the cloud
    }
    EXPECT_GT(peakR, front);
    EXPECT_LT(peakR, front + 4.0 / n);
    // The physical Delta (H6) is 0.2 voxel here, so the shell is spread over the one-voxel
    // minimum: x e^-x peaks at 0.37 M / (Delta (R^2 + 4 R Delta + 6 Delta^2)) = 1.2 above the
    // cloud's 1. A point-sampled peak can miss it by ~0.2.
    EXPECT_GT(peak, 1.8);
    // Per steradian the shell holds what the dilution took out inside, (H5): (1 - s) R^3 / 3,
    // so along the ray the mass relative to the undisturbed cloud sums to ~0. The midpoint sum
    // along one line of voxel centres resolves the one-voxel shell coarsely: measured -5.8% of
    // the swept mass (without a shell: -100%).
    const double s = hii::ionizedDensityRatio(gen.stromgrenRadiusPc(), gen.spitzerRadiusPc(t));
    const double swept = (1.0 - s) * front * front * front / 3.0;
    RecordProperty("ray_mass_balance", std::to_string(excess / swept));
    EXPECT_NEAR(excess / swept, 0.0, 0.1);
    // In 3D (the cloud fills the cube, the shell is far from the faces): the whole mass,
    // measured 0.99993.
    const double cloudMass = double(n) * n * n;
    RecordProperty("uniform_mass_ratio", std::to_string(sum(rho) / cloudMass));
    EXPECT_NEAR(sum(rho) / cloudMass, 1.0, 0.01);
    EXPECT_NEAR(rho.at(n - 4, n / 2, n / 2), 1.0, 0.02);  // undisturbed cloud beyond
}

TEST(HiiRegionGenerator, DenseClumpsCastNeutralShadows)
{
    // A uniform cloud with one dense clump (u = 60, radius 0.03) on the +x axis at 0.1 from the
    // star; R(0.35 Myr) = 0.32 of the edge, well past it.
    HiiRegionParams p = uniformParams();
    const int n = p.resolution;
    GridF cloud(n, n, n, 1.0f);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double dx = (x + 0.5) / n - 0.6, dy = (y + 0.5) / n - 0.5,
                             dz = (z + 0.5) / n - 0.5;
                if (dx * dx + dy * dy + dz * dz < 0.03 * 0.03) cloud.at(x, y, z) = 60.0f;
            }
    const HiiRegionGenerator gen(p, cloud);
    HiiStepReport report;
    const NebulaVolume v = gen.generate(0.35, &report);
    const GridF& rho = v.finest().density;
    const GridF& e = v.finest().emission;
    const int c = n / 2, i = int(0.22 * n);  // r = 0.22: behind the clump, inside R(t) elsewhere
    // Behind the clump: neutral, the cloud's density, no emission.
    EXPECT_NEAR(rho.at(c + i, c, c), 1.0, 0.05);
    EXPECT_EQ(e.at(c + i, c, c), 0.0f);
    // The same radius in the other five axis directions: ionised, diluted, glowing.
    const int others[5][3] = {
        {c - 1 - i, c, c}, {c, c + i, c}, {c, c - 1 - i, c}, {c, c, c + i}, {c, c, c - 1 - i}};
    for (const auto& o : others) {
        EXPECT_NEAR(rho.at(o[0], o[1], o[2]), report.ionizedDensityRatio, 1e-3);
        EXPECT_GT(e.at(o[0], o[1], o[2]),
                  0.5f * float(report.ionizedDensityRatio * report.ionizedDensityRatio));
    }
    // The clump's star-facing skin is ionised at the clump's density: a bright rim, far
    // brighter than the diluted gas around (emission ~ (s u)^2, u = 60).
    double rim = 0.0;
    for (int k = int(0.06 * n); k < int(0.1 * n); ++k)
        rim = std::max(rim, double(e.at(c + k, c, c)));
    EXPECT_GT(rim, 100.0 * report.ionizedDensityRatio * report.ionizedDensityRatio);
    // The shadow is a cone, as wide as the clump seen from the star (~0.3 rad): a ray 0.04 off
    // the axis at r = 0.22 (0.17 rad) is still dark, one 0.12 off (0.48 rad) is ionised.
    EXPECT_EQ(e.at(c + i, c + int(0.06 * n) - 1, c), 0.0f);
    EXPECT_GT(e.at(c + i, c + int(0.12 * n), c), 0.0f);
}

TEST(HiiRegionGenerator, OiiiComesFromTheInnerZone)
{
    HiiRegionParams p;
    p.resolution = 32;
    const HiiRegionGenerator gen(p);
    const NebulaVolume v = gen.generate(0.3);
    const VolumeLevel& f = v.finest();
    // oiii / emission = exp(-(r / (0.6 R(t)))^2): 1 at the star, falling outward.
    const double rO3 = p.oiiiFraction * gen.spitzerRadiusPc(0.3) / p.sizePc;
    int checked = 0;
    for (int x = 16; x < 32; ++x) {
        const double e = f.emission.at(x, 16, 16);
        if (e <= 0.0) continue;
        const double r = std::sqrt(std::pow((x + 0.5) / 32 - 0.5, 2) + 2 * std::pow(0.5 / 32, 2));
        EXPECT_NEAR(f.oiii.at(x, 16, 16) / e, std::exp(-(r / rO3) * (r / rO3)), 1e-5);
        ++checked;
    }
    EXPECT_GT(checked, 2);
}

TEST(HiiRegionGenerator, LevelsAndValues)
{
    HiiRegionParams p;
    p.resolution = 64;
    const HiiRegionGenerator gen(p);
    const NebulaVolume v = gen.generate(0.2);
    ASSERT_EQ(v.levels.size(), 3u);  // 64, 32, 16
    EXPECT_EQ(v.levels.back().resolution(), 16);
    for (const VolumeLevel& level : v.levels) {
        ASSERT_TRUE(level.hasOiii());
        for (const GridF* g : {&level.density, &level.emission, &level.oiii})
            for (float x : g->values()) ASSERT_TRUE(std::isfinite(x) && x >= 0.0f && x < 65504.0f);
    }
    // Faces are empty (face fade of cloud and shell), so no box edge shows: the outermost voxel
    // centres hold only the shell profile's far tail times the fade (~1e-10).
    double maxAll = 0.0, maxFace = 0.0;
    const GridF& rho = v.finest().density;
    for (int z = 0; z < 64; ++z)
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                maxAll = std::max(maxAll, double(rho.at(x, y, z)));
                if (x == 0 || y == 0 || z == 0 || x == 63 || y == 63 || z == 63)
                    maxFace = std::max(maxFace, double(rho.at(x, y, z)));
            }
    EXPECT_LT(maxFace, 1e-3 * maxAll);
}

TEST(HiiRegionGenerator, DeterministicBySeed)
{
    HiiRegionParams p;
    p.resolution = 32;
    const HiiRegionGenerator a(p), b(p);
    EXPECT_EQ(hashVolume(a.generate(0.25)), hashVolume(b.generate(0.25)));
    HiiRegionParams q = p;
    q.seed = p.seed + 1;
    EXPECT_NE(hashVolume(a.generate(0.25)), hashVolume(HiiRegionGenerator(q).generate(0.25)));
    EXPECT_NE(hashVolume(a.generate(0.25)), hashVolume(a.generate(0.3)));  // time matters
}

TEST(HiiRegionGenerator, SameBitsOnEveryMachine)
{
    // As TurbulentCloud.SameBitsOnEveryMachine: update on purpose, never to make it pass on
    // another machine.
    HiiRegionParams p;
    p.resolution = 16;
    const uint64_t h = hashVolume(HiiRegionGenerator(p).generate(0.2));
    EXPECT_EQ(h, 0xfc59dab476825578ull) << std::hex << h;
}

TEST(HiiRegionGenerator, TimeSteps)
{
    EXPECT_EQ(hiiTimeStepsMyr(1, 0.3, 2.0), std::vector<double>({0.3}));
    const std::vector<double> t = hiiTimeStepsMyr(5, 0.1, 0.4);
    ASSERT_EQ(t.size(), 5u);
    EXPECT_DOUBLE_EQ(t[0], 0.1);
    EXPECT_DOUBLE_EQ(t[2], 0.3);
    EXPECT_EQ(t[4], 0.1 + 0.4);  // the last step exactly at start + span
    EXPECT_THROW(hiiTimeStepsMyr(0, 0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(hiiTimeStepsMyr(3, -1.0, 1.0), std::invalid_argument);
}

TEST(HiiRegionGenerator, RejectsBadParameters)
{
    auto bad = [](auto change) {
        HiiRegionParams p;
        p.resolution = 16;
        change(p);
        EXPECT_THROW(HiiRegionGenerator{p}, std::invalid_argument);
    };
    bad([](HiiRegionParams& p) { p.resolution = 100; });
    bad([](HiiRegionParams& p) { p.ionizingPhotonRate = 0.0; });
    bad([](HiiRegionParams& p) { p.cloudDensity = std::nan(""); });
    bad([](HiiRegionParams& p) { p.sizePc = -1.0; });
    bad([](HiiRegionParams& p) { p.shellSoundSpeedKms = 20.0; });  // above the ionised c_s
    HiiRegionParams p;
    p.resolution = 16;
    EXPECT_THROW(HiiRegionGenerator(p, GridF(8, 8, 8, 1.0f)), std::invalid_argument);
    EXPECT_THROW(HiiRegionGenerator(p).generate(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace nebula
