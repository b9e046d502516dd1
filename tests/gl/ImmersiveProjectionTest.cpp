// Fisheye dome masters and equirectangular panoramas (issue 17; scene/Projection.h) rendered
// through `nebula render` as a user would: a star's flux and PSF wherever it lands on the dome,
// its position by the azimuthal-equidistant law, and the panorama's seam.
//
// Flux is sum(radiance * pixel solid angle) (pixelSolidAngle, first order in the pixel size);
// the star pass divides its PSF by the solid angle of each pixel relative to the dome's centre,
// so a star near the zenith and one near the rim carry the same flux, and at the centre the
// image is the flat one's (whose sprite pixels sum to the flux).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <iostream>
#include <sstream>

#include "GlTestSupport.h"
#include "app/ImageWriter.h"
#include "scene/Projection.h"

namespace nebula::test {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

fs::path workFolder()
{
    static const fs::path folder = [] {
        // One folder a test process: ctest runs these tests side by side, each emptying its own.
        const fs::path f = outputPath(
            "immersive-projection-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(f);
        fs::create_directories(f);
        return f;
    }();
    return folder;
}

// Renders `toml` (written as <name>.toml) with extra arguments; returns frame 0's EXR.
HdrImage renderScene(const std::string& name, const std::string& toml, const std::string& arguments)
{
    const fs::path scene = workFolder() / (name + ".toml");
    std::ofstream(scene) << toml;
    const fs::path out = workFolder() / (name + "-out");
    const std::string log = (workFolder() / (name + ".log")).string();
    const std::string command = "'" NEBULA_EXECUTABLE "' render '" + scene.string() + "' --out '" +
                                out.string() + "' --format exr --quiet " + arguments + " >'" + log +
                                "' 2>&1";
    const int status = std::system(command.c_str());
    if (status != 0) {
        std::ifstream in(log);
        std::cout << in.rdbuf();
    }
    EXPECT_EQ(status, 0) << command;
    return readExr((out / (name + "_0000.exr")).string());
}

std::string vec(const glm::dvec3& v)
{
    std::ostringstream s;
    s.precision(17);
    s << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return s.str();
}

// The camera of these scenes: at the Sun, forward +y, up +z, so right is +x.
const glm::dvec3 kForward(0.0, 1.0, 0.0), kUp(0.0, 0.0, 1.0), kRight(1.0, 0.0, 0.0);
glm::dvec3 eyeOf(const glm::dvec3& world)
{
    return {glm::dot(world, kRight), glm::dot(world, kUp), -glm::dot(world, kForward)};
}

std::string starScene(const std::string& projection, int w, int h,
                      const std::vector<glm::dvec3>& stars, const glm::dvec3& lookAt = kForward,
                      double tiltDeg = 0.0)
{
    std::ostringstream s;
    s << "[render]\nwidth = " << w << "\nheight = " << h << "\njitter = false\n\n"
      << "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = " << vec(10.0 * lookAt)
      << "\nup = [0.0, 0.0, 1.0]\nfov_deg = 45.0\nprojection = \"" << projection << "\"\n";
    if (projection == "fisheye") s << "fisheye_fov_deg = 180.0\ntilt_deg = " << tiltDeg << "\n";
    for (size_t i = 0; i < stars.size(); ++i)
        s << "\n[[star]]\nname = \"s" << i << "\"\nposition = " << vec(stars[i])
          << "\nabs_mag = 1.0\nbv = 0.3\n";
    return s.str();
}

// Sums over the (2 half + 1)^2 pixels about `centre` (image coordinates, y down): flux (the
// luminance-like sum of R+G+B times the pixel's solid angle / `unitSolidAngle`), centroid and
// second moments of that weight.
struct Blob {
    double flux = 0.0;
    glm::dvec2 centroid{0.0};
    double xx = 0.0, yy = 0.0, xy = 0.0;
    double roundness() const  // minor / major axis of the moment ellipse
    {
        const double mean = 0.5 * (xx + yy);
        const double d = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
        return std::sqrt((mean - d) / (mean + d));
    }
};

Blob measure(const HdrImage& image, const ImmersiveProjection& p, glm::dvec2 centre, int half,
             double unitSolidAngle, bool wrap = false)
{
    Blob b;
    double sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
    const int ci = int(std::floor(centre.x)), cj = int(std::floor(centre.y));
    for (int j = cj - half; j <= cj + half; ++j)
        for (int i = ci - half; i <= ci + half; ++i) {
            int ii = i;
            if (wrap) ii = (i % image.width + image.width) % image.width;
            if (ii < 0 || ii >= image.width || j < 0 || j >= image.height) continue;
            const float* px = &image.rgba[(size_t(j) * image.width + ii) * 4];
            const double weight =
                (px[0] + px[1] + px[2]) *
                pixelSolidAngle(p, {ii + 0.5, j + 0.5}, image.width, image.height) / unitSolidAngle;
            const double x = i + 0.5, y = j + 0.5;
            b.flux += weight;
            sx += weight * x;
            sy += weight * y;
            sxx += weight * x * x;
            syy += weight * y * y;
            sxy += weight * x * y;
        }
    if (b.flux > 0.0) {
        b.centroid = {sx / b.flux, sy / b.flux};
        b.xx = sxx / b.flux - b.centroid.x * b.centroid.x;
        b.yy = syy / b.flux - b.centroid.y * b.centroid.y;
        b.xy = sxy / b.flux - b.centroid.x * b.centroid.y;
    }
    return b;
}

glm::dvec3 fisheyeStar(double thetaDeg, double azimuthDeg, double distance)
{
    // theta from the dome's zenith (the forward, tilt 0), azimuth from the image's right toward up.
    const double t = thetaDeg * kDeg, a = azimuthDeg * kDeg;
    return distance *
           (std::cos(t) * kForward + std::sin(t) * (std::cos(a) * kRight + std::sin(a) * kUp));
}

TEST(ImmersiveProjection, FisheyeStarFluxAndPsfSameAtZenithAndRim)
{
    const int n = 256;
    ImmersiveProjection p;
    p.kind = ProjectionKind::Fisheye;
    p.fisheyeFovDeg = 180.0;
    const double unit = pixelSolidAngle(p, {0.5 * n, 0.5 * n}, n, n);  // the centre pixel's
    const glm::dvec3 zenith = fisheyeStar(4.0, 30.0, 10.0), rim = fisheyeStar(84.0, 40.0, 10.0);
    const HdrImage dome =
        renderScene("fisheye-stars", starScene("fisheye", n, n, {zenith, rim}), "");
    // The same star near the centre of a flat view: its sprite's pixels sum to its flux.
    const HdrImage flat = renderScene("flat-star", starScene("perspective", n, n, {zenith}), "");
    ASSERT_EQ(dome.width, n);

    const glm::dvec2 zenithPx = *pixelOfEyeDirection(p, eyeOf(zenith), n, n);
    const glm::dvec2 rimPx = *pixelOfEyeDirection(p, eyeOf(rim), n, n);
    const Blob a = measure(dome, p, zenithPx, 14, unit), b = measure(dome, p, rimPx, 14, unit);
    // The flat view's pixels: weight 1 each (what its sprites are normalised to).
    double flatFlux = 0.0;
    for (size_t i = 0; i < flat.rgba.size(); i += 4)
        flatFlux += flat.rgba[i] + flat.rgba[i + 1] + flat.rgba[i + 2];
    std::cout << "[ImmersiveProjection] flux zenith " << a.flux << " rim " << b.flux << " flat "
              << flatFlux << "; rim / zenith " << b.flux / a.flux << "; roundness zenith "
              << a.roundness() << " rim " << b.roundness() << "; moments zenith " << a.xx << " "
              << a.yy << " " << a.xy << " rim " << b.xx << " " << b.yy << " " << b.xy
              << "; centroid error zenith " << glm::length(a.centroid - zenithPx) << " rim "
              << glm::length(b.centroid - rimPx) << " px\n";
    ASSERT_GT(a.flux, 0.0);
    // Issue 17's bound: 2 %. By construction (each pixel's PSF value divided by its solid
    // angle ratio) only float rounding and the first-order solid angle separate them; without
    // the correction the rim star would carry sin(84 deg) / (84 deg) = 0.68 of the flux.
    EXPECT_NEAR(b.flux / a.flux, 1.0, 0.02);
    EXPECT_NEAR(a.flux / flatFlux, 1.0, 0.02);
    // Round in dome pixels: the moment ellipse of a pixel-sampled PSF (core sigma 0.7 px, halo
    // 3 px) off-centre in its pixel is round to a few per cent; a sprite stretched by the
    // projection's tangential scale at 84 deg (theta / sin theta = 1.47) would give 0.68.
    EXPECT_GT(a.roundness(), 0.97);
    EXPECT_GT(b.roundness(), 0.97);
    EXPECT_NEAR((b.xx + b.yy) / (a.xx + a.yy), 1.0, 0.05);
    // Where the azimuthal-equidistant law puts it: within 0.5 px (issue 17).
    EXPECT_LT(glm::length(a.centroid - zenithPx), 0.5);
    EXPECT_LT(glm::length(b.centroid - rimPx), 0.5);
    // Outside the circle: nothing, alpha 0.
    for (const int corner : {0, n - 1})
        for (int c = 0; c < 4; ++c)
            EXPECT_EQ(dome.rgba[(size_t(corner) * n + corner) * 4 + c], 0.0f);
}

TEST(ImmersiveProjection, TiltedDomeStarsLandWhereTheLawPutsThem)
{
    // A dome tilted by 30 deg: the camera's forward lies 30 deg below the centre, toward the
    // front (the image's bottom); a star 30 deg above the forward is at the centre pixel; one on
    // the horizon to the right, 90 deg from the zenith, on the circle.
    const int n = 128;
    ImmersiveProjection p;
    p.kind = ProjectionKind::Fisheye;
    p.tiltDeg = 30.0;
    const double t = 30.0 * kDeg;
    const glm::dvec3 zenith = 10.0 * (std::cos(t) * kForward + std::sin(t) * kUp);
    const glm::dvec3 forward = 10.0 * kForward, right = 10.0 * (kRight + 0.02 * kForward);
    const HdrImage dome = renderScene(
        "tilted", starScene("fisheye", n, n, {zenith, forward, right}, kForward, 30.0), "");
    ASSERT_EQ(dome.width, n);
    const double unit = pixelSolidAngle(p, {0.5 * n, 0.5 * n}, n, n);
    const glm::dvec2 radius30(0.5 * n, 0.5 * n + 30.0 / 90.0 * 0.5 * n);  // 30 deg below the centre
    const glm::dvec2 zenithPx = *pixelOfEyeDirection(p, eyeOf(zenith), n, n);
    const glm::dvec2 forwardPx = *pixelOfEyeDirection(p, eyeOf(forward), n, n);
    const glm::dvec2 rightPx = *pixelOfEyeDirection(p, eyeOf(right), n, n);
    EXPECT_NEAR(glm::length(zenithPx - glm::dvec2(0.5 * n)), 0.0, 1e-9);  // the law itself
    EXPECT_NEAR(glm::length(forwardPx - radius30), 0.0, 1e-9);
    for (const auto& [name, predicted] :
         {std::pair{"zenith", zenithPx}, std::pair{"forward", forwardPx},
          std::pair{"right", rightPx}}) {
        const Blob b = measure(dome, p, predicted, 6, unit);
        std::cout << "[ImmersiveProjection] tilted dome, " << name << " star at (" << predicted.x
                  << ", " << predicted.y << "): centroid error "
                  << glm::length(b.centroid - predicted) << " px\n";
        ASSERT_GT(b.flux, 0.0) << name;
        // Issue 17's bound. The star on the horizon sits on the circle, 0.7 px from the image's
        // edge: the part of its PSF beyond the circle is not drawn (alpha 0 outside), which pulls
        // its centroid inward by 0.3 px; the others are within 0.012 px.
        EXPECT_LT(glm::length(b.centroid - predicted), 0.5) << name;
    }
}

const char* kSeamNebula = R"(
[milky_way]
brightness = 1.0

[[nebula]]
name = "behind"
size_pc = 10.0
position = [0.0, -20.0, 0.0]
[nebula.generator]
seed = 23
resolution = 32
[nebula.dust]
density_scale = 6.0
[nebula.emission]
halpha_strength = 1.0
)";

TEST(ImmersiveProjection, EquirectangularWrapsSeamlessly)
{
    const int w = 256, h = 128;
    ImmersiveProjection p;
    p.kind = ProjectionKind::Equirectangular;
    // A nebula behind the camera straddles the seam (longitude +-180), over the Milky Way.
    const HdrImage image = renderScene(
        "equirect-seam", starScene("equirectangular", w, h, {}) + kSeamNebula, "--steps 64");
    ASSERT_EQ(image.width, w);
    auto at = [&](int i, int j, int c) { return double(image.rgba[(size_t(j) * w + i) * 4 + c]); };
    double seam = 0.0, inner = 0.0, peak = 0.0;
    int covered = 0;
    for (int j = 0; j < h; ++j) {
        if (at(0, j, 3) > 0.05 && at(w - 1, j, 3) > 0.05) ++covered;
        for (int c = 0; c < 3; ++c) {
            seam += std::pow(at(0, j, c) - at(w - 1, j, c), 2);
            inner += 0.5 * (std::pow(at(0, j, c) - at(1, j, c), 2) +
                            std::pow(at(w - 1, j, c) - at(w - 2, j, c), 2));
            peak = std::max(peak, at(0, j, c));
        }
    }
    seam = std::sqrt(seam / (3 * h));
    inner = std::sqrt(inner / (3 * h));
    std::cout << "[ImmersiveProjection] seam rms " << seam << ", neighbouring columns rms " << inner
              << ", peak " << peak << ", rows the nebula covers at both edges " << covered << "\n";
    EXPECT_GT(covered, 10) << "the nebula does not straddle the seam";
    // Across the seam the columns are neighbours on the sphere, as column 0 and 1 are: the step
    // there is of the same size as between any two neighbouring columns; a seam (a mismatched
    // longitude, a clamped ray, a mip-level jump in the Milky Way) is many times larger.
    EXPECT_LE(seam, 1.5 * inner);
}

TEST(ImmersiveProjection, EquirectangularStarWrapsAroundTheSeam)
{
    const int w = 256, h = 128;
    ImmersiveProjection p;
    p.kind = ProjectionKind::Equirectangular;
    const glm::dvec3 star(0.0, -30.0, 8.0);  // behind the camera: longitude 180, the seam
    const HdrImage seam =
        renderScene("equirect-star-seam", starScene("equirectangular", w, h, {star}), "");
    // The same star seen from a camera turned round: in the centre column.
    const HdrImage centre = renderScene("equirect-star-centre",
                                        starScene("equirectangular", w, h, {star}, -kForward), "");
    const double unit = pixelSolidAngle(p, {0.5 * w, 0.5 * h}, w, h);
    const glm::dvec2 px = *pixelOfEyeDirection(p, eyeOf(star), w, h);
    const Blob a = measure(seam, p, {0.0, px.y}, 14, unit, true);
    const Blob b = measure(centre, p, {0.5 * w, px.y}, 14, unit);
    std::cout << "[ImmersiveProjection] seam star flux " << a.flux << ", centre " << b.flux << "\n";
    ASSERT_GT(b.flux, 0.0);
    EXPECT_NEAR(a.flux / b.flux, 1.0, 0.01);
}

}  // namespace
}  // namespace nebula::test
