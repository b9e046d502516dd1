// Pixel <-> direction maps of the fisheye dome master and the equirectangular panorama
// (scene/Projection.h), checked against GeographicLib's AzimuthalEquidistant on a unit sphere
// (a = 1, f = 0: its x, y are then radians on the sphere, so the dome's radius law is its
// distance law) and against the facts a dome master must satisfy (issue 17).

#include <gtest/gtest.h>

#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "scene/Projection.h"

namespace nebula {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

ImmersiveProjection fisheye(double fovDeg, double tiltDeg)
{
    ImmersiveProjection p;
    p.kind = ProjectionKind::Fisheye;
    p.fisheyeFovDeg = fovDeg;
    p.tiltDeg = tiltDeg;
    return p;
}

ImmersiveProjection equirect()
{
    ImmersiveProjection p;
    p.kind = ProjectionKind::Equirectangular;
    return p;
}

// The dome's frame written out from Projection.h's definition (not from its code): zenith =
// cos t forward + sin t up; the image's up at the centre is up turned the same way; right.
struct Frame {
    glm::dvec3 zenith, up, right;
};
Frame frameOf(double tiltDeg)
{
    const double t = tiltDeg * kDeg;
    return {{0.0, std::sin(t), -std::cos(t)}, {0.0, std::cos(t), std::sin(t)}, {1.0, 0.0, 0.0}};
}

// GeographicLib's image point of eye direction d: the dome's zenith as (lat 0, lon 0), north the
// image's up, east its right; distance from the centre (radians) scaled to the circle's radius.
glm::dvec2 geographicPixel(const ImmersiveProjection& p, const glm::dvec3& d, int w, int h)
{
    const Frame f = frameOf(p.tiltDeg);
    const double lat = std::asin(glm::dot(d, f.up)) / kDeg;
    const double lon = std::atan2(glm::dot(d, f.right), glm::dot(d, f.zenith)) / kDeg;
    const GeographicLib::Geodesic sphere(1.0, 0.0);
    const GeographicLib::AzimuthalEquidistant projection(sphere);
    double x = 0.0, y = 0.0, azimuth = 0.0, scale = 0.0;
    projection.Forward(0.0, 0.0, lat, lon, x, y, azimuth, scale);
    const double radius = 0.5 * std::min(w, h);
    const double perRadian = radius / (0.5 * p.fisheyeFovDeg * kDeg);
    return {0.5 * w + x * perRadian, 0.5 * h - y * perRadian};
}

// Error bounds: both sides are double-precision closed forms (atan2/asin here, GeographicLib's
// spherical geodesic series at f = 0 there); 1e-7 px is ~1e6 times their rounding at 2048 px
// and ~1e6 times smaller than anything a wrong sign, axis or scale would give.
constexpr double kMaxPixelError = 1e-7;

TEST(Projection, FisheyeRoundTripAndGeographicLibAgree)
{
    for (const double fov : {180.0, 200.0, 230.0})
        for (const double tilt : {0.0, 17.0, 30.0, 90.0})
            for (const auto& size : {std::pair{128, 128}, std::pair{256, 200}}) {
                const int w = size.first, h = size.second;
                const ImmersiveProjection p = fisheye(fov, tilt);
                double worstRoundTrip = 0.0, worstGeographic = 0.0;
                int inside = 0;
                for (int j = 0; j < h; j += 3)
                    for (int i = 0; i < w; i += 3) {
                        const glm::dvec2 pixel(i + 0.5, j + 0.5);
                        const std::optional<glm::dvec3> d = eyeDirectionOfPixel(p, pixel, w, h);
                        const double r = glm::length(pixel - glm::dvec2(0.5 * w, 0.5 * h));
                        ASSERT_EQ(bool(d), r <= 0.5 * std::min(w, h)) << i << "," << j;
                        if (!d) continue;
                        ++inside;
                        EXPECT_NEAR(glm::length(*d), 1.0, 1e-12);
                        const std::optional<glm::dvec2> back = pixelOfEyeDirection(p, *d, w, h);
                        ASSERT_TRUE(back);
                        worstRoundTrip = std::max(worstRoundTrip, glm::length(*back - pixel));
                        worstGeographic = std::max(
                            worstGeographic, glm::length(geographicPixel(p, *d, w, h) - pixel));
                    }
                EXPECT_GT(inside, 100);
                EXPECT_LT(worstRoundTrip, kMaxPixelError) << fov << " " << tilt;
                EXPECT_LT(worstGeographic, kMaxPixelError) << fov << " " << tilt;
            }
}

TEST(Projection, FisheyeZenithCentreElevationsHorizonAndTilt)
{
    const int n = 2048;
    for (const double fov : {180.0, 210.0})
        for (const double tilt : {0.0, 27.0}) {
            const ImmersiveProjection p = fisheye(fov, tilt);
            const Frame f = frameOf(tilt);
            const double radius = 0.5 * n, halfFov = 0.5 * fov;
            // The zenith lands on the centre pixel's centre.
            const glm::dvec2 centre = *pixelOfEyeDirection(p, f.zenith, n, n);
            EXPECT_NEAR(centre.x, 1024.0, 1e-9);
            EXPECT_NEAR(centre.y, 1024.0, 1e-9);
            // A star at elevation e above the dome's horizon, toward the front (down in the
            // image), the back, left and right: at (90 - e) / (fov / 2) of the radius.
            for (const double e : {0.0, 10.0, 45.0, 80.0, -10.0}) {
                const double z = (90.0 - e) * kDeg;
                const double expected = (90.0 - e) / halfFov * radius;
                const glm::dvec3 toward[] = {-f.up, f.up, f.right, -f.right};
                const glm::dvec2 unit[] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
                for (int k = 0; k < 4; ++k) {
                    const glm::dvec3 d = std::cos(z) * f.zenith + std::sin(z) * toward[k];
                    const std::optional<glm::dvec2> px = pixelOfEyeDirection(p, d, n, n);
                    if (90.0 - e > halfFov) {
                        EXPECT_FALSE(px);
                        continue;
                    }
                    ASSERT_TRUE(px);
                    const glm::dvec2 want = glm::dvec2(1024.0) + expected * unit[k];
                    EXPECT_LT(glm::length(*px - want), 1e-6) << fov << " " << tilt << " " << e;
                }
            }
            // The camera's forward lies `tilt` below the centre (toward the front), so the horizon
            // of an untilted 180-degree dome is the circle.
            const glm::dvec2 forward = *pixelOfEyeDirection(p, {0.0, 0.0, -1.0}, n, n);
            EXPECT_NEAR(forward.x, 1024.0, 1e-9);
            EXPECT_NEAR(forward.y, 1024.0 + tilt / halfFov * radius, 1e-6);
        }
    // 90 degrees tilt, 180 fov: the forward on the front horizon, the bottom of the circle.
    const glm::dvec2 front = *pixelOfEyeDirection(fisheye(180.0, 90.0), {0.0, 0.0, -1.0}, n, n);
    EXPECT_NEAR(front.y, 2048.0, 1e-6);
}

TEST(Projection, EquirectangularLongitudeLatitudeAndRoundTrip)
{
    const int w = 256, h = 128;
    const ImmersiveProjection p = equirect();
    auto at = [&](double lonDeg, double latDeg) {
        const double lon = lonDeg * kDeg, lat = latDeg * kDeg;
        return *pixelOfEyeDirection(
            p, {std::cos(lat) * std::sin(lon), std::sin(lat), -std::cos(lat) * std::cos(lon)}, w,
            h);
    };
    EXPECT_LT(glm::length(at(0, 0) - glm::dvec2(128, 64)), 1e-9);   // forward: the centre
    EXPECT_LT(glm::length(at(90, 0) - glm::dvec2(192, 64)), 1e-9);  // right: 3/4 across
    EXPECT_LT(glm::length(at(-45, 30) - glm::dvec2(96, 64 - 64.0 / 3)), 1e-9);
    EXPECT_NEAR(pixelOfEyeDirection(p, {0.0, 1.0, 0.0}, w, h)->y, 0.0, 1e-9);  // up: top row
    EXPECT_NEAR(pixelOfEyeDirection(p, {0.0, -1.0, 0.0}, w, h)->y, 128.0, 1e-9);
    double worst = 0.0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const glm::dvec2 pixel(i + 0.5, j + 0.5);
            const glm::dvec3 d = *eyeDirectionOfPixel(p, pixel, w, h);
            worst = std::max(worst, glm::length(*pixelOfEyeDirection(p, d, w, h) - pixel));
        }
    EXPECT_LT(worst, 1e-8);
    // The seam: the columns at the left and right edges look at the same directions.
    for (int j = 0; j < h; ++j) {
        const glm::dvec3 left = *eyeDirectionOfPixel(p, {0.0, j + 0.5}, w, h);
        const glm::dvec3 right = *eyeDirectionOfPixel(p, {double(w), j + 0.5}, w, h);
        EXPECT_LT(glm::length(left - right), 1e-12);
    }
}

// The pixels' solid angles add up to the sphere's part the image shows: the weights a flux
// test sums radiance with are right. Midpoint rule over pixels: error O(1/n^2) inside, plus
// the fisheye's ragged circle edge, ~1 / n of the rim ring: 0.5 % at 512 px.
TEST(Projection, PixelSolidAnglesSumToTheFieldOfView)
{
    for (const double fov : {180.0, 230.0}) {
        const int n = 512;
        const ImmersiveProjection p = fisheye(fov, 10.0);
        double sum = 0.0;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) sum += pixelSolidAngle(p, {i + 0.5, j + 0.5}, n, n);
        const double expected = 2.0 * kPi * (1.0 - std::cos(0.5 * fov * kDeg));
        EXPECT_NEAR(sum / expected, 1.0, 5e-3) << fov;
    }
    const int w = 512, h = 256;
    double sum = 0.0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) sum += pixelSolidAngle(equirect(), {i + 0.5, j + 0.5}, w, h);
    EXPECT_NEAR(sum / (4.0 * kPi), 1.0, 1e-4);
}

}  // namespace
}  // namespace nebula

namespace nebula {
namespace {

// The scissor a ray caster is drawn under: every pixel whose ray meets the sphere lies inside
// it. Rays of pixel centres are tested against the sphere directly, over the whole image.
TEST(Projection, WindowBoundsHoldEveryPixelOfTheSphere)
{
    const int w = 96, h = 96;
    ImmersiveProjection fish;
    fish.kind = ProjectionKind::Fisheye;
    fish.fisheyeFovDeg = 210.0;
    fish.tiltDeg = 25.0;
    ImmersiveProjection eq;
    eq.kind = ProjectionKind::Equirectangular;
    const glm::dvec3 centres[] = {{0.0, 0.0, -10.0}, {7.0, 2.0, -3.0}, {0.0, 9.0, 1.0},
                                  {-3.0, -2.0, 8.0}, {0.0, 0.5, 10.0}, {9.0, -1.0, 0.5}};
    int total = 0;  // pixels checked, so that the test is not vacuous
    for (const ImmersiveProjection& p : {fish, eq})
        for (const glm::dvec3& c : centres)
            for (const double radius : {0.5, 3.0, 8.0}) {
                const std::optional<WindowRect> r = windowBoundsOfSphere(p, c, radius, w, h);
                int hits = 0;  // pixels that see the sphere
                for (int j = 0; j < h; ++j)
                    for (int i = 0; i < w; ++i) {
                        const std::optional<glm::dvec3> d =
                            eyeDirectionOfPixel(p, {i + 0.5, j + 0.5}, w, h);
                        if (!d) continue;
                        // The ray meets the sphere: its closest approach is within the radius.
                        const double along = glm::dot(c, *d);
                        if (along < 0.0 || glm::length(c - along * *d) > radius) continue;
                        ++hits;
                        ASSERT_TRUE(r) << "a pixel sees the sphere but no bounds were given";
                        const double wx = i + 0.5, wy = h - (j + 0.5);  // window: y up
                        EXPECT_TRUE(wx >= r->x0 && wx <= r->x1 && wy >= r->y0 && wy <= r->y1)
                            << int(p.kind) << " centre " << c.x << "," << c.y << "," << c.z << " r "
                            << radius << " pixel " << i << "," << j;
                    }
                total += hits;
            }
    EXPECT_GT(total, 1000);
}

}  // namespace
}  // namespace nebula
