// The discrete-ordinates solve of scattered light (diffuse_light.h) against the path tracer:
// a homogeneous sphere lit by a star at its centre and a heterogeneous cloud lit from the
// side, compared as the ratio of all orders to single scattering, over the whole disc and in a
// ring near the rim, where the multiply scattered light dominates.
#include "physics/diffuse_light.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include <glm/geometric.hpp>

#include "physics/extinction.h"
#include "physics/path_tracer.h"
#include "physics/phase.h"

using namespace nebula;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Trilinear, clamp to edge, voxel centres at (i + 0.5) / n: as a GL_LINEAR texture.
template <class T>
T trilinear(const std::vector<T>& grid, int n, const glm::dvec3& uvw)
{
    const glm::dvec3 f = glm::clamp(uvw * double(n) - 0.5, glm::dvec3(0.0), glm::dvec3(n - 1));
    const glm::ivec3 i0 = glm::min(glm::ivec3(f), glm::ivec3(n - 1));
    const glm::ivec3 i1 = glm::min(i0 + 1, glm::ivec3(n - 1));
    const glm::dvec3 w = f - glm::dvec3(i0);
    auto at = [&](int x, int y, int z) { return grid[(size_t(z) * n + y) * n + x]; };
    T r{};
    for (int c = 0; c < 8; ++c) {
        const int x = c & 1 ? i1.x : i0.x, y = c & 2 ? i1.y : i0.y, z = c & 4 ? i1.z : i0.z;
        const double wt = (c & 1 ? w.x : 1 - w.x) * (c & 2 ? w.y : 1 - w.y) * (c & 4 ? w.z : 1 - w.z);
        r += T(wt) * at(x, y, z);
    }
    return r;
}

struct Cloud {
    int n = 64;
    std::vector<float> rho;
    DensityGridView view() const { return {n, n, n, rho.data()}; }
};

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

struct Comparison {
    double discTruth = 0.0, discSolve = 0.0;  // all orders / first order, whole disc
    double rimTruth = 0.0, rimSolve = 0.0;    // the same in the ring b in [0.85, 0.95] R
    double minMultiple = 0.0;                 // smallest multiple-scattering pixel of the solve
};

// Renders the cloud orthographically-ish (a far camera along -y) three ways: the path tracer
// with all orders, with the first order only, and the first order plus the solve's
// in-scattering integrated along the same rays; V band.
Comparison compare(const Cloud& cloud, const ReflectionEmissionOptics& optics,
                   const IlluminatingStar& star, int solveResolution, double discRadius,
                   int pixels, int samples)
{
    const double sizePc = 2.0;
    const glm::dvec3 ext = relativeExtinctionRgb(optics.R_V);
    StarTransmittanceField t = computeStarTransmittance(cloud.view(), star.positionTex,
                                                        optics.densityScale, optics.albedo, ext);
    const DiffuseLightMedium medium =
        makeDiffuseLightMedium(cloud.view(), {t}, {star}, optics, sizePc, solveResolution);
    const auto start = std::chrono::steady_clock::now();
    DiffuseLightOptions o;
    if (std::getenv("DL_DIRS")) o.directions = std::atoi(std::getenv("DL_DIRS"));
    if (std::getenv("DL_DIRS1")) o.firstOrderDirections = std::atoi(std::getenv("DL_DIRS1"));
    if (std::getenv("DL_MAXORD")) o.maxOrders = std::atoi(std::getenv("DL_MAXORD"));
    const DiffuseLightField field = solveDiffuseLight(medium, o);
    const std::vector<DiffuseLobe> lobes = diffuseLobes(field);
    std::cout << "[diffuse] " << solveResolution << "^3, " << field.orders << " orders, "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
              << " s\n";

    PathTracerVolume volume;
    volume.medium = gridMedium(cloud.view());
    volume.sizePc = sizePc;
    volume.optics = optics;
    volume.stars = {star};
    PinholeCamera camera;
    camera.eye = glm::dvec3(0.5, -40.0, 0.5);
    camera.forward = glm::dvec3(0.0, 1.0, 0.0);
    camera.up = glm::dvec3(0.0, 0.0, 1.0);
    camera.fovYDegrees = 2.0 * std::atan(0.5 / 40.5) * 180.0 / kPi;
    camera.width = camera.height = pixels;
    PathTracerOptions all;
    all.samplesPerPixel = samples;
    all.seed = 3;
    if (std::getenv("DL_MAXORD")) all.maxOrder = std::atoi(std::getenv("DL_MAXORD")) + 1;
    PathTracerOptions first = all;
    first.maxOrder = 1;
    const HdrImage truth = renderPathTraced(volume, camera, all);
    const HdrImage once = renderPathTraced(volume, camera, first);

    Comparison c;
    double multipleDisc = 0.0, multipleRim = 0.0, onceDisc = 0.0, onceRim = 0.0, truthDisc = 0.0,
           truthRim = 0.0;
    c.minMultiple = 1e300;
    const int n = cloud.n;
    const double ds = 0.25 / n;
    for (int row = 0; row < pixels; ++row)
        for (int x = 0; x < pixels; ++x) {
            const glm::dvec3 d = pixelRayDirection(camera, x + 0.5, pixels - 1 - row + 0.5);
            // Impact parameter about the cube centre.
            const glm::dvec3 toC = glm::dvec3(0.5) - camera.eye;
            const double along = glm::dot(toC, d);
            const double b = std::sqrt(std::max(0.0, glm::dot(toC, toC) - along * along)) / discRadius;
            // The solve's orders >= 2 toward the eye along this ray, V band.
            const double t0 = (0.0 - camera.eye.y) / d.y, t1 = (1.0 - camera.eye.y) / d.y;
            double T = 1.0, ms = 0.0;
            for (double s = t0 + 0.5 * ds; s < t1; s += ds) {
                const glm::dvec3 p = camera.eye + s * d;
                if (glm::any(glm::lessThan(p, glm::dvec3(0.0))) || glm::any(glm::greaterThan(p, glm::dvec3(1.0))))
                    continue;
                const double rho = trilinear(cloud.rho, n, p);
                const glm::dvec3 sigmaS = optics.densityScale * rho * ext;
                const glm::dvec3 j = diffuseInScattering(sigmaS, sampleDiffuseLobes(lobes, field.n, p), optics.g, -d);
                const double x1 = sigmaS.y / optics.albedo * ds;
                ms += T * j.y * ds * (x1 > 1e-9 ? (1.0 - std::exp(-x1)) / x1 : 1.0);
                T *= std::exp(-x1);
            }
            c.minMultiple = std::min(c.minMultiple, ms);
            const size_t i = (size_t(row) * pixels + x) * 4 + 1;
            if (b < 1.0) {
                multipleDisc += ms;
                onceDisc += once.rgba[i];
                truthDisc += truth.rgba[i];
            }
            if (b >= 0.85 && b < 0.95) {
                multipleRim += ms;
                onceRim += once.rgba[i];
                truthRim += truth.rgba[i];
            }
        }
    c.discTruth = truthDisc / onceDisc;
    c.discSolve = (onceDisc + multipleDisc) / onceDisc;
    c.rimTruth = truthRim / onceRim;
    c.rimSolve = (onceRim + multipleRim) / onceRim;
    std::cout << "[diffuse] all/first orders: disc truth " << c.discTruth << ", solve "
              << c.discSolve << "; rim truth " << c.rimTruth << ", solve " << c.rimSolve
              << "; min multiple " << c.minMultiple << "\n";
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
        const int res = std::getenv("DL_RES") ? std::atoi(std::getenv("DL_RES")) : 32;
        const Comparison c = compare(cloud, sphereOptics(kappaR, radius), star, res, radius, 32, 256);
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
        const int res = std::getenv("DL_RES") ? std::atoi(std::getenv("DL_RES")) : 32;
        const Comparison c = compare(cloud, optics, star, res, 0.5, 32, 256);
        EXPECT_NEAR(c.discSolve / c.discTruth, 1.0, 0.10) << "star at " << position.x;
        EXPECT_GE(c.minMultiple, 0.0);
    }
}

}  // namespace
