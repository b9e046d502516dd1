// Star light stored in the nebula file (nebula prep / gen --scene, scene/StoredStarLight.h): a
// nebula whose file stores its stars' optical columns draws exactly, to the bit, what the same
// file without them draws after sweeping at load; for every path that sweeps (the full drawable,
// multiple-scattering passes, the [lod] impostor level and the finest level loaded in the
// background, streamed time steps), whatever the dust, and it falls back to sweeping for a star
// that moved or a column made by another method. A test also proves the columns are really read
// (a file with wrong ones draws something else), so "equal" cannot pass by the columns being
// ignored. 64^3 and 32^3 generated volumes at 64^2 keep each test to a second or two.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "ReflectionTestSupport.h"
#include "data/NebulaFile.h"
#include "data/NebulaGenerator.h"
#include "physics/illumination.h"
#include "scene/NebulaOptics.h"
#include "scene/StoredStarLight.h"

namespace nebula::test {
namespace {

// Two stars (one inside the cloud, one beside it: the star-depth texture is used as well).
const glm::dvec3 kStarA(0.0, 0.0, 0.0), kStarB(3.0, -2.0, 1.0);

std::string sceneText(const std::string& file, const std::string& dust = "density_scale = 3.0\n",
                      const std::string& extra = "", const glm::dvec3& starB = kStarB)
{
    std::ostringstream s;
    s << "[render]\nwidth = 64\nheight = 64\nsteps = 64\njitter = false\n"
         "[camera]\nposition = [4.0, -30.0, 5.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 30.0\n"
      << extra << "[[nebula]]\nname = \"cloud\"\nsize_pc = 10.0\ndata = \"" << file
      << "\"\n[nebula.dust]\n"
      << dust << "[[nebula.star]]\nname = \"A\"\noffset_pc = [" << kStarA.x << ", " << kStarA.y
      << ", " << kStarA.z << "]\nvisible = false\n"
      << "[[nebula.star]]\nname = \"B\"\noffset_pc = [" << starB.x << ", " << starB.y << ", "
      << starB.z << "]\ntemperature_k = 6000.0\nluminosity_lsun = 3000.0\nvisible = false\n";
    return s.str();
}

// The stars of sceneText's nebula, as nebula prep --scene would find them.
StarsToStore sceneStars(const std::string& file)
{
    const Scene scene = sceneFromText(sceneText(file));
    StarsToStore stars;
    for (const NebulaStarSettings& star : effectiveIlluminatingStars(scene.nebulae[0])) {
        stars.positions.push_back(starPositionTex(scene.nebulae[0], star));
        stars.names.push_back(star.name);
    }
    stars.source = "StoredStarLightTest";
    return stars;
}

NebulaVolume cloud(int resolution, uint32_t seed = 7)
{
    GeneratorParams params;
    params.seed = seed;
    params.resolution = resolution;
    params.octaves = 4;
    return generateNebula(params);
}

// The same volume twice: "<name>-plain.h5" without star light, "<name>-stored.h5" with the
// light of sceneText's stars (or with `alter` applied to the columns first).
template <class Alter>
void writePair(const std::string& name, const NebulaVolume& volume, Alter alter)
{
    writeNebulaFile(outputPath(name + "-plain.h5"), volume, "StoredStarLightTest", "plain");
    NebulaVolume lit = volume;
    const StarsToStore stars = sceneStars(name + "-stored.h5");
    storeStarColumns(lit, stars);
    for (VolumeLevel& level : lit.levels)
        for (StoredStarColumn& column : level.starColumns) alter(column);
    NebulaFileMetadata metadata;
    metadata.creator = "StoredStarLightTest";
    describeStoredStars(metadata, stars);
    writeNebulaFile(outputPath(name + "-stored.h5"), lit, metadata);
}

void writePair(const std::string& name, const NebulaVolume& volume)
{
    writePair(name, volume, [](StoredStarColumn&) {});
}

double maxDifference(const HdrImage& a, const HdrImage& b)
{
    EXPECT_EQ(a.rgba.size(), b.rgba.size());
    double worst = 0.0;
    for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
        worst = std::max(worst, double(std::fabs(a.rgba[i] - b.rgba[i])));
    return worst;
}

// Renders the scene of sceneText(...) once with the stored file, once with the plain one.
struct Pair {
    HdrImage stored, plain;
};
Pair renderPair(const std::string& name, const std::string& dust = "density_scale = 3.0\n",
                const std::string& extra = "", const glm::dvec3& starB = kStarB)
{
    Pair pair;
    pair.stored = renderHdr(sceneFromText(sceneText(name + "-stored.h5", dust, extra, starB)));
    pair.plain = renderHdr(sceneFromText(sceneText(name + "-plain.h5", dust, extra, starB)));
    return pair;
}

// Writes the pair of `volume` and expects the stored file to draw exactly what the plain one does.
void expectDrawnAsSwept(const std::string& name, const NebulaVolume& volume,
                        const std::string& dust = "density_scale = 3.0\n",
                        const std::string& extra = "", const glm::dvec3& starB = kStarB)
{
    writePair(name, volume);
    const Pair pair = renderPair(name, dust, extra, starB);
    EXPECT_EQ(maxDifference(pair.stored, pair.plain), 0.0) << name;
}

void zeroColumn(StoredStarColumn& c)
{
    std::fill(c.column.values().begin(), c.column.values().end(), 0.0f);
}

TEST(StoredStarLight, DrawsWhatTheSweepDrawsToTheBit)
{
    ASSERT_TRUE(haveGlContext());
    expectDrawnAsSwept("stored-exact", cloud(64));
}

// The columns do not depend on the dust: another density scale, albedo and R_V still use them
// (the renderer scales the column by density_scale / albedo, as the sweep does).
TEST(StoredStarLight, ServesAnyDust)
{
    ASSERT_TRUE(haveGlContext());
    expectDrawnAsSwept("stored-dust", cloud(64), "density_scale = 7.0\nalbedo = 0.35\nr_v = 5.0\n");
}

// Proof that the columns are read: a file whose columns are zero (no dust between the stars
// and any voxel) draws a brighter nebula than the sweep; one whose zeros carry another method's
// name is swept again and draws exactly what the sweep draws.
TEST(StoredStarLight, IsReallyReadAndAnotherMethodsIsSweptAgain)
{
    ASSERT_TRUE(haveGlContext());
    const NebulaVolume volume = cloud(64);
    writePair("stored-zero", volume, zeroColumn);
    const Pair zero = renderPair("stored-zero");
    double storedSum = 0.0, plainSum = 0.0;
    for (size_t i = 0; i < zero.plain.rgba.size(); ++i)
        if (i % 4 != 3) storedSum += zero.stored.rgba[i], plainSum += zero.plain.rgba[i];
    EXPECT_GT(storedSum, 1.05 * plainSum) << "the stored (unattenuated) light was not used";

    writePair("stored-other", volume, [](StoredStarColumn& c) {
        zeroColumn(c);
        c.method = "another sweep";
    });
    const Pair other = renderPair("stored-other");
    EXPECT_EQ(maxDifference(other.stored, other.plain), 0.0);
}

// A star the file has no column for (moved in the scene) is swept; the other still read.
TEST(StoredStarLight, AMovedStarIsSweptAndTheOtherStillRead)
{
    ASSERT_TRUE(haveGlContext());
    writePair("stored-moved", cloud(64), [](StoredStarColumn& c) {
        // Star A's columns are made wrong on purpose: if the moved B made the renderer sweep
        // both, the image would equal the plain one; with A read, it must not.
        if (c.positionTex == glm::dvec3(0.5)) zeroColumn(c);
    });
    const Pair moved = renderPair("stored-moved", "density_scale = 3.0\n", "", {-2.0, 1.0, 2.5});
    EXPECT_GT(maxDifference(moved.stored, moved.plain), 0.0) << "star A's column was not read";
    expectDrawnAsSwept("stored-moved-exact", cloud(64), "density_scale = 3.0\n", "",
                       {-2.0, 1.0, 2.5});
}

// Multiple scattering sweeps the stars through coarse levels: the file's own 32^3 and 16^3
// levels are read, the ones it lacks swept.
TEST(StoredStarLight, MultipleScatteringDrawsWhatTheSweepDraws)
{
    ASSERT_TRUE(haveGlContext());
    expectDrawnAsSwept("stored-ms", cloud(64), "density_scale = 3.0\nmultiple_scattering = true\n");
}

// Under [lod]: the impostor level at set-up, then the finest loaded for the near frame
// (FullResolutionResidency, through LevelTexels).
TEST(StoredStarLight, LodImpostorAndFullResolutionDrawWhatTheSweepDraws)
{
    ASSERT_TRUE(haveGlContext());
    const std::string lod = "[lod]\nimpostor_below_px = 24.0\nfade_px = 8.0\nimpostor_level = 32\n";
    // Near (the scene's camera: ~40 px across, drawn in full from the finest level, loaded
    // before the offline frame draws it); far (~4 px), the impostor made from the 32^3 level.
    expectDrawnAsSwept("stored-lod", cloud(64), "density_scale = 3.0\n", lod);
    Scene far = sceneFromText(sceneText("stored-lod-stored.h5", "density_scale = 3.0\n", lod));
    Scene farPlain = sceneFromText(sceneText("stored-lod-plain.h5", "density_scale = 3.0\n", lod));
    for (Scene* s : {&far, &farPlain}) s->camera.position = glm::dvec3(40.0, -300.0, 50.0);
    EXPECT_EQ(maxDifference(renderHdr(far), renderHdr(farPlain)), 0.0);
}

// A time-evolving nebula: every step stores its own columns; a time between two steps blends
// two streamed steps, each read with its columns.
TEST(StoredStarLight, TimeStepsDrawWhatTheSweepDraws)
{
    ASSERT_TRUE(haveGlContext());
    const StarsToStore stars = sceneStars("stored-steps-stored.h5");
    for (const bool store : {false, true}) {
        NebulaFileMetadata metadata;
        metadata.creator = "StoredStarLightTest";
        metadata.timesMyr = {0.0, 1.0, 2.0};
        if (store) describeStoredStars(metadata, stars);
        NebulaFileWriter writer(
            outputPath(store ? "stored-steps-stored.h5" : "stored-steps-plain.h5"), metadata, 3);
        for (int t = 0; t < 3; ++t) {
            NebulaVolume volume = cloud(32, uint32_t(20 + t));
            if (store) storeStarColumns(volume, stars);
            writer.writeTimeStep(t, volume);
        }
        writer.commit();
    }
    const std::string clock = "[clock]\nstart_myr = 1.25\n";
    const Pair pair = renderPair("stored-steps", "density_scale = 3.0\n", clock);
    EXPECT_EQ(maxDifference(pair.stored, pair.plain), 0.0);
}

}  // namespace
}  // namespace nebula::test
