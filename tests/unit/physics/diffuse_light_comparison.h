#pragma once
// The multiple-scattering solve (physics/diffuse_light.h) against the path tracer on one cloud
// and star, shared by the physics tests (analytic clouds) and the data tests (the generator's
// clouds). Header-only: each unit-test executable links its own library alone.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <iostream>
#include <vector>

#include "physics/diffuse_light.h"
#include "physics/extinction.h"
#include "physics/path_tracer.h"

namespace nebula::test {

inline constexpr double kPi = 3.14159265358979323846;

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
        const double wt =
            (c & 1 ? w.x : 1 - w.x) * (c & 2 ? w.y : 1 - w.y) * (c & 4 ? w.z : 1 - w.z);
        r += T(wt) * at(x, y, z);
    }
    return r;
}

struct Cloud {
    int n = 64;
    std::vector<float> rho;
    DensityGridView view() const { return {n, n, n, rho.data()}; }
};

struct Comparison {
    double discTruth = 0.0, discSolve = 0.0;  // all orders / first order, whole disc
    double rimTruth = 0.0, rimSolve = 0.0;    // the same in the ring b in [0.85, 0.95] R
    double minMultiple = 0.0;                 // smallest multiple-scattering pixel of the solve
};

// Renders the cloud orthographically-ish (a far camera along -y) three ways: the path tracer
// with all orders, with the first order only, and the first order plus the solve's
// in-scattering integrated along the same rays; V band.
inline Comparison compare(const Cloud& cloud, const ReflectionEmissionOptics& optics,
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
    const DiffuseLightField field = solveDiffuseLight(medium);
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
            const double b =
                std::sqrt(std::max(0.0, glm::dot(toC, toC) - along * along)) / discRadius;
            // The solve's orders >= 2 toward the eye along this ray, V band.
            const double t0 = (0.0 - camera.eye.y) / d.y, t1 = (1.0 - camera.eye.y) / d.y;
            double T = 1.0, ms = 0.0;
            for (double s = t0 + 0.5 * ds; s < t1; s += ds) {
                const glm::dvec3 p = camera.eye + s * d;
                if (glm::any(glm::lessThan(p, glm::dvec3(0.0))) ||
                    glm::any(glm::greaterThan(p, glm::dvec3(1.0))))
                    continue;
                const double rho = trilinear(cloud.rho, n, p);
                const glm::dvec3 sigmaS = optics.densityScale * rho * ext;
                const glm::dvec3 j = diffuseInScattering(
                    sigmaS, sampleDiffuseLobes(lobes, field.n, p), optics.g, -d);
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

}  // namespace nebula::test
