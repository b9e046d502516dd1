// The perspective warp (data/PerspectiveWarp.h) by brute force: a ray from the viewer through
// each pixel of the cube's mid-plane, integrated in fine steps through the warped volume,
// must see what the orthographic column of that pixel sees through the original volume, both
// the dust's optical column and an emission seen through that dust (the order along the ray
// kept). The same rays through the unwarped volume must not: that is the error the warp removes,
// and it shows the check can fail.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <iostream>
#include <stdexcept>

#include "data/PerspectiveWarp.h"
#include "physics/constants.h"

namespace nebula {
namespace {

constexpr int kN = 128;

// Smooth blobs, cos^2 bumps of radius 0.2 edges (25 voxels: the ray's trilinear interpolation
// is good to 2e-3 of the peak), one near the viewer and one far from it, both off the axis
// where perspective moves them most, and both clear of the cube's sides (a perspective ray of
// an edge pixel leaves the cube before its far face, so no warp can show it what the
// orthographic column there holds: PerspectiveWarp.h).
GridF blobs(double nearX, double nearY, double farX, double farY)
{
    GridF g(kN, kN, kN);
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) {
                const glm::dvec3 p((i + 0.5) / kN, (j + 0.5) / kN, (k + 0.5) / kN);
                const auto blob = [&](const glm::dvec3& c) {
                    const double r = glm::length(p - c);
                    return r < 0.2 ? std::pow(std::cos(0.5 * kPi * r / 0.2), 2.0) : 0.0;
                };
                g.at(i, j, k) = float(blob({nearX, nearY, 0.85}) + 0.7 * blob({farX, farY, 0.18}));
            }
    return g;
}

// The renderer's sampling: trilinear, clamp to edge inside the cube, nothing outside it.
double sample(const GridF& g, const glm::dvec3& p)
{
    if (glm::any(glm::lessThan(p, glm::dvec3(0.0))) ||
        glm::any(glm::greaterThan(p, glm::dvec3(1.0))))
        return 0.0;
    return sampleTrilinear(g, p.x, p.y, p.z);
}

struct RaySums {
    double column = 0.0;    // int rho ds
    double radiance = 0.0;  // int e exp(-tau) ds, tau = int rho ds from the viewer's side
};

// From the viewer's side (w = 1) to the far face in `steps` equal steps in w. Perspective: the
// ray from the viewer at (1/2, 1/2, 1/2 + d) through the mid-plane point (u, v, 1/2);
// d = 0: the orthographic column through (u, v).
RaySums integrate(const GridF& rho, const GridF& e, double u, double v, double d, int steps = 1024)
{
    RaySums sums;
    const double dw = 1.0 / steps;
    for (int s = 0; s < steps; ++s) {
        const double w = 1.0 - (s + 0.5) * dw;
        const double scale = d > 0.0 ? (d - (w - 0.5)) / d : 1.0;
        const glm::dvec3 p(0.5 + (u - 0.5) * scale, 0.5 + (v - 0.5) * scale, w);
        // ds = dw / cos(theta) along a perspective ray.
        const double ds =
            d > 0.0
                ? dw * std::sqrt(1.0 + ((u - 0.5) * (u - 0.5) + (v - 0.5) * (v - 0.5)) / (d * d))
                : dw;
        const double r = sample(rho, p) * ds;
        sums.radiance += sample(e, p) * ds * std::exp(-(sums.column + 0.5 * r));
        sums.column += r;
    }
    return sums;
}

struct Errors {
    double column = 0.0, radiance = 0.0;  // max |perspective - orthographic| / max orthographic
};

// Every other pixel of a kN^2 image (its centre on the mid-plane): the perspective view of
// `seenRho` / `seenE` from d against the orthographic view of `rho` / `e`.
Errors compare(const GridF& rho, const GridF& e, const GridF& seenRho, const GridF& seenE, double d)
{
    double maxColumn = 0.0, maxRadiance = 0.0, dColumn = 0.0, dRadiance = 0.0;
    for (int j = 0; j < kN; j += 2)
        for (int i = 0; i < kN; i += 2) {
            const double u = (i + 0.5) / kN, v = (j + 0.5) / kN;
            const RaySums ortho = integrate(rho, e, u, v, 0.0);
            const RaySums persp = integrate(seenRho, seenE, u, v, d);
            maxColumn = std::max(maxColumn, ortho.column);
            maxRadiance = std::max(maxRadiance, ortho.radiance);
            dColumn = std::max(dColumn, std::fabs(persp.column - ortho.column));
            dRadiance = std::max(dRadiance, std::fabs(persp.radiance - ortho.radiance));
        }
    return {dColumn / maxColumn, dRadiance / maxRadiance};
}

TEST(PerspectiveWarp, PerspectiveRaysThroughTheWarpedVolumeSeeTheOrthographicColumns)
{
    // Dust near the viewer, emission behind it: the radiance depends on the order along the ray.
    const GridF rho = blobs(0.7, 0.3, 0.3, 0.65);
    GridF e = blobs(0.65, 0.35, 0.25, 0.7);
    for (float& x : e.values()) x *= 2.0f;
    for (const double d : {3.0, 19.1}) {  // 19.1: NGC 7000, a 41.6 pc cube at 795 pc
        const Errors warped = compare(rho, e, perspectiveWarp(rho, d), perspectiveWarp(e, d), d);
        const Errors unwarped = compare(rho, e, rho, e, d);
        std::cout << "[PerspectiveWarp] D = " << d << " edges: max error of the column "
                  << warped.column << ", of the radiance " << warped.radiance
                  << " (without the warp " << unwarped.column << ", " << unwarped.radiance << ")\n";
        // What is left (measured: 3.7e-3 / 3.9e-3 of the peak at D = 3, 2.3e-3 / 2.6e-3 at
        // D = 19.1, column / radiance): the path length 1/cos(theta) - 1 (3.5e-3 to 4.4e-3 at
        // the blobs' pixels at D = 3, 1.1e-4 at D = 19.1), and the ray's trilinear
        // interpolation, up to h^2/8 |f''| an axis at the bumps' peaks (1.9e-3 for h = 1/128),
        // where it reads between voxel centres and the orthographic column does not (the
        // warp's own Lanczos interpolation adds little to it: with a trilinear warp it was
        // 4.1e-3 at D = 18.9). Without the warp the blobs are seen off by up to 0.033 edges
        // (D = 3) and 0.005 (D = 19.1): errors of 0.38 / 0.30 and 0.058 / 0.046.
        const double bound = d < 10.0 ? 0.01 : 0.004;
        EXPECT_LT(warped.column, bound);
        EXPECT_LT(warped.radiance, bound);
        EXPECT_GT(unwarped.column, 3.0 * bound);
        EXPECT_GT(unwarped.radiance, 3.0 * bound);
    }
}

TEST(PerspectiveWarp, FarAwayIsTheIdentityAndOutsideTheCubeIsEmpty)
{
    const GridF rho = blobs(0.7, 0.3, 0.3, 0.65);
    const GridF same = perspectiveWarp(rho, 1e7);
    double worst = 0.0;
    for (size_t k = 0; k < rho.voxelCount(); ++k)
        worst = std::max(worst, double(std::fabs(same.values()[k] - rho.values()[k])));
    EXPECT_LT(worst, 1e-5);

    // A full cube: on the near side the warp reads beyond the cube's side, where there is
    // nothing, so the corner voxel of the nearest slice is empty; the far side reads inside.
    const GridF full(kN, kN, kN, 1.0f);
    const GridF warped = perspectiveWarp(full, 2.0);
    EXPECT_EQ(warped.at(kN - 1, kN - 1, kN - 1), 0.0f);
    EXPECT_EQ(warped.at(0, 0, kN - 1), 0.0f);
    EXPECT_EQ(warped.at(kN / 2, kN / 2, kN - 1), 1.0f);
    EXPECT_EQ(warped.at(kN - 1, kN - 1, 0), 1.0f);
}

TEST(PerspectiveWarp, RefusesAViewerInsideTheCube)
{
    const GridF g(4, 4, 4, 1.0f);
    EXPECT_THROW(perspectiveWarp(g, 0.5), std::invalid_argument);
    EXPECT_THROW(perspectiveWarp(g, -3.0), std::invalid_argument);
    EXPECT_THROW(perspectiveWarp(g, std::nan("")), std::invalid_argument);
    EXPECT_NO_THROW(perspectiveWarp(g, 0.6));
}

TEST(PerspectiveWarp, WarpsEveryChannelAndDropsStoredStarLight)
{
    VolumeLevel level;
    level.density = GridF(8, 8, 8, 1.0f);
    level.emission = GridF(8, 8, 8, 2.0f);
    level.oiii = GridF(8, 8, 8, 3.0f);
    level.starColumns.push_back({glm::dvec3(0.5), "sweep", GridF(8, 8, 8, 1.0f)});
    const VolumeLevel warped = perspectiveWarp(level, 2.0);
    EXPECT_EQ(warped.emission.at(4, 4, 7), 2.0f);
    EXPECT_EQ(warped.oiii.at(4, 4, 7), 3.0f);
    EXPECT_EQ(warped.oiii.at(7, 7, 7), 0.0f);
    EXPECT_TRUE(warped.starColumns.empty());
    level.oiii = GridF();
    EXPECT_FALSE(perspectiveWarp(level, 2.0).hasOiii());
}

}  // namespace
}  // namespace nebula
