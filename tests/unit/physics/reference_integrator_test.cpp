// The CPU reference integrator against analytic answers: camera rays, homogeneous and linear
// media, transforms, compositing of several volumes and early ray termination.
#include "physics/reference_integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include "physics/compositing.h"

using namespace nebula;

namespace {

PinholeCamera obliqueCamera(int width, int height)
{
    PinholeCamera c;
    c.eye = {1.0, -2.0, 3.0};
    c.forward = glm::normalize(glm::dvec3(1.0, 2.0, -3.0));
    // Any vector orthogonal to forward: project z out and normalise.
    const glm::dvec3 z(0.0, 0.0, 1.0);
    c.up = glm::normalize(z - glm::dot(z, c.forward) * c.forward);
    c.fovYDegrees = 35.0;
    c.width = width;
    c.height = height;
    return c;
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b)
{
    // atan2 of |a x b| and a.b stays accurate for small and large angles, unlike acos.
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

ReferenceVolume constantVolume(double density, double emission, const glm::dmat4& m)
{
    ReferenceVolume v;
    v.sample = [=](const glm::dvec3&) { return VoxelSample{density, emission}; };
    v.worldFromTexture = m;
    v.optics.densityScale = 2.0;
    v.optics.extinctionRatio = {1.3, 1.0, 0.75};  // distinct bands catch a band mix-up
    return v;
}

// Eq. 2.1 for constant j and sigma over a texture-space path of the given length.
RayResult analytic(const ReferenceVolume& v, const VoxelSample& s, double length)
{
    const glm::dvec3 sigma = extinction(v.optics, s);
    const glm::dvec3 j = source(v.optics, s);
    RayResult r;
    for (int b = 0; b < 3; ++b) {
        r.transmittance[b] = std::exp(-sigma[b] * length);
        r.radiance[b] = j[b] / sigma[b] * (1.0 - r.transmittance[b]);
    }
    return r;
}

void expectNear(const RayResult& got, const RayResult& want, double tol, const char* what)
{
    for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR(got.radiance[b], want.radiance[b], tol) << what << " band " << b;
        EXPECT_NEAR(got.transmittance[b], want.transmittance[b], tol) << what << " band " << b;
    }
}

}  // namespace

TEST(PixelRayDirection, CentreIsForwardForOddSizes)
{
    // Odd sizes have a pixel whose centre is the image centre: ndc (0,0) exactly, so the ray
    // is forward up to the final normalisation (1 ulp).
    for (auto [w, h] : {std::pair{255, 127}, std::pair{9, 7}, std::pair{1, 1}}) {
        const PinholeCamera c = obliqueCamera(w, h);
        const glm::dvec3 d = pixelRayDirection(c, (w - 1) / 2 + 0.5, (h - 1) / 2 + 0.5);
        EXPECT_NEAR(glm::length(d - c.forward), 0.0, 1e-15) << w << "x" << h;
    }
}

TEST(PixelRayDirection, CornerIsHalfDiagonalFov)
{
    // The image corner (not a pixel centre) lies at tan(half fov) * (aspect, 1) in the image
    // plane at distance 1: angle atan(tanHalf * sqrt(aspect^2 + 1)). atan2 is good to ~1e-16.
    const PinholeCamera c = obliqueCamera(320, 200);
    const double tanHalf = std::tan(glm::radians(c.fovYDegrees) / 2);
    const double expected = std::atan(tanHalf * std::sqrt(1.6 * 1.6 + 1.0));
    for (auto [x, y] : {std::pair{0.0, 0.0}, std::pair{320.0, 200.0}, std::pair{0.0, 200.0}}) {
        const glm::dvec3 d = pixelRayDirection(c, x, y);
        EXPECT_NEAR(glm::length(d), 1.0, 1e-15);
        EXPECT_NEAR(angleBetween(d, c.forward), expected, 1e-14) << x << "," << y;
    }
}

TEST(PixelRayDirection, AspectAndOrientation)
{
    const PinholeCamera c = obliqueCamera(320, 200);
    const double tanHalf = std::tan(glm::radians(c.fovYDegrees) / 2);
    const glm::dvec3 right = glm::normalize(glm::cross(c.forward, c.up));
    // Middle of the right edge: horizontal half-angle atan(aspect * tanHalf), towards +right.
    const glm::dvec3 r = pixelRayDirection(c, 320.0, 100.0);
    EXPECT_NEAR(angleBetween(r, c.forward), std::atan(1.6 * tanHalf), 1e-14);
    EXPECT_GT(glm::dot(r, right), 0.0);
    EXPECT_NEAR(glm::dot(r, c.up), 0.0, 1e-15);
    // Middle of the top edge: vertical half-fov, towards +up (GL y grows upwards).
    const glm::dvec3 t = pixelRayDirection(c, 160.0, 200.0);
    EXPECT_NEAR(angleBetween(t, c.forward), glm::radians(c.fovYDegrees) / 2, 1e-14);
    EXPECT_GT(glm::dot(t, c.up), 0.0);
    EXPECT_NEAR(glm::dot(t, right), 0.0, 1e-15);
}

TEST(IntegrateRay, HomogeneousCubeMatchesAnalyticForAnyStepsAndJitter)
{
    // Each segment is integrated exactly (compositing.h), so a constant medium gives the
    // analytic answer whatever the step count or jitter; only rounding over <= 1000 segments
    // remains, far below 1e-9.
    const ReferenceVolume v = constantVolume(1.0, 0.5, glm::dmat4(1.0));
    const RayResult want = analytic(v, {1.0, 0.5}, 1.0);
    for (int axis = 0; axis < 3; ++axis) {
        for (double sense : {1.0, -1.0}) {
            glm::dvec3 o(0.3, 0.6, 0.45);
            o[axis] = sense > 0 ? -2.0 : 3.0;
            glm::dvec3 d(0.0);
            d[axis] = sense;
            for (int steps : {1, 3, 7, 128, 1000}) {
                for (double u : {0.0, 0.37, 0.5, 0.999}) {
                    IntegratorOptions opt;
                    opt.stepsPerUnit = steps;
                    expectNear(integrateRay(v, o, d, u, opt), want, 1e-9, "axis ray");
                }
            }
        }
    }
}

TEST(IntegrateRay, CameraInsideIntegratesToExit)
{
    // From inside, the path is eye -> exit: 0.7 along +z from z = 0.3, sqrt(3)/2 along the
    // diagonal from the centre. Exact per segment, so again rounding only.
    const ReferenceVolume v = constantVolume(1.0, 0.5, glm::dmat4(1.0));
    const IntegratorOptions opt;
    expectNear(integrateRay(v, {0.5, 0.5, 0.3}, {0.0, 0.0, 1.0}, 0.5, opt),
               analytic(v, {1.0, 0.5}, 0.7), 1e-9, "inside, +z");
    expectNear(integrateRay(v, glm::dvec3(0.5), glm::normalize(glm::dvec3(1.0)), 0.2, opt),
               analytic(v, {1.0, 0.5}, std::sqrt(3.0) / 2), 1e-9, "inside, diagonal");
}

TEST(IntegrateRay, MissLeavesRayUntouched)
{
    const ReferenceVolume v = constantVolume(1.0, 0.5, glm::dmat4(1.0));
    const RayResult r = integrateRay(v, {2.0, 0.5, -1.0}, {0.0, 0.0, 1.0}, 0.5, {});
    EXPECT_EQ(r.radiance, glm::dvec3(0.0));
    EXPECT_EQ(r.transmittance, glm::dvec3(1.0));
    const RayResult away = integrateRay(v, {0.5, 0.5, -1.0}, {0.0, 0.0, -1.0}, 0.5, {});
    EXPECT_EQ(away.transmittance, glm::dvec3(1.0));
}

namespace {

VoxelSample smoothField(const glm::dvec3& p)
{
    return {0.5 + p.x * p.y + 0.3 * std::sin(5.0 * p.z), p.z * p.z};
}

}  // namespace

TEST(IntegrateRay, TransformedVolumeMatchesAxisAligned)
{
    // Rotation, anisotropic scale and a large translation (pc-sized offsets) change only the
    // world-space path, never texture-space lengths or sample points. The inverse matrix
    // moves sample points by ~1e-14, so a smooth field agrees to ~1e-12; 1e-10 leaves margin.
    const glm::dmat4 m =
        glm::translate(glm::dmat4(1.0), glm::dvec3(400.0, -120.0, 35.0)) *
        glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1.0, 2.0, 3.0))) *
        glm::scale(glm::dmat4(1.0), glm::dvec3(3.0, 0.5, 2.0));
    ReferenceVolume aligned;
    aligned.sample = smoothField;
    ReferenceVolume moved = aligned;
    moved.worldFromTexture = m;

    const glm::dvec3 o(-0.2, 0.4, 0.1);
    const glm::dvec3 d = glm::normalize(glm::dvec3(1.0, 0.3, 0.2));
    const glm::dvec3 worldOrigin = glm::dvec3(m * glm::dvec4(o, 1.0));
    const glm::dvec3 worldDir = glm::normalize(glm::dvec3(m * glm::dvec4(d, 0.0)));
    IntegratorOptions opt;
    opt.stepsPerUnit = 64;
    for (double u : {0.5, 0.13}) {
        const RayResult a = integrateRay(aligned, o, d, u, opt);
        const RayResult b = integrateRay(moved, worldOrigin, worldDir, u, opt);
        expectNear(b, a, 1e-10, "transformed");
        EXPECT_LT(a.transmittance.r, 0.9);  // the ray really crossed the medium
    }
}

TEST(IntegrateRay, LengthsAreInTextureUnits)
{
    // A cube stretched to 10 pc along x still has optical depth densityScale across an edge.
    const glm::dmat4 m = glm::scale(glm::dmat4(1.0), glm::dvec3(10.0, 1.0, 1.0));
    const ReferenceVolume v = constantVolume(1.0, 0.5, m);
    expectNear(integrateRay(v, {-5.0, 0.5, 0.5}, {1.0, 0.0, 0.0}, 0.5, {}),
               analytic(v, {1.0, 0.5}, 1.0), 1e-9, "stretched");
}

TEST(IntegrateRay, LinearRampTransmittanceExactAtMidpoint)
{
    // sigma linear in z: the optical depth is the midpoint sum, which is exact for linear
    // integrands (u = 0.5), so T = exp(-densityScale * ratio / 2) to rounding for any steps.
    ReferenceVolume v;
    v.sample = [](const glm::dvec3& p) { return VoxelSample{p.z, 0.0}; };
    v.optics.extinctionRatio = {1.3, 1.0, 0.75};
    for (int steps : {1, 5, 64}) {
        IntegratorOptions opt;
        opt.stepsPerUnit = steps;
        const RayResult r = integrateRay(v, {0.5, 0.5, -1.0}, {0.0, 0.0, 1.0}, 0.5, opt);
        for (int b = 0; b < 3; ++b) {
            const double expected =
                std::exp(-v.optics.densityScale * v.optics.extinctionRatio[b] / 2);
            EXPECT_NEAR(r.transmittance[b], expected, 1e-13) << steps;
        }
    }
    // With u = 0 the left-point sum underestimates tau by densityScale * ratio * D / 2: the
    // test can tell the two sample positions apart.
    IntegratorOptions opt;
    opt.stepsPerUnit = 8;
    const RayResult left = integrateRay(v, {0.5, 0.5, -1.0}, {0.0, 0.0, 1.0}, 0.0, opt);
    EXPECT_NEAR(left.transmittance.g, std::exp(-4.0 / 2 + 4.0 / 16), 1e-13);
}

TEST(IntegrateRay, SmoothFieldConvergesAtSecondOrder)
{
    // Midpoint sampling of a smooth field: the error falls as D^2, so halving D quarters it.
    // The ratio of successive errors against a 4096-step answer should be near 4; [3, 5]
    // allows the higher-order terms at these coarse steps.
    ReferenceVolume v;
    v.sample = smoothField;
    const glm::dvec3 o(0.2, 0.3, -1.0);
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, 0.3, 1.0));
    auto radianceAt = [&](int steps) {
        IntegratorOptions opt;
        opt.stepsPerUnit = steps;
        opt.earlyTermination = false;
        return integrateRay(v, o, d, 0.5, opt).radiance.r;
    };
    const double fine = radianceAt(4096);
    const double e16 = std::abs(radianceAt(16) - fine);
    const double e32 = std::abs(radianceAt(32) - fine);
    EXPECT_GT(e16 / e32, 3.0);
    EXPECT_LT(e16 / e32, 5.0);
}

TEST(IntegrateRay, EarlyTerminationErrorBounded)
{
    // Stopping at T < 1e-3 drops at most T_stop * j/sigma * (1 - e^-rest) of a total close to
    // j/sigma: under 1e-3 relative per band by construction (kEarlyTerminationTransmittance).
    ReferenceVolume v = constantVolume(1.0, 0.5, glm::dmat4(1.0));
    v.optics.densityScale = 60.0;
    v.optics.extinctionRatio = {1.0, 0.8, 1.2};
    IntegratorOptions full;
    full.stepsPerUnit = 512;
    full.earlyTermination = false;
    IntegratorOptions early = full;
    early.earlyTermination = true;
    const glm::dvec3 o(0.5, 0.5, -1.0);
    const glm::dvec3 d(0.0, 0.0, 1.0);
    const RayResult a = integrateRay(v, o, d, 0.5, full);
    const RayResult b = integrateRay(v, o, d, 0.5, early);
    bool engaged = false;
    for (int c = 0; c < 3; ++c) {
        EXPECT_LT(std::abs(a.radiance[c] - b.radiance[c]), 1e-3 * a.radiance[c]) << c;
        EXPECT_LT(b.transmittance[c], kEarlyTerminationTransmittance);
        engaged = engaged || b.transmittance[c] > 1e3 * a.transmittance[c];
    }
    EXPECT_TRUE(engaged) << "the ray should have stopped well before the far side";
}

namespace {

struct TwoVolumeScene {
    PinholeCamera camera;
    ReferenceVolume nearVolume;
    ReferenceVolume farVolume;
    IntegratorOptions options;
};

TwoVolumeScene twoVolumeScene()
{
    TwoVolumeScene s;
    s.camera.fovYDegrees = 40.0;
    s.camera.width = 9;
    s.camera.height = 7;
    // Both boxes sit above the view axis, so the image is not symmetric top to bottom and a
    // row flip shows.
    s.nearVolume.sample = smoothField;
    s.nearVolume.worldFromTexture = glm::translate(glm::dmat4(1.0), glm::dvec3(-0.6, -0.2, -4.0));
    s.nearVolume.optics.emissionColor = {0.2, 0.9, 0.3};
    s.farVolume.sample = [](const glm::dvec3& p) { return VoxelSample{1.0 - p.x, 0.5 + p.y}; };
    s.farVolume.worldFromTexture = glm::translate(glm::dmat4(1.0), glm::dvec3(-1.0, -0.5, -9.0)) *
                                   glm::scale(glm::dmat4(1.0), glm::dvec3(2.0));
    s.options.stepsPerUnit = 32;
    s.options.jitter = true;
    s.options.jitterSeed = 9;
    return s;
}

}  // namespace

TEST(RenderReference, TwoVolumesEqualManualCompositing)
{
    const TwoVolumeScene s = twoVolumeScene();
    const HdrImage image = renderReference({s.farVolume, s.nearVolume}, s.camera, s.options);
    ASSERT_EQ(image.width, 9);
    ASSERT_EQ(image.height, 7);
    ASSERT_EQ(image.rgba.size(), 9u * 7u * 4u);
    int both = 0;
    int none = 0;
    for (int row = 0; row < 7; ++row) {
        const int yGL = 6 - row;
        for (int x = 0; x < 9; ++x) {
            const glm::dvec3 d = pixelRayDirection(s.camera, x + 0.5, yGL + 0.5);
            const double u = pixelJitter(x, yGL, 9u);
            const RayResult n = integrateRay(s.nearVolume, s.camera.eye, d, u, s.options);
            const RayResult f = integrateRay(s.farVolume, s.camera.eye, d, u, s.options);
            const glm::dvec3 c = n.radiance + n.transmittance * f.radiance;  // near over far
            const glm::dvec3 t = n.transmittance * f.transmittance;
            const double alpha = 1.0 - (t.r + t.g + t.b) / 3.0;
            both += n.transmittance.r < 1.0 && f.transmittance.r < 1.0;
            none += n.transmittance.r == 1.0 && f.transmittance.r == 1.0;
            // The image stores floats: 2^-24 relative rounding, so 1e-6 relative is generous
            // yet far below any compositing mistake (the near box changes C by > 10%).
            const glm::dvec3 got = image.pixel(x, row);
            for (int b = 0; b < 3; ++b) {
                EXPECT_NEAR(got[b], c[b], 1e-6 * std::max(1.0, c[b])) << x << "," << row;
            }
            EXPECT_NEAR(image.rgba[4 * (row * 9 + x) + 3], alpha, 1e-6) << x << "," << row;
        }
    }
    // The comparison is only meaningful if some pixels see both boxes and some see neither.
    EXPECT_GT(both, 0);
    EXPECT_GT(none, 0);
}

TEST(RenderReference, OrderOfVolumesDoesNotMatter)
{
    // Sorting by distance, not list order, decides who is in front: identical floats.
    const TwoVolumeScene s = twoVolumeScene();
    const HdrImage a = renderReference({s.farVolume, s.nearVolume}, s.camera, s.options);
    const HdrImage b = renderReference({s.nearVolume, s.farVolume}, s.camera, s.options);
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST(RenderReference, TopRowFirst)
{
    // A box above the view axis covers the top of the image: row 0 sees it, the last row not.
    PinholeCamera camera;
    camera.fovYDegrees = 40.0;
    camera.width = 9;
    camera.height = 7;
    ReferenceVolume v =
        constantVolume(1.0, 0.5, glm::translate(glm::dmat4(1.0), glm::dvec3(-0.5, 0.5, -4.0)));
    const HdrImage image = renderReference({v}, camera, {});
    EXPECT_GT(image.pixel(4, 0).r, 0.0);
    EXPECT_GT(image.rgba[4 * 4 + 3], 0.0f);
    EXPECT_EQ(image.pixel(4, 6), glm::dvec3(0.0));
    EXPECT_EQ(image.rgba[4 * (6 * 9 + 4) + 3], 0.0f);  // black background, alpha 0
}

TEST(RenderReference, EmptySceneIsBlackAndTransparent)
{
    PinholeCamera camera;
    camera.width = 4;
    camera.height = 3;
    const HdrImage image = renderReference({}, camera, {});
    EXPECT_EQ(image.rgba, std::vector<float>(4 * 4 * 3, 0.0f));
}
