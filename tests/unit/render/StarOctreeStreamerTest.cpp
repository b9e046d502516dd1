// The star octree's streaming (render/stream/StarOctreeStreamer.h), no GL: the budget is never
// exceeded (what it counts, at every moment, flying through a small galaxy), the brightest
// nodes are kept when not all fit, least recently wanted nodes go first, damaged blocks are
// reported once and not drawn, and the tabulated star colour is the exact one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <glm/geometric.hpp>
#include <mutex>
#include <set>

#include "data/StarOctreeFile.h"
#include "data/SyntheticGalaxy.h"
#include "physics/photometry_stars.h"
#include "render/stream/StarOctreeStreamer.h"

namespace nebula {
namespace {

std::shared_ptr<const StarOctreeFile> smallGalaxy()
{
    static const std::string path =
        std::string(NEBULA_TEST_OUTPUT_DIR) + "/streamer_galaxy_1e5.octree";
    static std::once_flag written;
    std::call_once(written, [] {
        GalaxyWriteOptions options;
        options.count = 100000;
        options.seed = 3;
        options.capacity = 1024;
        writeSyntheticGalaxy(path, GalaxyModel{}, options);
    });
    const StarOctreeOpen open = StarOctreeFile::open(path);
    EXPECT_TRUE(open.ok()) << open.error;
    return open.file;
}

// The Sun's galactocentric place in ICRS: the camera path runs from it toward the centre.
glm::dvec3 towardCentre(double pc)
{
    glm::dvec3 centre;
    double half;
    galaxyRootCube(GalaxyModel{}, centre, half);
    return glm::normalize(centre) * pc;
}

TEST(StarOctreeStreamer, FlightStaysWithinTheBudgetAndDrawsWhatFits)
{
    const auto file = smallGalaxy();
    ASSERT_TRUE(file);
    const uint64_t budget = 20000 * StarOctreeStreamer::kBytesPerStar;  // 1/5 of the galaxy
    for (bool background : {false, true}) {
        StarOctreeStreamer streamer(file, budget, background);
        std::set<uint32_t> resident;  // what the renderer would hold
        uint64_t peak = 0;
        for (int frame = 0; frame <= 60; ++frame) {
            const glm::dvec3 camera = towardCentre(8200.0 * frame / 60.0);
            const auto wanted = selectStarOctreeNodes(file->nodes(), camera, 14.0);
            streamer.update(wanted, /*wait=*/frame % 3 == 0);
            for (uint32_t node : streamer.takeEvicted()) EXPECT_EQ(resident.erase(node), 1u);
            for (const auto& loaded : streamer.takeLoaded()) {
                EXPECT_TRUE(resident.insert(loaded.node).second);
                EXPECT_EQ(loaded.sprites.size(), file->nodes()[loaded.node].starCount);
            }
            const StarOctreeStreamStats s = streamer.stats();
            uint64_t held = 0;
            for (uint32_t node : resident) held += streamer.bytesOf(node);
            EXPECT_LE(held, s.admittedBytes);  // what is drawn is counted
            EXPECT_LE(s.admittedBytes, budget) << "frame " << frame;
            peak = std::max(peak, held);
            if (frame % 3 == 0) {
                // After a wait every admitted node is in: the wanted ones, brightest first, up to
                // the first that did not fit.
                const size_t admitted = wanted.size() - s.overBudgetNodes;
                for (size_t k = 0; k < admitted; ++k)
                    EXPECT_TRUE(resident.count(wanted[k].node)) << "frame " << frame;
            }
        }
        const StarOctreeStreamStats s = streamer.stats();
        EXPECT_LE(s.peakAdmittedBytes, budget);
        EXPECT_GT(s.evictions, 0u) << "the flight should need more than the budget holds";
        EXPECT_GT(peak, budget / 2) << "the budget should be used";
        EXPECT_EQ(s.failures, 0u);
    }
}

TEST(StarOctreeStreamer, EverythingWantedIsLoadedWhenItFits)
{
    const auto file = smallGalaxy();
    ASSERT_TRUE(file);
    StarOctreeStreamer streamer(file, uint64_t(1) << 40, false);
    const auto wanted = selectStarOctreeNodes(file->nodes(), glm::dvec3(0.0), 12.0);
    ASSERT_GT(wanted.size(), 1u);
    streamer.update(wanted, true);
    EXPECT_EQ(streamer.stats().overBudgetNodes, 0u);
    std::set<uint32_t> got;
    for (const auto& loaded : streamer.takeLoaded()) got.insert(loaded.node);
    EXPECT_EQ(got.size(), wanted.size());
    // Wanted again: nothing reloaded, nothing evicted.
    streamer.update(wanted, true);
    EXPECT_TRUE(streamer.takeLoaded().empty());
    EXPECT_TRUE(streamer.takeEvicted().empty());
}

TEST(StarOctreeStreamer, DamagedBlockIsReportedOnceAndNotRetried)
{
    const auto good = smallGalaxy();
    ASSERT_TRUE(good);
    std::ifstream in(good->path(), std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    const StarOctreeNode& root = good->nodes()[0];
    const double nan = NAN;
    std::memcpy(bytes.data() + kStarOctreeHeaderBytes + root.firstStar * kStarOctreeStarBytes, &nan,
                sizeof nan);
    const std::string path = std::string(NEBULA_TEST_OUTPUT_DIR) + "/streamer_damaged.octree";
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    const StarOctreeOpen open = StarOctreeFile::open(path);
    ASSERT_TRUE(open.ok()) << open.error;
    StarOctreeStreamer streamer(open.file, uint64_t(1) << 40, false);
    const auto wanted = selectStarOctreeNodes(open.file->nodes(), glm::dvec3(0.0), 10.0);
    streamer.update(wanted, true);
    const auto errors = streamer.takeErrors();
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].find(path + ": node 0 star 0 position"), std::string::npos) << errors[0];
    for (const auto& loaded : streamer.takeLoaded()) EXPECT_NE(loaded.node, 0u);
    streamer.update(wanted, true);
    EXPECT_TRUE(streamer.takeErrors().empty());
    EXPECT_EQ(streamer.stats().failures, 1u);
}

// The colour table against starColourFromBv at B-V values between its knots, over the range
// and beyond it (clamped), and for an unknown B-V.
TEST(StarOctreeStreamer, TabulatedColourIsTheExactOne)
{
    double worst = 0.0;
    for (double bv = -0.6; bv <= 2.2; bv += 0.000731) {
        const glm::dvec3 exact = starColourFromBv(bv);
        const glm::dvec3 table = tabulatedStarColourFromBv(bv);
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(table[c] - exact[c]) / std::max(exact[c], 1e-3));
    }
    // Measured 6e-5 (relative, in blue, where the gamut clip bends the curve); the image test
    // allows 1e-4 of a pixel's value for it.
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(tabulatedStarColourFromBv(NAN), starColourFromBv(NAN));
}

}  // namespace
}  // namespace nebula
