// Stereo pairs (issue 17; scene/Stereo.h) rendered through `nebula render` as a user would:
// stars at known depths land where the parallel-axis, off-axis-frustum rig puts them in each
// eye (the disparity law), the ray-cast nebula at the zero-parallax plane sits where the
// scene's own camera sees it in both eyes, and the layouts hold the same eyes bitwise.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "GlTestSupport.h"
#include "app/ImageWriter.h"
#include "scene/Projection.h"
#include "scene/Stereo.h"

namespace nebula::test {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr int kWidth = 128, kHeight = 96;
constexpr double kFovDeg = 45.0;

fs::path workFolder()
{
    static const fs::path folder = [] {
        const fs::path f = outputPath(
            "stereo-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(f);
        fs::create_directories(f);
        return f;
    }();
    return folder;
}

// Renders `toml` as <name>.toml into <name>-out with extra arguments; exit status 0 expected.
fs::path renderScene(const std::string& name, const std::string& toml, const std::string& arguments)
{
    const fs::path scene = workFolder() / (name + ".toml");
    std::ofstream(scene) << toml;
    const fs::path out = workFolder() / (name + "-out");
    EXPECT_EQ(runNebulaLogged((workFolder() / (name + ".log")).string(),
                              "render '" + scene.string() + "' --out '" + out.string() +
                                  "' --format exr,png --quiet " + arguments),
              0);
    return out;
}

// Camera at the Sun looking along +y (right +x, up +z), the zero-parallax plane 10 pc ahead.
std::string header(const std::string& stereo, double separationPc)
{
    std::ostringstream s;
    s << "[render]\nwidth = " << kWidth << "\nheight = " << kHeight << "\njitter = false\n\n"
      << "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 10.0, 0.0]\nup = [0.0, 0.0, 1.0]\n"
      << "fov_deg = " << kFovDeg << "\n";
    if (stereo != "off")
        s << "stereo = \"" << stereo << "\"\neye_separation_pc = " << separationPc
          << "\nconvergence_pc = 10.0\n";
    return s.str();
}

struct Star {
    double x, depth, z;  // pc: right, forward, up
};
const Star kStars[] = {
    {1.0, 10.0, 0.5},    // on the zero-parallax plane: no disparity
    {-8.0, 40.0, -3.0},  // behind the screen: uncrossed
    {0.6, 4.0, -0.4},    // in front of it: crossed
};

std::string starList()
{
    std::ostringstream s;
    for (size_t i = 0; i < std::size(kStars); ++i)
        s << "\n[[star]]\nname = \"s" << i << "\"\nposition = [" << kStars[i].x << ", "
          << kStars[i].depth << ", " << kStars[i].z << "]\nabs_mag = 0.0\nbv = 0.3\n";
    return s.str();
}

// The scene camera's pixel (x right, y down) of a star.
glm::dvec2 centrePixel(const Star& s)
{
    const double t = std::tan(0.5 * kFovDeg * kDeg), aspect = double(kWidth) / kHeight;
    return {0.5 * kWidth * (1.0 + s.x / (s.depth * t * aspect)),
            0.5 * kHeight * (1.0 - s.z / (s.depth * t))};
}

// Radiance-weighted centroid (R+G+B) of the (2 half + 1)^2 pixels about `centre` of the
// kWidth x kHeight eye whose top-left corner is at (x0, y0) in `image`.
glm::dvec2 centroid(const HdrImage& image, int x0, int y0, glm::dvec2 centre, int half)
{
    double sum = 0.0, sx = 0.0, sy = 0.0;
    for (int j = int(centre.y) - half; j <= int(centre.y) + half; ++j)
        for (int i = int(centre.x) - half; i <= int(centre.x) + half; ++i) {
            if (i < 0 || i >= kWidth || j < 0 || j >= kHeight) continue;
            const float* px = &image.rgba[(size_t(y0 + j) * image.width + x0 + i) * 4];
            const double w = px[0] + px[1] + px[2];
            sum += w;
            sx += w * (i + 0.5);
            sy += w * (j + 0.5);
        }
    return sum > 0.0 ? glm::dvec2(sx / sum, sy / sum) : glm::dvec2(-1.0);
}

TEST(StereoImage, StarsLandWhereTheDisparityLawPutsThemInEachEye)
{
    const double separation = 0.4;
    const fs::path out = renderScene("stars", header("side_by_side", separation) + starList(), "");
    const HdrImage pair = readExr((out / "stars_0000.exr").string());
    ASSERT_EQ(pair.width, 2 * kWidth);
    ASSERT_EQ(pair.height, kHeight);
    const StereoRig rig{separation, 10.0};
    for (const Star& s : kStars) {
        const glm::dvec2 c = centrePixel(s);
        const double disparity = stereoDisparityPx(rig, s.depth, kFovDeg, kHeight);
        const glm::dvec2 left = centroid(pair, 0, 0, c - glm::dvec2(0.5 * disparity, 0.0), 5);
        const glm::dvec2 right = centroid(pair, kWidth, 0, c + glm::dvec2(0.5 * disparity, 0.0), 5);
        std::cout << "[StereoImage] depth " << s.depth << " pc: disparity predicted " << disparity
                  << " px, measured " << right.x - left.x << " px; left error "
                  << left.x - (c.x - 0.5 * disparity) << ", right error "
                  << right.x - (c.x + 0.5 * disparity) << ", vertical parallax " << right.y - left.y
                  << " px\n";
        // 0.1 px: a sprite's PSF is symmetric about its float vertex position and sampled at
        // pixel centres, so its centroid is unbiased to float rounding; the 11 x 11 window holds
        // its core and all but the faint halo tail. A rig without the off-axis shift would miss
        // by s f / (2D) = 2.3 px per eye; toed-in cameras would add vertical parallax.
        EXPECT_NEAR(left.x, c.x - 0.5 * disparity, 0.1) << "depth " << s.depth;
        EXPECT_NEAR(right.x, c.x + 0.5 * disparity, 0.1) << "depth " << s.depth;
        EXPECT_NEAR(left.y, c.y, 0.1);
        EXPECT_NEAR(right.y, c.y, 0.1);
    }
}

TEST(StereoImage, AStarAtInfinityHasNoDisparityWhenTheScreenIsAtInfinity)
{
    // convergence_pc at its largest (1e7 pc): parallel eyes with (next to) no frustum shift, the
    // rig in which only depth makes disparity. A star at 1e6 pc: s f (1/D - 1/z) = -4.2e-5 px; a
    // star at 20 pc: -s f / z = -2.3 px, within 0.1 px as above.
    const std::string scene = header("side_by_side", 0.4) +
                              "\n[[star]]\nname = \"far\"\n"
                              "position = [100000.0, 1000000.0, 0.0]\nabs_mag = -25.0\nbv = 0.3\n"
                              "\n[[star]]\nname = \"near\"\nposition = [-3.0, 20.0, 1.0]\n"
                              "abs_mag = 0.0\nbv = 0.3\n";
    const std::string atInfinity = scene.substr(0, scene.find("convergence_pc = 10.0")) +
                                   "convergence_pc = 1e7" +
                                   scene.substr(scene.find("convergence_pc = 10.0") +
                                                std::string("convergence_pc = 10.0").size());
    const fs::path out = renderScene("infinity", atInfinity, "");
    const HdrImage pair = readExr((out / "infinity_0000.exr").string());
    ASSERT_EQ(pair.width, 2 * kWidth);
    const StereoRig rig{0.4, 1e7};
    for (const Star& s : {Star{100000.0, 1000000.0, 0.0}, Star{-3.0, 20.0, 1.0}}) {
        const glm::dvec2 c = centrePixel(s);
        const double disparity = stereoDisparityPx(rig, s.depth, kFovDeg, kHeight);
        const glm::dvec2 left = centroid(pair, 0, 0, c - glm::dvec2(0.5 * disparity, 0.0), 5);
        const glm::dvec2 right = centroid(pair, kWidth, 0, c + glm::dvec2(0.5 * disparity, 0.0), 5);
        std::cout << "[StereoImage] screen at infinity, depth " << s.depth
                  << " pc: disparity predicted " << disparity << " px, measured "
                  << right.x - left.x << " px\n";
        EXPECT_NEAR(right.x - left.x, disparity, 0.1) << "depth " << s.depth;
        EXPECT_NEAR(left.x, c.x - 0.5 * disparity, 0.1);
    }
}

// A 3 pc emission-absorption cloud 10 pc ahead of the camera.
const char* kNebula = R"(
[[nebula]]
optics_model = "emission_absorption"
name = "ahead"
position = [0.0, 10.0, 0.0]
size_pc = 3.0
[nebula.generator]
seed = 5
resolution = 32
)";

TEST(StereoImage, TheNebulaAtTheZeroParallaxPlaneStaysWhereTheSceneCameraSeesIt)
{
    // The ray caster draws its cube through the eye's shifted matrix and takes each ray from the
    // eye through the cube: a caster that ignored the frustum shift would put the nebula
    // s f / (2 D) = 2.9 px to the side in each eye (separation 0.5 pc, D 10 pc, f 115.9 px).
    const fs::path mono = renderScene("mono", header("off", 0.0) + kNebula, "");
    const fs::path pair = renderScene("nebula", header("separate", 0.5) + kNebula, "");
    const HdrImage centre = readExr((mono / "mono_0000.exr").string());
    const HdrImage left = readExr((pair / "nebula-left_0000.exr").string());
    const HdrImage right = readExr((pair / "nebula-right_0000.exr").string());
    ASSERT_EQ(left.width, kWidth);
    const glm::dvec2 middle(0.5 * kWidth, 0.5 * kHeight);
    const glm::dvec2 c = centroid(centre, 0, 0, middle, 40), l = centroid(left, 0, 0, middle, 40),
                     r = centroid(right, 0, 0, middle, 40);
    std::cout << "[StereoImage] nebula centroid: mono " << c.x << ", left " << l.x << ", right "
              << r.x << " px\n";
    // 0.3 px: the eyes see the cloud from 0.25 pc either side of the centre, a 1.4 deg turn of a
    // lumpy 3 pc volume, which moves its radiance centroid by a fraction of a pixel (its depth
    // spread of +-1.5 pc about D gives disparities of +-0.9 px at its front and back faces,
    // symmetric about the plane to first order).
    EXPECT_NEAR(l.x, c.x, 0.3);
    EXPECT_NEAR(r.x, c.x, 0.3);
    EXPECT_NEAR(l.y, c.y, 0.1);
    EXPECT_NEAR(r.y, c.y, 0.1);
    EXPECT_GT(std::abs(l.x - r.x) + std::abs(l.y - r.y), 0.0);  // two eyes, not one image twice
}

TEST(StereoImage, LayoutsHoldTheSameEyesBitwise)
{
    const std::string body = starList() + kNebula;
    const fs::path separate = renderScene("separate", header("separate", 0.3) + body, "");
    // The same pair joined, asked for on the command line over the scene's layout.
    const fs::path sbs =
        renderScene("sbs", header("separate", 0.3) + body, "--stereo side_by_side");
    const fs::path tb = renderScene("tb", header("separate", 0.3) + body, "--stereo top_bottom");
    const HdrImage left = readExr((separate / "separate-left_0000.exr").string());
    const HdrImage right = readExr((separate / "separate-right_0000.exr").string());
    const HdrImage side = readExr((sbs / "sbs_0000.exr").string());
    const HdrImage top = readExr((tb / "tb_0000.exr").string());
    ASSERT_EQ(side.width, 2 * kWidth);
    ASSERT_EQ(top.height, 2 * kHeight);
    size_t differing = 0;
    for (int j = 0; j < kHeight; ++j)
        for (int i = 0; i < kWidth; ++i)
            for (int c = 0; c < 4; ++c) {
                const size_t eye = (size_t(j) * kWidth + i) * 4 + c;
                differing += left.rgba[eye] != side.rgba[(size_t(j) * 2 * kWidth + i) * 4 + c];
                differing +=
                    right.rgba[eye] != side.rgba[(size_t(j) * 2 * kWidth + kWidth + i) * 4 + c];
                differing += left.rgba[eye] != top.rgba[eye];
                differing += right.rgba[eye] != top.rgba[(size_t(kHeight) * kWidth * 4) + eye];
            }
    EXPECT_EQ(differing, 0u);
    // The PNG pair joins the same way.
    const LdrImage sidePng = readPng((sbs / "sbs_0000.png").string());
    EXPECT_EQ(sidePng.width, 2 * kWidth);
}

// --- omni-directional stereo (ODS) of the equirectangular panorama ---

constexpr int kPanoWidth = 256, kPanoHeight = 128;

std::string panoramaHeader(double separationPc)
{
    std::ostringstream s;
    s << "[render]\nwidth = " << kPanoWidth << "\nheight = " << kPanoHeight
      << "\njitter = false\n\n"
      << "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 10.0, 0.0]\nup = [0.0, 0.0, 1.0]\n"
      << "projection = \"equirectangular\"\nstereo = \"top_bottom\"\neye_separation_pc = "
      << separationPc << "\n";
    return s.str();
}

// The camera's eye frame of these scenes: right +x, up +z, forward +y (eye -z).
glm::dvec3 eyeFrame(const glm::dvec3& world) { return {world.x, world.z, -world.y}; }

// Centroid weighted by radiance times each pixel's solid angle (what the star pass keeps a
// star's flux in), of the eye whose rows start at y0, about `centre`, columns wrapping.
glm::dvec2 panoramaCentroid(const HdrImage& image, int y0, glm::dvec2 centre, int half)
{
    ImmersiveProjection p;
    p.kind = ProjectionKind::Equirectangular;
    double sum = 0.0, sx = 0.0, sy = 0.0;
    for (int j = int(centre.y) - half; j <= int(centre.y) + half; ++j)
        for (int i = int(centre.x) - half; i <= int(centre.x) + half; ++i) {
            if (j < 0 || j >= kPanoHeight) continue;
            const int ii = (i % kPanoWidth + kPanoWidth) % kPanoWidth;
            const float* px = &image.rgba[(size_t(y0 + j) * image.width + ii) * 4];
            const double w = (px[0] + px[1] + px[2]) *
                             pixelSolidAngle(p, {ii + 0.5, j + 0.5}, kPanoWidth, kPanoHeight);
            sum += w;
            sx += w * (i + 0.5);
            sy += w * (j + 0.5);
        }
    return sum > 0.0 ? glm::dvec2(sx / sum, sy / sum) : glm::dvec2(-1.0);
}

TEST(StereoImage, OdsStarsLandOnTheColumnsWhoseTangentRaysMeetThem)
{
    // Stars all around, near and far: in front, to the sides, behind (across the seam), above.
    // At least 25 px apart, so that no window holds another star's halo.
    const glm::dvec3 stars[] = {{0.5, 3.0, 0.2},  {4.0, -1.0, 0.5},  {-2.5, 1.5, -0.8},
                                {0.3, -6.0, 1.0}, {10.0, 10.0, 6.0}, {-1e5, -3e4, 0.0}};
    std::ostringstream list;
    for (size_t i = 0; i < std::size(stars); ++i)
        list << "\n[[star]]\nname = \"s" << i << "\"\nposition = [" << stars[i].x << ", "
             << stars[i].y << ", " << stars[i].z << "]\nabs_mag = " << (i == 5 ? -20.0 : 1.0)
             << "\nbv = 0.3\n";
    const double separation = 0.3;
    const fs::path out = renderScene("ods-stars", panoramaHeader(separation) + list.str(), "");
    const HdrImage pair = readExr((out / "ods-stars_0000.exr").string());
    ASSERT_EQ(pair.width, kPanoWidth);
    ASSERT_EQ(pair.height, 2 * kPanoHeight);
    for (const glm::dvec3& star : stars) {
        for (const EyeSide side : {EyeSide::Left, EyeSide::Right}) {
            ImmersiveProjection p;
            p.kind = ProjectionKind::Equirectangular;
            p.odsEyeOffsetPc = 0.5 * double(static_cast<int>(side)) * separation;
            const std::optional<glm::dvec2> predicted =
                pixelOfEyePoint(p, eyeFrame(star), kPanoWidth, kPanoHeight);
            ASSERT_TRUE(predicted);
            const glm::dvec2 measured =
                panoramaCentroid(pair, side == EyeSide::Left ? 0 : kPanoHeight, *predicted, 6);
            double dx = measured.x - predicted->x;
            dx -= kPanoWidth * std::round(dx / kPanoWidth);
            std::cout << "[StereoImage] ODS star at " << glm::length(star) << " pc, "
                      << (side == EyeSide::Left ? "left" : "right") << " eye: error " << dx << ", "
                      << measured.y - predicted->y << " px\n";
            // 0.1 px as for the flat pair: the centroid of the solid-angle-weighted PSF is its
            // centre to float rounding; the star nearest the camera (3 pc) is 2.9 px apart
            // between the eyes, so a mono placement would miss by 1.4 px in each.
            EXPECT_NEAR(dx, 0.0, 0.1);
            EXPECT_NEAR(measured.y, predicted->y, 0.1);
        }
    }
}

TEST(StereoImage, OdsNebulaShiftsByTheTangentAngleInEachEye)
{
    // A bright cloud 10 pc ahead, eyes 1 pc apart: each eye sees it asin(0.5 / 10) = 2.9 deg
    // (2.04 px) to the side of the mono panorama, the right eye to the left.
    const fs::path out = renderScene("ods-nebula", panoramaHeader(1.0) + kNebula, "");
    const HdrImage pair = readExr((out / "ods-nebula_0000.exr").string());
    const glm::dvec2 middle(0.5 * kPanoWidth, 0.5 * kPanoHeight);
    const glm::dvec2 left = panoramaCentroid(pair, 0, middle, 20);
    const glm::dvec2 right = panoramaCentroid(pair, kPanoHeight, middle, 20);
    const double predicted =
        -2.0 * std::asin(0.5 / 10.0) * kPanoWidth / (2.0 * 3.14159265358979323846);
    std::cout << "[StereoImage] ODS nebula: right - left " << right.x - left.x << " px, predicted "
              << predicted << " px (left at " << left.x << ", right at " << right.x << ")\n";
    // 0.3 px: the eyes see the lumpy cloud from 0.5 pc either side, a 5.7 deg turn of it, which
    // moves its radiance centroid by a fraction of a pixel beyond the shift of its centre.
    EXPECT_NEAR(right.x - left.x, predicted, 0.3);
    EXPECT_NEAR(left.x - middle.x, -0.5 * predicted, 0.3);
    EXPECT_NEAR(left.y, right.y, 0.1);
}

}  // namespace
}  // namespace nebula::test
