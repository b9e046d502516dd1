// The cube map of functions of direction used by the nebula generator.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "data/DirectionMap.h"

namespace nebula {
namespace {

// A smooth function on the sphere with different values on every face.
float probe(const glm::vec3& d)
{
    const glm::vec3 u = glm::normalize(d);
    return u.x + 2.0f * u.y + 3.0f * u.z + u.x * u.y;
}

DirectionMap<1> tabulated(int nodesPerEdge)
{
    DirectionMap<1> map(nodesPerEdge);
    for (int k = 0; k < map.nodeCount(); ++k) map.node(k)[0] = probe(map.direction(k));
    return map;
}

TEST(DirectionMap, NodesCoverSixFacesIncludingTheirEdges)
{
    const DirectionMap<1> map(5);
    EXPECT_EQ(map.nodeCount(), 6 * 5 * 5);
    // Node 0 is the corner (+1, -1, -1) of the +x face; the last node a corner of the -z face.
    EXPECT_EQ(map.direction(0), glm::vec3(1.0f, -1.0f, -1.0f));
    EXPECT_EQ(map.direction(map.nodeCount() - 1), glm::vec3(1.0f, 1.0f, -1.0f));
}

TEST(DirectionMap, ReadsNodeValuesExactlyAndInterpolatesSmoothly)
{
    const DirectionMap<1> map = tabulated(33);
    for (int k = 0; k < map.nodeCount(); k += 7) {
        // At a node the bilinear weights are 0 and 1: only float rounding of the weights.
        EXPECT_NEAR(map(map.direction(k))[0], map.node(k)[0], 1e-5) << k;
    }
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        // Directions spread over the sphere (a golden-angle spiral).
        const float z = 1.0f - 2.0f * (i + 0.5f) / 20000.0f, phi = 2.39996323f * float(i);
        const float s = std::sqrt(1.0f - z * z);
        const glm::vec3 d(s * std::cos(phi), s * std::sin(phi), z);
        worst = std::max(worst, double(std::fabs(map(d)[0] - probe(d))));
    }
    // Bilinear error ~ h^2/8 * |f''| with node spacing h = 2/32 in face coordinates and
    // |f''| of a few: ~3e-3. 0.01 catches a swapped axis or face (errors of order 1).
    EXPECT_LT(worst, 0.01);
}

TEST(DirectionMap, IsContinuousAcrossFaceSeamsAndCorners)
{
    const DirectionMap<1> map = tabulated(9);
    const float e = 1e-4f;
    // Either side of an edge between the +x and +y faces, and around the (+,+,+) corner.
    const glm::vec3 edge(1.0f, 1.0f, 0.3f), corner(1.0f, 1.0f, 1.0f);
    // A step of 1e-4 moves a smooth function by ~1e-4 * slope (~10 across a coarse cell).
    EXPECT_NEAR(map(edge + glm::vec3(e, -e, 0))[0], map(edge + glm::vec3(-e, e, 0))[0], 2e-3);
    EXPECT_NEAR(map(corner + glm::vec3(e, 0, -e))[0], map(corner + glm::vec3(-e, e, 0))[0], 2e-3);
    EXPECT_NEAR(map(corner + glm::vec3(0, -e, e))[0], map(corner)[0], 2e-3);
    // Scale does not matter, only direction.
    EXPECT_EQ(map(glm::vec3(0.2f, -0.5f, 0.1f))[0], map(glm::vec3(2.0f, -5.0f, 1.0f))[0]);
    // The zero vector is read, not divided by zero.
    EXPECT_TRUE(std::isfinite(map(glm::vec3(0.0f))[0]));
}

}  // namespace
}  // namespace nebula
