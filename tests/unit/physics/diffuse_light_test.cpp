// The discrete-ordinates solve of scattered light (diffuse_light.h) against the path tracer:
// a homogeneous sphere lit by a star at its centre and a heterogeneous cloud lit from the
// side, compared as the ratio of all orders to single scattering, over the whole disc and in a
// ring near the rim, where the multiply scattered light dominates.
#include "physics/diffuse_light.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>

#include "diffuse_light_comparison.h"
#include "physics/extinction.h"
#include "physics/path_tracer.h"
#include "physics/phase.h"

using namespace nebula;
using namespace nebula::test;

namespace {

// A sphere of radius r (cube edges) at the centre, density 1, its surface voxels by coverage.
Cloud sphereCloud(int n, double radius)
{
    Cloud c;
    c.n = n;
    c.rho.assign(size_t(n) * n * n, 0.0f);
    constexpr int kSub = 4;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                int inside = 0;
                for (int s = 0; s < kSub * kSub * kSub; ++s) {
                    const glm::dvec3 p((x + (s % kSub + 0.5) / kSub) / n,
                                       (y + (s / kSub % kSub + 0.5) / kSub) / n,
                                       (z + (s / (kSub * kSub) + 0.5) / kSub) / n);
                    inside += glm::length(p - glm::dvec3(0.5)) < radius;
                }
                c.rho[(size_t(z) * n + y) * n + x] = float(inside) / (kSub * kSub * kSub);
            }
    return c;
}

ReflectionEmissionOptics sphereOptics(double kappaR, double radius)
{
    ReflectionEmissionOptics o;
    o.albedo = 0.6;
    o.g = glm::dvec3(0.6);
    o.densityScale = kappaR / radius * o.albedo;  // sigma_t R = kappaR, sigma_s = a sigma_t
    return o;
}

// Clumps of several sizes and densities (a stand-in for the generator's turbulence, which lives
// above physics/): dense cores, thin bridges, voids.
Cloud clumpyCloud(int n)
{
    struct Clump {
        glm::dvec3 centre;
        double radius, density;
    };
    const Clump clumps[] = {{{0.50, 0.50, 0.50}, 0.20, 0.6}, {{0.35, 0.55, 0.60}, 0.08, 1.5},
                            {{0.62, 0.40, 0.45}, 0.10, 1.0}, {{0.55, 0.62, 0.35}, 0.06, 2.0},
                            {{0.40, 0.35, 0.42}, 0.12, 0.5}, {{0.70, 0.60, 0.62}, 0.07, 1.2}};
    Cloud c;
    c.n = n;
    c.rho.assign(size_t(n) * n * n, 0.0f);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / double(n);
                double rho = 0.0;
                for (const Clump& k : clumps) {
                    const glm::dvec3 d = p - k.centre;
                    rho += k.density * std::exp(-glm::dot(d, d) / (2.0 * k.radius * k.radius));
                }
                // Fade to 0 at the faces, as prep's edge fade does.
                const double edge = std::min({p.x, p.y, p.z, 1 - p.x, 1 - p.y, 1 - p.z});
                c.rho[(size_t(z) * n + y) * n + x] = float(rho * std::clamp(edge / 0.1, 0.0, 1.0));
            }
    return c;
}

TEST(DiffuseLight, UniformSphereAgainstThePathTracer)
{
    const double radius = 0.4;
    const Cloud cloud = sphereCloud(64, radius);
    IlluminatingStar star;
    star.positionTex = glm::dvec3(0.5);
    star.luminosityRgb = glm::dvec3(1.0);
    for (double kappaR : {1.0, 3.0}) {
        const Comparison c =
            compare(cloud, sphereOptics(kappaR, radius), star, 32, radius, 32, 256);
        EXPECT_NEAR(c.discSolve / c.discTruth, 1.0, 0.10) << "kappa R " << kappaR;
        EXPECT_NEAR(c.rimSolve / c.rimTruth, 1.0, 0.20) << "kappa R " << kappaR;
        EXPECT_GE(c.minMultiple, 0.0);
    }
}

// A heterogeneous cloud lit by a star inside it, off-centre, and by one outside it: the whole
// image (the disc of radius 0.5) and the ring near the cube's rim.
TEST(DiffuseLight, ClumpyCloudAgainstThePathTracer)
{
    const Cloud cloud = clumpyCloud(64);
    ReflectionEmissionOptics optics;
    optics.albedo = 0.6;
    optics.g = glm::dvec3(0.6);
    optics.densityScale = 4.0;
    for (const glm::dvec3 position : {glm::dvec3(0.45, 0.5, 0.55), glm::dvec3(1.3, 0.2, 0.6)}) {
        IlluminatingStar star;
        star.positionTex = position;
        star.luminosityRgb = glm::dvec3(1.0);
        const Comparison c = compare(cloud, optics, star, 32, 0.5, 32, 256);
        EXPECT_NEAR(c.discSolve / c.discTruth, 1.0, 0.10) << "star at " << position.x;
        EXPECT_GE(c.minMultiple, 0.0);
    }
}

// Directions are swept in fixed chunks summed in chunk order: the same bits on 1 or 3 threads.
TEST(DiffuseLight, TheFieldIsTheSameForAnyThreadCount)
{
    const Cloud cloud = clumpyCloud(32);
    ReflectionEmissionOptics optics;
    optics.densityScale = 6.0;
    IlluminatingStar star;
    star.positionTex = glm::dvec3(0.4, 0.55, 0.5);
    star.luminosityRgb = glm::dvec3(1.0, 2.0, 3.0);
    const StarTransmittanceField t =
        computeStarTransmittance(cloud.view(), star.positionTex, optics.densityScale, optics.albedo,
                                 relativeExtinctionRgb());
    const DiffuseLightMedium medium =
        makeDiffuseLightMedium(cloud.view(), {t}, {star}, optics, 2.0, 16);
    DiffuseLightOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const DiffuseLightField a = solveDiffuseLight(medium, one),
                            b = solveDiffuseLight(medium, three);
    EXPECT_EQ(a.orders, b.orders);
    EXPECT_TRUE(a.fluence == b.fluence && a.flux == b.flux &&
                a.momentDiagonal == b.momentDiagonal && a.momentOffDiagonal == b.momentOffDiagonal);
}

}  // namespace
