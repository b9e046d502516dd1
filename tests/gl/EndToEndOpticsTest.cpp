// The physics a user gets, through the `nebula` executable as a user runs it: a uniform dust
// sphere written as a raw brick, `nebula prep --normalize none --edge-fade 0`, one star at its
// centre, a camera 100 pc away with a narrow field, `nebula render` into EXR. Checked against
// the semi-analytic single-scattering sphere (absolute, per band) and, with multiple
// scattering, against the project's path tracer on the same uploaded volume; rendered on a
// fresh cache folder (the table computed), again on the cache it left (the table read), and
// with `scattering_table = FILE` from `nebula table`: the three must be the same image. (A
// renderer that read only half of its cached table once made multiple scattering darker than
// single scattering and negative at the rims, while in-process tests that built the table in
// memory stayed green.)

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "app/ImageWriter.h"
#include "data/NebulaFile.h"
#include "physics/path_tracer.h"
#include "physics/photometry.h"
#include "physics/single_scattering_sphere.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"
#include "scene/SceneLoader.h"

namespace nebula::test {
namespace {

namespace fs = std::filesystem;

constexpr int kVoxels = 128;
constexpr double kRadius = 0.4;  // cube edges: R = 1 pc in a 2.5 pc cube
constexpr double kSizePc = 2.5;
constexpr int kPixels = 128;

// One folder a test process (ctest runs the two tests side by side), emptied first so that
// nothing an earlier run left can make a check pass.
fs::path workFolder()
{
    static const fs::path folder = [] {
        const fs::path f = outputPath(
            "end-to-end-optics-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(f);
        fs::create_directories(f);
        return f;
    }();
    return folder;
}

// Runs the nebula executable with `arguments` (and `environment` before it); output to a log.
int runNebula(const std::string& environment, const std::string& arguments)
{
    const std::string log = (workFolder() / "nebula.log").string();
    const std::string command = "env -u NEBULA_CACHE_DIR " + environment +
                                " '" NEBULA_EXECUTABLE "' " + arguments + " >>'" + log + "' 2>&1";
    const int status = std::system(command.c_str());
    if (status != 0) {
        std::ifstream in(log);
        std::cout << in.rdbuf();
    }
    return status;
}

// The sphere as a user would make it: a float32 raw brick (surface voxels by coverage), then
// nebula prep with no normalisation and no edge fade, so density 1 inside.
std::string preparedSphere()
{
    static const std::string path = [] {
        const fs::path raw = workFolder() / "sphere.raw";
        std::vector<float> rho(size_t(kVoxels) * kVoxels * kVoxels);
        constexpr int kSub = 3;
        for (int z = 0; z < kVoxels; ++z)
            for (int y = 0; y < kVoxels; ++y)
                for (int x = 0; x < kVoxels; ++x) {
                    int inside = 0;
                    for (int s = 0; s < kSub * kSub * kSub; ++s) {
                        const double dx = (x + (s % kSub + 0.5) / kSub) / kVoxels - 0.5;
                        const double dy = (y + (s / kSub % kSub + 0.5) / kSub) / kVoxels - 0.5;
                        const double dz = (z + (s / (kSub * kSub) + 0.5) / kSub) / kVoxels - 0.5;
                        inside += dx * dx + dy * dy + dz * dz < kRadius * kRadius;
                    }
                    rho[(size_t(z) * kVoxels + y) * kVoxels + x] =
                        float(inside) / (kSub * kSub * kSub);
                }
        std::ofstream(raw, std::ios::binary)
            .write(reinterpret_cast<const char*>(rho.data()),
                   std::streamsize(rho.size() * sizeof(float)));
        const fs::path out = workFolder() / "sphere.h5";
        EXPECT_EQ(runNebula("", "prep '" + raw.string() +
                                    "' --raw-dims 128,128,128 --raw-type float32 "
                                    "--normalize none --edge-fade 0 --quiet -o '" +
                                    out.string() + "'"),
                  0);
        return out.string();
    }();
    return path;
}

// kappaR: the sphere's extinction optical radius (sigma_t R), albedo 0.6, g 0.6.
std::string sceneText(double kappaR, bool multiple, const std::string& table = "")
{
    const double densityScale = kappaR / (kRadius / 1.0) * 0.6;  // sigma_s per cube edge at rho 1
    char camera[256];
    std::snprintf(
        camera, sizeof camera,
        "[camera]\nposition = [0.0, -100.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = %.6f\n",
        2.0 * std::atan(0.55 * kSizePc / 100.0) * 180.0 / 3.14159265358979);
    return "[render]\nwidth = " + std::to_string(kPixels) +
           "\nheight = " + std::to_string(kPixels) +
           "\nsteps = 128\njitter = false\ntone_map = \"linear\"\n" + camera +
           "[[nebula]]\nname = \"sphere\"\nsize_pc = " + std::to_string(kSizePc) + "\ndata = \"" +
           preparedSphere() + "\"\n[nebula.dust]\ndensity_scale = " + std::to_string(densityScale) +
           "\nalbedo = 0.6\ng = 0.6\nmultiple_scattering = " + (multiple ? "true" : "false") +
           "\n" + (table.empty() ? "" : "scattering_table = \"" + table + "\"\n") +
           "[nebula.emission]\nhalpha_strength = 0.0\n"
           "[[nebula.star]]\ntemperature_k = 10000.0\nluminosity_lsun = 100.0\nvisible = false\n";
}

// Renders `text` with the CLI into its own folder; the EXR of frame 0.
HdrImage renderWithCli(const std::string& name, const std::string& text, const std::string& cache)
{
    const fs::path scene = workFolder() / (name + ".toml");
    std::ofstream(scene) << text;
    const fs::path out = workFolder() / name;
    EXPECT_EQ(
        runNebula("XDG_CACHE_HOME='" + cache + "'", "render '" + scene.string() + "' --out '" +
                                                        out.string() + "' --format exr --quiet"),
        0);
    return readExr((out / (name + "_0000.exr")).string());
}

Scene loaded(const std::string& text)
{
    SceneLoadResult result = loadSceneString(text, (workFolder() / "scene.toml").string());
    for (const SceneError& e : result.errors) ADD_FAILURE() << e.format();
    return result.scene;
}

// Impact parameter of a pixel's ray about the sphere's centre, in units of R.
double impactParameter(const PinholeCamera& camera, const glm::dvec3& eyeTex, int x, int row,
                       int height)
{
    const glm::dvec3 d = pixelRayDirection(camera, x + 0.5, height - 1 - row + 0.5);
    const glm::dvec3 toCentre = glm::dvec3(0.5) - eyeTex;
    const double along = glm::dot(toCentre, d);
    return std::sqrt(std::max(0.0, glm::dot(toCentre, toCentre) - along * along)) / kRadius;
}

glm::dvec3 eyeInTexture(const Scene& scene, const PinholeCamera& camera)
{
    const glm::dmat4 toTex = glm::inverse(worldFromTexture(scene.nebulae[0]));
    return glm::dvec3(toTex * glm::dvec4(camera.eye, 1.0));
}

struct Renders {
    HdrImage single, multiple;
};

// Both optics for kappaR; the single-scattering render three ways (fresh cache, the cache it
// left, a table file from `nebula table`), which must agree to the bit.
Renders renders(double kappaR)
{
    // One cache folder for the process: empty before the first render (the table is computed
    // and cached), holding the table for every later one (read back).
    static const std::string cache = [] {
        const std::string folder = (workFolder() / "cache").string();
        fs::remove_all(folder);
        return folder;
    }();
    const std::string k = std::to_string(int(kappaR));
    Renders r;
    r.single = renderWithCli("single-fresh-" + k, sceneText(kappaR, false), cache);
    const HdrImage again = renderWithCli("single-cached-" + k, sceneText(kappaR, false), cache);
    EXPECT_EQ(again.rgba, r.single.rgba)
        << "the cached table draws another image than the fresh one";
    static const std::string tableFile = [] {
        const std::string file = (workFolder() / "table.exr").string();
        EXPECT_EQ(runNebula("", "table --out '" + file + "' --g 0.6 --albedo 0.6 --quiet"), 0);
        return file;
    }();
    const HdrImage fromFile =
        renderWithCli("single-file-" + k, sceneText(kappaR, false, tableFile), cache);
    EXPECT_EQ(fromFile.rgba, r.single.rgba) << "scattering_table = FILE draws another image";
    r.multiple = renderWithCli("multiple-" + k, sceneText(kappaR, true), cache);
    return r;
}

void expectSingleScatteringIsAbsolute(double kappaR, const HdrImage& rendered)
{
    const Scene scene = loaded(sceneText(kappaR, false));
    HomogeneousSphereScene exact;
    exact.radius = kRadius;
    exact.sizePc = kSizePc;
    exact.luminosityRgb = starSpectrumRgb(10000.0, 100.0);
    exact.rMinPc = 0.5 / kVoxels * kSizePc;
    exact.optics = reflectionOptics(scene.nebulae[0]);
    const PinholeCamera camera = sceneCamera(scene);
    const glm::dvec3 eye = eyeInTexture(scene, camera);
    // Rings of the impact parameter from 0.1 R to 0.9 R: the star's own pixels (the r clamp of
    // eq. 2.6) and the rim's voxel staircase left out.
    constexpr int kBins = 8;
    glm::dvec3 sumRendered[kBins] = {}, sumExact[kBins] = {}, totalRendered(0.0), totalExact(0.0);
    for (int row = 0; row < rendered.height; ++row)
        for (int x = 0; x < rendered.width; ++x) {
            const double f = (impactParameter(camera, eye, x, row, rendered.height) - 0.1) / 0.8;
            if (f < 0.0 || f >= 1.0) continue;
            const glm::dvec3 d =
                pixelRayDirection(camera, x + 0.5, rendered.height - 1 - row + 0.5);
            const glm::dvec3 want = singleScatteringSphereRadiance(exact, eye, d);
            const glm::dvec3 got = rendered.pixel(x, row);
            sumRendered[int(f * kBins)] += got;
            sumExact[int(f * kBins)] += want;
            totalRendered += got;
            totalExact += want;
        }
    for (int c = 0; c < 3; ++c) {
        const double ratio = totalRendered[c] / totalExact[c];
        std::cout << "[EndToEnd] kappa R " << kappaR << " band " << c
                  << ": single scattering rendered / exact = " << ratio << "\n";
        // 1 %: what is left at 128^3 and 128 steps is the trilinear rim of the voxel sphere
        // (half a voxel, 0.4 % of R, enters the outer ring only), the segment rule (the source
        // taken at one point a segment: < 0.3 % here), the sweep's interpolation (0.2 %) and
        // the table's Monte-Carlo noise at 2^20 photons a row (0.1 %). P / tau instead of
        // P_1 / S_1 (the bug this test was written for) is 1.2 % dark at kappa R = 1, 3.8 % at 3.
        EXPECT_NEAR(ratio, 1.0, 0.01) << "band " << c << ", the whole disc";
        for (int bin = 0; bin < kBins; ++bin)
            EXPECT_NEAR(sumRendered[bin][c] / sumExact[bin][c], 1.0, 0.01)
                << "band " << c << ", ring " << bin;
    }
}

// The path tracer on the volume the renderer uploaded (the prepared file's finest level), at a
// coarser pixel grid over the same field: all orders over the first, over the disc and the
// ring b in [0.85, 0.95] R.
struct Ratios {
    double disc = 0.0, rim = 0.0;
};

Ratios pathTracedRatios(double kappaR)
{
    const Scene scene = loaded(sceneText(kappaR, false));
    const NebulaFileReadResult file = readNebulaFile(preparedSphere());
    EXPECT_TRUE(file.ok()) << file.error;
    const GridF& rho = file.volume.finest().density;
    PathTracerVolume volume;
    volume.medium = gridMedium(DensityGridView{rho.nx(), rho.ny(), rho.nz(), rho.values().data()});
    volume.worldFromTexture = worldFromTexture(scene.nebulae[0]);
    volume.sizePc = kSizePc;
    volume.optics = reflectionOptics(scene.nebulae[0]);
    volume.stars = illuminatingStars(scene.nebulae[0]);
    PinholeCamera camera = sceneCamera(scene);
    camera.width = camera.height = 32;
    PathTracerOptions all;
    all.samplesPerPixel = 128;
    all.seed = 5;
    PathTracerOptions first = all;
    first.maxOrder = 1;
    const HdrImage truth = renderPathTraced(volume, camera, all);
    const HdrImage once = renderPathTraced(volume, camera, first);
    const glm::dvec3 eye = eyeInTexture(scene, camera);
    double tDisc = 0, oDisc = 0, tRim = 0, oRim = 0;
    for (int row = 0; row < camera.height; ++row)
        for (int x = 0; x < camera.width; ++x) {
            const double b = impactParameter(camera, eye, x, row, camera.height);
            const double t = truth.pixel(x, row).y, o = once.pixel(x, row).y;
            if (b < 1.0) tDisc += t, oDisc += o;
            if (b >= 0.85 && b < 0.95) tRim += t, oRim += o;
        }
    return {tDisc / oDisc, tRim / oRim};
}

Ratios renderedRatios(double kappaR, const Renders& r)
{
    const Scene scene = loaded(sceneText(kappaR, false));
    const PinholeCamera camera = sceneCamera(scene);
    const glm::dvec3 eye = eyeInTexture(scene, camera);
    double mDisc = 0, sDisc = 0, mRim = 0, sRim = 0;
    for (int row = 0; row < kPixels; ++row)
        for (int x = 0; x < kPixels; ++x) {
            const double b = impactParameter(camera, eye, x, row, kPixels);
            const double m = r.multiple.pixel(x, row).y, s = r.single.pixel(x, row).y;
            if (b < 1.0) mDisc += m, sDisc += s;
            if (b >= 0.85 && b < 0.95) mRim += m, sRim += s;
        }
    return {mDisc / sDisc, mRim / sRim};
}

void expectPhysicalMultipleScattering(double kappaR, const Renders& r)
{
    // Never negative, never NaN, never darker than single scattering (the solve only adds
    // light; the direct light is the same arithmetic in both programs).
    size_t darker = 0, bad = 0;
    for (int row = 0; row < kPixels; ++row)
        for (int x = 0; x < kPixels; ++x)
            for (int c = 0; c < 3; ++c) {
                const double m = r.multiple.pixel(x, row)[c], s = r.single.pixel(x, row)[c];
                bad += !std::isfinite(m) || m < 0.0;
                darker += m < s * (1.0 - 1e-5);
            }
    EXPECT_EQ(bad, 0u);
    EXPECT_EQ(darker, 0u);
    const Ratios truth = pathTracedRatios(kappaR), ours = renderedRatios(kappaR, r);
    std::cout << "[EndToEnd] kappa R " << kappaR << ": multiple / single, whole disc " << ours.disc
              << " (path tracer " << truth.disc << "), ring b = 0.9 R " << ours.rim
              << " (path tracer " << truth.rim << ")\n";
    // The bounds: 10 % over the disc, 20 % near the rim (where the light scattered many
    // times dominates and the solve's angular model matters most); the path tracer's own noise at
    // 128 paths a pixel is ~0.4 % of the disc sum.
    EXPECT_NEAR(ours.disc / truth.disc, 1.0, 0.10);
    EXPECT_NEAR(ours.rim / truth.rim, 1.0, 0.20);
}

// kappa R = 1 first, on the empty cache; then 3, on the cache it left.
TEST(EndToEndOptics, UniformSphereThroughTheCommandLine)
{
    ASSERT_TRUE(haveGlContext());
    for (double kappaR : {1.0, 3.0}) {
        const Renders r = renders(kappaR);
        expectSingleScatteringIsAbsolute(kappaR, r.single);
        expectPhysicalMultipleScattering(kappaR, r);
    }
}

}  // namespace
}  // namespace nebula::test
