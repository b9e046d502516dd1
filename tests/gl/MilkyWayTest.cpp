// The Milky Way background ([milky_way], MilkyWayBackground): the real panorama is brighter
// toward the galactic centre than toward the galactic pole; a synthetic panorama's marker lands
// on the pixel the camera predicts for its RA/Dec; a panorama that is a smooth function of
// direction renders as that function everywhere, across the image's RA seam, the atan branch
// cut and at both poles (no mip-level line, no NaN).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <string>

#include "GlTestSupport.h"
#include "SkyProjection.h"
#include "app/ImageWriter.h"
#include "physics/coordinates.h"
#include "physics/tone_mapping.h"
#include "render/core/SceneRenderer.h"

namespace nebula::test {
namespace {

constexpr int kWidth = 128;
constexpr int kHeight = 96;

std::string fetchedPanorama()
{
    return std::string(NEBULA_TESTS_DIR) + "/../catalogs/sky/milkyway.png";
}

// A scene with nothing but the background; linear tone map and exposure 0, so HDR is the sky.
Scene skyScene(const std::string& image, const glm::dvec3& lookDirection, double fovDeg,
               const glm::dvec3& up = glm::dvec3(0.0, 0.0, 1.0))
{
    Scene scene;
    scene.sourcePath = "milky-way-test";
    scene.render.width = kWidth;
    scene.render.height = kHeight;
    scene.render.exposure = 0.0;
    scene.render.toneMap = ToneMap::Linear;
    scene.camera.position = glm::dvec3(0.0);
    scene.camera.lookAt = lookDirection;
    scene.camera.up = up;
    scene.camera.fovDegrees = fovDeg;
    scene.milkyWay.present = true;
    scene.milkyWay.image = image;
    scene.milkyWay.brightness = 0.0;
    return scene;
}

HdrImage renderSky(const Scene& scene)
{
    SceneRenderer renderer(scene);
    return renderer.render(0).hdr;
}

double meanLuminance(const HdrImage& image)
{
    double sum = 0.0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        sum += 0.2126 * image.rgba[i] + 0.7152 * image.rgba[i + 1] + 0.0722 * image.rgba[i + 2];
    return sum / (image.rgba.size() / 4);
}

// A panorama in the documented layout (catalogs/sky/README.md): column c, row r (top first)
// holds the direction RA = (0.25 - (c + 0.5) / W) * 360, Dec = 90 - (r + 0.5) / H * 180.
template <class Colour>
std::string writePanorama(const std::string& name, int w, int h, Colour colourOf)
{
    LdrImage image;
    image.width = w;
    image.height = h;
    image.rgba.resize(size_t(w) * h * 4);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
            const double ra = std::fmod((0.25 - (c + 0.5) / w) * 360.0 + 720.0, 360.0);
            const double dec = 90.0 - (r + 0.5) / h * 180.0;
            const glm::dvec3 rgb = colourOf(c, r, unitVectorFromRaDec(ra, dec));
            uint8_t* p = &image.rgba[(size_t(r) * w + c) * 4];
            for (int b = 0; b < 3; ++b) p[b] = uint8_t(std::lround(255.0 * linearToSrgb(rgb[b])));
            p[3] = 255;
        }
    const std::string path = outputPath(name);
    writePng(path, image);
    return path;
}

TEST(MilkyWay, GalacticCentreIsBrighterThanTheGalacticPole)
{
    ASSERT_TRUE(haveGlContext());
    const std::string image = fetchedPanorama();
    ASSERT_TRUE(std::filesystem::is_regular_file(image))
        << image << " is missing: run tools/fetch-milky-way (tools/setup does)";
    const glm::dvec3 centre = unitVectorFromRaDec(266.40, -28.94);  // Sgr A*, l = b = 0
    const glm::dvec3 pole = unitVectorFromRaDec(kNgpRaDeg, kNgpDecDeg);
    const double atCentre = meanLuminance(renderSky(skyScene(image, centre, 30.0)));
    const double atPole = meanLuminance(renderSky(skyScene(image, pole, 30.0)));
    std::printf(
        "[MilkyWay] mean linear luminance: galactic centre %.3g, north galactic pole %.3g\n",
        atCentre, atPole);
    // The bulge behind Sagittarius is the brightest part of the panorama and the pole among the
    // darkest; a flipped RA or Dec, or an offset by a quarter turn, puts the 30-degree view off
    // the band, where it is as dark as the pole. 5x leaves room for any honest panorama.
    EXPECT_GT(atCentre, 5.0 * atPole);
    EXPECT_GT(atPole, 0.0);  // the pole is dark, not black: the image was read at all
}

TEST(MilkyWay, MarkerLandsOnThePixelPredictedFromItsRaDec)
{
    ASSERT_TRUE(haveGlContext());
    constexpr int w = 512, h = 256;
    struct Marker {
        int column, row;
        double lookRa, lookDec;  // off the marker, so it does not sit on the symmetry axis
    };
    const Marker markers[] = {{100, 60, 23.0, 44.0}, {400, 200, 163.0, -48.0}};
    const std::string path =
        writePanorama("milky-way-markers.png", w, h, [&](int c, int r, const glm::dvec3&) {
            for (const Marker& m : markers)
                if (c == m.column && r == m.row) return glm::dvec3(1.0);
            return glm::dvec3(0.0);
        });
    for (const Marker& m : markers) {
        const double ra = std::fmod((0.25 - (m.column + 0.5) / w) * 360.0 + 720.0, 360.0);
        const double dec = 90.0 - (m.row + 0.5) / h * 180.0;
        const Scene scene = skyScene(path, unitVectorFromRaDec(m.lookRa, m.lookDec), 20.0);
        const HdrImage image = renderSky(scene);
        double weight = 0.0;
        const glm::dvec2 seen = brightCentroid(image, 1, 0.0, weight);
        const ScreenPoint expected =
            projectDirection(cameraPoseAtFrame(scene, 0), scene.camera.fovDegrees, kWidth, kHeight,
                             unitVectorFromRaDec(ra, dec));
        std::printf(
            "[MilkyWay] marker RA %.3f Dec %.3f: expected pixel (%.2f, %.2f), centroid "
            "(%.2f, %.2f)\n",
            ra, dec, expected.pixel.x, expected.pixel.y, seen.x, seen.y);
        ASSERT_TRUE(expected.inFront);
        ASSERT_GT(weight, 0.0) << "marker not drawn";
        // The texel (0.7 deg) covers ~3.5 pixels and bilinear filtering spreads it into a
        // symmetric tent about its centre: the centroid is the marker's direction to far below a
        // pixel (measured < 0.1 px); 1 px is the requirement and catches any half-texel
        // or flipped-axis mistake (a flip moves it tens of pixels).
        EXPECT_NEAR(seen.x, expected.pixel.x, 1.0);
        EXPECT_NEAR(seen.y, expected.pixel.y, 1.0);
    }
}

// Colour = a linear function of the direction: smooth on the whole sphere, poles included.
glm::dvec3 directionColour(const glm::dvec3& d) { return glm::dvec3(0.5) + 0.4 * d; }

TEST(MilkyWay, SmoothSkyStaysSmoothAcrossTheSeamsAndAtThePoles)
{
    ASSERT_TRUE(haveGlContext());
    const std::string path =
        writePanorama("milky-way-smooth.png", 256, 128,
                      [](int, int, const glm::dvec3& d) { return directionColour(d); });
    struct View {
        const char* what;
        glm::dvec3 look, up;
    };
    const View views[] = {
        // Off-centre, so that the meridian is tilted on screen and crosses 2x2 pixel quads in
        // many rows: centred, it would fall between quads and no derivative would see a jump.
        {"RA 90 (the image's left/right edge)", unitVectorFromRaDec(80.0, 30.0), {0, 0, 1}},
        {"RA 0", unitVectorFromRaDec(8.0, -25.0), {0, 0, 1}},
        {"RA 180 (atan branch cut)", unitVectorFromRaDec(171.0, 20.0), {0, 0, 1}},
        {"north celestial pole", {0, 0, 1}, {1, 0, 0}},
        {"south celestial pole", {0, 0, -1}, {0, 1, 0}},
    };
    for (const View& view : views) {
        const Scene scene = skyScene(path, view.look, 60.0, view.up);
        const HdrImage image = renderSky(scene);
        const CameraPose pose = cameraPoseAtFrame(scene, 0);
        const glm::dvec3 f = pose.forward(), u = pose.trueUp(), r = glm::cross(f, u);
        const double tanHalf = std::tan(glm::radians(0.5 * scene.camera.fovDegrees));
        double worst = 0.0;
        bool finite = true;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const double ndcX = (x + 0.5) / image.width * 2.0 - 1.0;
                const double ndcY = 1.0 - (y + 0.5) / image.height * 2.0;
                const glm::dvec3 d = glm::normalize(
                    f + ndcX * tanHalf * double(kWidth) / kHeight * r + ndcY * tanHalf * u);
                const glm::dvec3 want = directionColour(d);
                for (int b = 0; b < 3; ++b) {
                    const double got = image.rgba[(size_t(y) * image.width + x) * 4 + b];
                    finite = finite && std::isfinite(got);
                    worst = std::max(worst, std::fabs(got - want[b]));
                }
            }
        std::printf("[MilkyWay] %s: largest error %.4f\n", view.what, worst);
        EXPECT_TRUE(finite) << view.what;
        // 8-bit sRGB steps are up to 0.0045 in linear at 0.9; bilinear interpolation of a
        // linear function between texels (1.4 deg) and mip averaging near the poles add
        // < 0.005. A seam drawn from the coarsest mip level (the sphere's mean, 0.5) or a wrong
        // mapping is off by up to 0.4.
        EXPECT_LT(worst, 0.015) << view.what;
    }
}

}  // namespace
}  // namespace nebula::test
