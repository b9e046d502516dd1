// The CPU mirror of the reflection/emission caster against answers known independently: a thin
// homogeneous sphere around a star (single_scattering_sphere.h, itself checked here against a
// closed form), pure emission and absorption, the star transmittance field in a homogeneous
// medium, compositing order and the checks on its inputs.
#include "physics/reflection_integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/phase.h"
#include "physics/ray_box.h"
#include "physics/single_scattering_sphere.h"
#include "physics/star_transmittance.h"

using namespace nebula;

namespace {

// A Monte-Carlo-free table of pure single scattering, P(tau, theta_j) = tau p_HG(theta_j) at the
// column centres: linear tau axis from 0, so the GL_LINEAR lookup of P is exactly linear in tau
// and Q = P / tau is p_HG in every row. Rendering with it isolates the integrator's own
// discretisation from the table's noise and from the in-cell physics of a real table.
ScatteringTable singleScatteringTable(double g, double albedo, int thetaBins)
{
    ScatteringTable t;
    t.params.g = g;
    t.params.albedo = albedo;
    t.params.tauBins = 2;
    t.params.thetaBins = thetaBins;
    t.params.tauMin = 0.0;
    // Far above any tau_cell here: the band table's last row is clamped for B (1000 * 1.32 >
    // tau_max), which shifts Q_B at tau_cell = 0.02 by 2e-5 * 0.24 relative only.
    t.params.tauMax = 1000.0;
    t.params.tauSpacing = TauSpacing::Linear;
    t.tau = {0.0, 1000.0};
    t.P.resize(2 * size_t(thetaBins));
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < thetaBins; ++j)
            t.P[size_t(i) * thetaBins + j] =
                float(t.tau[i] * henyeyGreenstein(std::cos((j + 0.5) * kPi / thetaBins), g));
    return t;
}

// The cube spans [-1, 1]^3 pc: world = 2 (tex - 0.5).
glm::dmat4 cubeTransform(double sizePc)
{
    return glm::translate(glm::scale(glm::dmat4(1.0), glm::dvec3(sizePc)), glm::dvec3(-0.5));
}

PinholeCamera obliqueCamera(int size, double fovDegrees)
{
    PinholeCamera c;
    c.eye = {1.5, -2.0, 5.5};
    c.forward = glm::normalize(-c.eye);
    const glm::dvec3 z(0.0, 1.0, 0.0);
    c.up = glm::normalize(z - glm::dot(z, c.forward) * c.forward);
    c.fovYDegrees = fovDegrees;
    c.width = size;
    c.height = size;
    return c;
}

// A thin homogeneous sphere (tau_opt,B = 0.44 along its radius) with the star at its centre,
// as the caster would see it: exact density step (the sample function), transmittance on a
// 32^3 grid of the exact T = exp(-sigma_opt min(r, R)), cell = 1/32.
struct ThinSphere {
    static constexpr int kGrid = 32;
    HomogeneousSphereScene scene;
    ScatteringTable table;
    BandScatteringTable band;
    ReflectionVolume volume;

    ThinSphere() : table(singleScatteringTable(0.6, 0.6, 360))
    {
        scene.radius = 0.4;
        scene.density = 1.0;
        scene.sizePc = 2.0;
        scene.luminosityRgb = {0.8, 1.0, 1.3};
        scene.optics.densityScale = 0.5;
        scene.optics.albedo = 0.6;
        scene.optics.g = glm::dvec3(0.6);
        scene.optics.haStrength = 0.0;
        scene.rMinPc = 0.5 / kGrid * scene.sizePc;  // the integrator's r_min for this grid
        band = makeBandScatteringTable(table, relativeExtinctionRgb(scene.optics.R_V));

        const double radius = scene.radius;
        volume.sample = [radius](const glm::dvec3& uvw) {
            ReflectionSample s;
            s.density = glm::length(uvw - glm::dvec3(0.5)) < radius ? 1.0 : 0.0;
            return s;
        };
        volume.worldFromTexture = cubeTransform(scene.sizePc);
        volume.sizePc = scene.sizePc;
        volume.cell = 1.0 / kGrid;
        volume.optics = scene.optics;
        volume.stars = {IlluminatingStar{glm::dvec3(0.5), scene.luminosityRgb}};
        StarTransmittanceField field;
        field.nx = field.ny = field.nz = kGrid;
        field.opticalDepthV.resize(size_t(kGrid) * kGrid * kGrid);
        field.relativeExtinction = relativeExtinctionRgb();
        const double sigmaOptV = scene.optics.densityScale / scene.optics.albedo;
        for (int z = 0; z < kGrid; ++z)
            for (int y = 0; y < kGrid; ++y)
                for (int x = 0; x < kGrid; ++x) {
                    const glm::dvec3 c = (glm::dvec3(x, y, z) + 0.5) / double(kGrid);
                    const double r = std::min(glm::length(c - glm::dvec3(0.5)), radius);
                    field.opticalDepthV[(size_t(z) * kGrid + y) * kGrid + x] = float(sigmaOptV * r);
                }
        volume.transmittance = {field};
    }

    ReflectionTables tables() const { return {&table, &band}; }
    glm::dvec3 textureOf(const glm::dvec3& world) const
    {
        return world / scene.sizePc + glm::dvec3(0.5);
    }
};

struct ProfileError {
    double worstOverBound = 0.0;  // max over pixels of |error| / bound (b >= 2 voxels)
    double worstRelative = 0.0;   // max |error| / exact there
    double rmsRelative = 0.0;     // RMS of |error| / exact there
    double worstNearStar = 0.0;   // max |error| / exact, rays within 2 voxels of the star
    int pixels = 0, nearStar = 0;
};

// The integrator's image against the exact single scattering, pixel by pixel. The bound for a
// ray at impact parameter b >= 2 voxels from the star:
//   - midpoint rule at the sphere's surface: the segment that contains an entry or exit point
//     is counted whole or not at all, off by at most h/2 times the integrand there (h = 1 /
//     stepsPerUnit); the integrand between is analytic, its midpoint error is O(h^2) and, for
//     the 1/r^2 peak of width b >= 2 h, O(exp(-2 pi b / h)) <= 4e-6: negligible;
//   - trilinear T: T = exp(-sigma r) between voxel centres (spacing D = 1/32) is off by at most
//     D^2/8 |Laplacian-like second derivatives| ~ D^2/8 (2 sigma_opt / r + 3 sigma_opt^2) of
//     T, <= 5e-3 at r = 2 voxels for B (sigma_opt = 1.1), less farther out;
//   - the table's linear interpolation of p_HG between 360 column centres: <= (pi/360)^2 / 8
//     |p''/p| <= 1e-4; the clamped last band-table row: 5e-6.
// Rays nearer the star see T's cone tip exp(-sigma r) at r -> 0, which trilinear filtering
// cannot represent (its nearest centres lie sqrt(3)/64 from the star: 3 % of T for B); they are
// reported and held to 5 %.
ProfileError compareProfile(const ThinSphere& s, int stepsPerUnit, int size)
{
    IntegratorOptions options;
    options.stepsPerUnit = stepsPerUnit;
    const PinholeCamera camera = obliqueCamera(size, 22.0);
    const HdrImage image = renderReflectionReference({s.volume}, s.tables(), camera, options);

    const double h = 1.0 / stepsPerUnit, voxel = 1.0 / ThinSphere::kGrid, R = s.scene.radius;
    const glm::dvec3 relExt = relativeExtinctionRgb();
    const glm::dvec3 sigmaSct = s.scene.optics.densityScale * relExt;
    const glm::dvec3 sigmaOpt = sigmaSct / s.scene.optics.albedo;
    const glm::dvec3 o = s.textureOf(camera.eye);
    ProfileError e;
    double sumSq = 0.0;
    for (int row = 0; row < size; ++row) {
        for (int x = 0; x < size; ++x) {
            const glm::dvec3 d =
                pixelRayDirection(camera, x + 0.5, size - 1 - row + 0.5);  // uniform scale
            const glm::dvec3 toCentre = glm::dvec3(0.5) - o;
            const double sC = glm::dot(toCentre, d);
            const double b = std::sqrt(std::max(0.0, glm::dot(toCentre, toCentre) - sC * sC));
            if (b >= R) continue;
            const glm::dvec3 exact = singleScatteringSphereRadiance(s.scene, o, d);
            const glm::dvec3 got = image.pixel(x, row);
            const double half = std::sqrt(R * R - b * b), cosEdge = half / R;
            for (int c = 0; c < 3; ++c) {
                const double rel = std::fabs(got[c] - exact[c]) / exact[c];
                if (b < 2.0 * voxel) {
                    e.worstNearStar = std::max(e.worstNearStar, rel);
                    if (c == 0) ++e.nearStar;
                    continue;
                }
                // Integrand at the entry (forward scattering, no view-side dust yet) and exit.
                const double atEdge = sigmaSct[c] * s.scene.luminosityRgb[c] /
                                      (4.0 * kPi * std::pow(R * s.scene.sizePc, 2)) *
                                      std::exp(-sigmaOpt[c] * R);
                const double edges =
                    0.5 * h * atEdge *
                    (henyeyGreenstein(cosEdge, 0.6) +
                     henyeyGreenstein(-cosEdge, 0.6) * std::exp(-sigmaOpt[c] * 2.0 * half));
                const double interior =
                    (voxel * voxel / 8.0 *
                         (2.0 * sigmaOpt[c] / b + 3.0 * sigmaOpt[c] * sigmaOpt[c]) +
                     1e-4) *
                    exact[c];
                const double bound = edges + interior;
                e.worstOverBound = std::max(e.worstOverBound, std::fabs(got[c] - exact[c]) / bound);
                e.worstRelative = std::max(e.worstRelative, rel);
                sumSq += rel * rel;
                ++e.pixels;
            }
        }
    }
    e.rmsRelative = std::sqrt(sumSq / std::max(e.pixels, 1));
    return e;
}

}  // namespace

TEST(SingleScatteringSphereTest, MatchesTheClosedFormOfTheOpticallyThinIsotropicLimit)
{
    // g = 0 and sigma -> 0: I = sigma_sct / (4 pi) Phi / (4 pi) integral ds / r^2 over the
    // chord, = sigma_sct Phi / (16 pi^2 b) (atan((s1 - s_c) / b) - atan((s0 - s_c) / b)).
    HomogeneousSphereScene scene;
    scene.radius = 0.45;
    scene.sizePc = 3.0;
    scene.luminosityRgb = {1.0, 2.0, 3.0};
    scene.optics.g = glm::dvec3(0.0);
    scene.optics.densityScale = 1e-10;  // extinction e^-1e-10: 1e-10 relative
    const glm::dvec3 o(0.2, -1.0, 0.45), d = glm::normalize(glm::dvec3(0.1, 1.0, 0.05));
    const glm::dvec3 got = singleScatteringSphereRadiance(scene, o, d);
    const double sC = glm::dot(glm::dvec3(0.5) - o, d);
    const double b = glm::length(glm::dvec3(0.5) - o - sC * d);
    const double half = std::sqrt(scene.radius * scene.radius - b * b);
    const double chordTerm = 2.0 * std::atan(half / b) / b / (scene.sizePc * scene.sizePc);
    const glm::dvec3 relExt = relativeExtinctionRgb();
    for (int c = 0; c < 3; ++c) {
        const double want = scene.optics.densityScale * relExt[c] * scene.luminosityRgb[c] /
                            (16.0 * kPi * kPi) * chordTerm;
        // 1e-9: the O(sigma r) = 1e-10 extinction left in the integrand plus quadrature.
        EXPECT_NEAR(got[c], want, 1e-9 * want) << "band " << c;
    }
}

TEST(SingleScatteringSphereTest, AgreesWithAFineMidpointSumAndHandlesTheClamp)
{
    // Independent check of the quadrature (and of the clamp branch for a ray through the
    // star): 2^22 midpoint samples of the same integrand; their O(h^2) error is ~1e-9 here.
    HomogeneousSphereScene scene;
    scene.optics.densityScale = 3.0;  // thick: tau_opt,B along the radius 2.6
    scene.optics.g = {0.3, 0.6, 0.8};
    scene.rMinPc = 0.01;
    const glm::dvec3 relExt = relativeExtinctionRgb();
    for (double offset : {0.0, 0.004, 0.2}) {  // through the star, inside r_min, well outside
        const glm::dvec3 o(0.5 + offset, 0.5, -0.3), d(0.0, 0.0, 1.0);
        const glm::dvec3 got = singleScatteringSphereRadiance(scene, o, d);
        const double half = std::sqrt(scene.radius * scene.radius - offset * offset);
        const double s0 = 0.8 - half, s1 = 0.8 + half;
        const int n = 1 << 22;
        const double h = (s1 - s0) / n;
        glm::dvec3 want(0.0);
        for (int i = 0; i < n; ++i) {
            const double s = s0 + (i + 0.5) * h;
            const double u = s - 0.8, r = std::sqrt(u * u + offset * offset);
            const double rPc = std::max(r * scene.sizePc, scene.rMinPc);
            const double cosTheta = r > 0.0 ? -u / r : 0.0;
            for (int c = 0; c < 3; ++c) {
                const double sigma = scene.optics.densityScale * relExt[c];
                want[c] += h * sigma * henyeyGreenstein(cosTheta, scene.optics.g[c]) *
                           scene.luminosityRgb[c] / (4.0 * kPi * rPc * rPc) *
                           std::exp(-sigma / scene.optics.albedo * (r + s - s0));
            }
        }
        for (int c = 0; c < 3; ++c) {
            // The midpoint sum's error: h = 2e-7 against kinks (clamp, p_HG's jump at b = 0)
            // each costing <= h/2 of the integrand: 1e-6 relative covers them.
            EXPECT_NEAR(got[c], want[c], 1e-6 * want[c]) << "offset " << offset << " band " << c;
        }
    }
}

TEST(ReflectionIntegratorTest, ThinSphereProfileMatchesExactSingleScattering)
{
    const ThinSphere s;
    const auto t0 = std::chrono::steady_clock::now();
    const ProfileError e = compareProfile(s, 256, 32);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[ReflectionIntegratorTest] thin sphere, 256 steps: " << e.pixels
              << " pixel-bands, worst error / bound " << e.worstOverBound << ", worst relative "
              << e.worstRelative << ", RMS relative " << e.rmsRelative << "; " << e.nearStar
              << " rays within 2 voxels of the star: worst " << e.worstNearStar << " (" << seconds
              << " s)\n";
    ASSERT_GT(e.pixels, 300);
    // The bound (compareProfile) is an upper estimate of every error source; 1 means the
    // integrator is off by more than its discretisation can explain.
    EXPECT_LT(e.worstOverBound, 1.0);
    EXPECT_LT(e.worstNearStar, 0.05);
}

TEST(ReflectionIntegratorTest, MoreStepsConverge)
{
    const ThinSphere s;
    // The surface term of the error falls as h; the trilinear-T floor (~1e-3) stays.
    const ProfileError e32 = compareProfile(s, 32, 24);
    const ProfileError e64 = compareProfile(s, 64, 24);
    const ProfileError e128 = compareProfile(s, 128, 24);
    std::cout << "[ReflectionIntegratorTest] RMS relative error at 32 / 64 / 128 steps: "
              << e32.rmsRelative << " / " << e64.rmsRelative << " / " << e128.rmsRelative << "\n";
    EXPECT_LT(e64.rmsRelative,
              0.75 * e32.rmsRelative);  // h halves: ~0.5 when the surface dominates
    EXPECT_LT(e128.rmsRelative, 0.75 * e64.rmsRelative);
    EXPECT_LT(e128.worstOverBound, 1.0);
}

TEST(ReflectionIntegratorTest, StarTransmittanceIsExactInAHomogeneousMedium)
{
    const int n = 24;
    std::vector<float> rho(size_t(n) * n * n, 0.8f);
    const DensityGridView grid{n, n, n, rho.data()};
    const double sigmaSctScale = 1.5, albedo = 0.6;
    const glm::dvec3 relExt = relativeExtinctionRgb();
    double worst = 0.0;
    // Inside the cube (off the voxel lattice, and on a voxel corner), and outside it facing
    // one face from afar, the geometry illumination_test.cpp holds exact. (Outside stars
    // nearer the cube or off its edges are not: at 24^3 the sweep's tau is off by up to 0.02
    // sigma_opt cube edges for a star at (1.3, 0.4, -0.2); that belongs to illumination.h.)
    for (const glm::dvec3 star :
         {glm::dvec3(0.37, 0.52, 0.61), glm::dvec3(0.5), glm::dvec3(1.6, 0.4, 0.7)}) {
        const StarTransmittanceField f =
            computeStarTransmittance(grid, star, sigmaSctScale, albedo, relExt);
        ASSERT_EQ(f.opticalDepthV.size(), rho.size());
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::dvec3 c = (glm::dvec3(x, y, z) + 0.5) / double(n);
                    // Dust only inside the cube: the part of star -> c inside it.
                    const RaySpan span =
                        intersectRayBox(star, c - star, glm::dvec3(0.0), glm::dvec3(1.0));
                    const double inside =
                        span.hit ? (1.0 - span.tEnter) * glm::length(c - star) : 0.0;
                    const glm::dvec3 got = f.at(x, y, z);
                    for (int b = 0; b < 3; ++b) {
                        const double want =
                            std::exp(-0.8 * sigmaSctScale / albedo * relExt[b] * inside);
                        worst = std::max(worst, std::fabs(got[b] - want));
                    }
                }
    }
    std::cout << "[ReflectionIntegratorTest] homogeneous star transmittance: worst |dT| " << worst
              << "\n";
    // T is stored in float (6e-8 relative) after tau went through a float sweep: 1e-6 is
    // rounding; a wrong path length or band factor would show at 1e-2.
    EXPECT_LT(worst, 1e-6);
    // And the integrator's trilinear read of it returns the stored values at voxel centres.
    const StarTransmittanceField f =
        computeStarTransmittance(grid, glm::dvec3(0.37, 0.52, 0.61), sigmaSctScale, albedo, relExt);
    const glm::dvec3 atCentre =
        sampleStarTransmittance(f, (glm::dvec3(3, 17, 9) + 0.5) / double(n));
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(atCentre[b], f.at(3, 17, 9)[b], 1e-12);
}

TEST(ReflectionIntegratorTest, EmissionAndAbsorptionWithoutStarsAreExact)
{
    // Constant medium, no stars: each segment is exact (compositing.h), so the ray is
    // j / sigma (1 - e^(-sigma L)) to rounding, times 2^exposure per band.
    const ScatteringTable table = singleScatteringTable(0.6, 0.6, 8);
    const BandScatteringTable band = makeBandScatteringTable(table, relativeExtinctionRgb());
    for (double density : {0.0, 0.7}) {
        ReflectionVolume v;
        v.sample = [density](const glm::dvec3&) { return ReflectionSample{density, 0.7, 0.3}; };
        v.worldFromTexture = cubeTransform(2.0);
        v.optics.densityScale = 1.2;
        v.optics.haStrength = 2.0;
        v.optics.o3Strength = 0.5;
        v.optics.bandExposure = {1.0, 0.0, -1.0};
        const glm::dvec3 origin(0.3, -3.0, 0.2), dir = glm::normalize(glm::dvec3(0.05, 1.0, -0.1));
        IntegratorOptions options;
        options.stepsPerUnit = 37;  // not a divisor of the chord: the last segment is cut
        const RayResult r = integrateReflectionRay(v, {&table, &band}, origin, dir, 0.5, options);

        const glm::dvec3 o = origin / 2.0 + 0.5, d = dir;  // texture space (uniform scale)
        const RaySpan span = intersectRayBox(o, d, glm::dvec3(0.0), glm::dvec3(1.0));
        ASSERT_TRUE(span.hit);
        const double L = span.tExit - span.tEnter;
        const glm::dvec3 j = 2.0 * 0.7 * v.optics.haColor + 0.5 * 0.3 * v.optics.o3Color;
        const glm::dvec3 sigma = 1.2 * density * relativeExtinctionRgb() / 0.6;
        for (int b = 0; b < 3; ++b) {
            const double path = sigma[b] > 0.0 ? -std::expm1(-sigma[b] * L) / sigma[b] : L;
            const double want = std::exp2(v.optics.bandExposure[b]) * j[b] * path;
            EXPECT_NEAR(r.radiance[b], want, 1e-12 * want)
                << "density " << density << " band " << b;
            EXPECT_NEAR(r.transmittance[b], std::exp(-sigma[b] * L), 1e-12);
        }
    }
}

TEST(ReflectionIntegratorTest, VolumesCompositeBackToFrontWhateverTheirOrder)
{
    const ScatteringTable table = singleScatteringTable(0.6, 0.6, 8);
    const BandScatteringTable band = makeBandScatteringTable(table, relativeExtinctionRgb());
    auto slab = [&](double z, double density, double eHa) {
        ReflectionVolume v;
        v.sample = [=](const glm::dvec3&) { return ReflectionSample{density, eHa, 0.0}; };
        v.worldFromTexture = glm::translate(glm::dmat4(1.0), glm::dvec3(-0.5, -0.5, z));
        v.optics.densityScale = 1.0;
        return v;
    };
    const ReflectionVolume nearV = slab(-2.0, 0.8, 0.5), farV = slab(-4.0, 0.2, 1.0);
    PinholeCamera camera;
    camera.width = camera.height = 4;
    camera.fovYDegrees = 5.0;
    IntegratorOptions options;
    options.stepsPerUnit = 16;
    const HdrImage a = renderReflectionReference({nearV, farV}, {&table, &band}, camera, options);
    const HdrImage b = renderReflectionReference({farV, nearV}, {&table, &band}, camera, options);
    EXPECT_EQ(a.rgba, b.rgba);
    const glm::dvec3 dir = pixelRayDirection(camera, 1.5, 1.5);
    const RayResult n =
        integrateReflectionRay(nearV, {&table, &band}, camera.eye, dir, 0.5, options);
    const RayResult f =
        integrateReflectionRay(farV, {&table, &band}, camera.eye, dir, 0.5, options);
    const glm::dvec3 want = n.radiance + n.transmittance * f.radiance;  // "over"
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(a.pixel(1, 2)[c], want[c], 1e-6 * want[c]);  // float image
}

TEST(ReflectionIntegratorTest, RejectsInputsTheCasterWouldMisrender)
{
    const ScatteringTable table = singleScatteringTable(0.6, 0.6, 8);
    const BandScatteringTable band = makeBandScatteringTable(table, relativeExtinctionRgb(3.1));
    const BandScatteringTable otherRv = makeBandScatteringTable(table, relativeExtinctionRgb(5.0));
    ReflectionVolume v;
    v.sample = [](const glm::dvec3&) { return ReflectionSample{}; };
    const glm::dvec3 o(0.5, 0.5, 3.0), d(0.0, 0.0, -1.0);
    const IntegratorOptions options;
    EXPECT_NO_THROW(integrateReflectionRay(v, {&table, &band}, o, d, 0.5, options));
    EXPECT_THROW(integrateReflectionRay(v, {&table, &otherRv}, o, d, 0.5, options),
                 std::invalid_argument);
    EXPECT_THROW(integrateReflectionRay(v, {nullptr, &band}, o, d, 0.5, options),
                 std::invalid_argument);
    v.stars.resize(1);  // no transmittance field for it
    EXPECT_THROW(integrateReflectionRay(v, {&table, &band}, o, d, 0.5, options),
                 std::invalid_argument);
    v.stars.resize(kMaxIlluminatingStars + 1);
    v.transmittance.resize(kMaxIlluminatingStars + 1);
    EXPECT_THROW(integrateReflectionRay(v, {&table, &band}, o, d, 0.5, options),
                 std::invalid_argument);
    v.stars.clear();
    v.transmittance.clear();
    v.optics.albedo = 0.9;  // the table was made for 0.6
    EXPECT_THROW(integrateReflectionRay(v, {&table, &band}, o, d, 0.5, options),
                 std::invalid_argument);
}

TEST(ReflectionIntegratorTest, RealTableThinSphereKeepsTheCellsExtinctionOutOfQ)
{
    // With a Monte-Carlo table, P(tau_cell) is what a cell of depth tau_cell scatters after the
    // beam and the scattered light have crossed part of that cell. The caster attenuates the
    // view ray and the star's light through the same dust itself, so Q divides P by the
    // first-order escape S_1 (reflection_optics.h "The in-cell attenuation"): the thin-sphere
    // image must then match exact single scattering up to the cell's own multiple-scattering
    // gain (second order, ~a tau_cell / 2 ~ 1 %) and MC noise, where P / tau would be low by
    // ~0.8 tau_opt,cell (2-3 %, measured before the fix).
    ThinSphere s;
    ScatteringTableParams p;
    p.g = 0.6;
    p.albedo = 0.6;
    // Linear rows 0, 0.01 .. 0.1 around tau_cell (0.012 .. 0.021 for R .. B): P is nearly linear
    // in tau there, so the band rows, which interpolate P (not P / tau) between table rows,
    // are unbiased. (With coarse log rows they are not: 8 rows over 1e-3 .. 1 put R and B 7-8 %
    // high here.)
    p.tauBins = 11;
    p.tauSpacing = TauSpacing::Linear;
    p.tauMin = 0.0;
    p.tauMax = 0.1;
    p.thetaBins = 90;
    p.photonsPerTau = uint64_t(1) << 16;
    p.threads = 1;
    s.table = buildScatteringTable(p);
    s.band = makeBandScatteringTable(s.table, relativeExtinctionRgb());
    IntegratorOptions options;
    options.stepsPerUnit = 256;
    const PinholeCamera camera = obliqueCamera(24, 22.0);
    const HdrImage image = renderReflectionReference({s.volume}, s.tables(), camera, options);
    const glm::dvec3 o = s.textureOf(camera.eye);
    glm::dvec3 sumRatio(0.0);
    int n = 0;
    for (int row = 0; row < camera.height; ++row)
        for (int x = 0; x < camera.width; ++x) {
            const glm::dvec3 d = pixelRayDirection(camera, x + 0.5, camera.height - 1 - row + 0.5);
            const glm::dvec3 toCentre = glm::dvec3(0.5) - o;
            const double sC = glm::dot(toCentre, d);
            const double b = std::sqrt(std::max(0.0, glm::dot(toCentre, toCentre) - sC * sC));
            if (b < 2.0 / ThinSphere::kGrid || b > 0.9 * s.scene.radius) continue;
            sumRatio += image.pixel(x, row) / singleScatteringSphereRadiance(s.scene, o, d);
            ++n;
        }
    const glm::dvec3 ratio = sumRatio / double(n);
    const glm::dvec3 tauOptCell = s.scene.optics.densityScale * relativeExtinctionRgb() *
                                  s.volume.cell / s.scene.optics.albedo;
    std::cout << "[ReflectionIntegratorTest] real table, cell 1/32: mean image / exact (R, V, B) = "
              << ratio.r << ", " << ratio.g << ", " << ratio.b
              << "; tau_opt,cell = " << tauOptCell.r << ", " << tauOptCell.g << ", " << tauOptCell.b
              << " (" << n << " pixels)\n";
    for (int c = 0; c < 3; ++c) {
        // Above 1 by at most tau_opt,cell / 2 (the in-cell gain is a fraction of a tau_cell,
        // measured +0.4 .. +0.9 %) and no lower than 1 - 0.5 % (the table's MC noise, 2^16
        // photons per row averaged over ~170 pixels): the old deficit of ~0.8 tau_opt,cell
        // (-1.6 .. -2.8 %) fails the lower bound.
        EXPECT_GT(ratio[c], 1.0 - 0.005) << "band " << c;
        EXPECT_LT(ratio[c], 1.0 + 0.5 * tauOptCell[c]) << "band " << c;
    }
}
