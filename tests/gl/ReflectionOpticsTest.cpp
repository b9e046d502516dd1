// The reflection/emission caster (shaders/nebula_reflection.frag.glsl, physics/reflection_optics.h)
// rendered headless and held against exact answers: the CPU mirror on the same uploaded data,
// the semi-analytic single-scattering sphere, the extinction law through a slab, the colour of
// forward against backward scattering, and the Monte-Carlo path tracer for multiple scattering.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "physics/extinction.h"
#include "physics/path_tracer.h"
#include "physics/photometry.h"
#include "physics/reflection_integrator.h"
#include "physics/single_scattering_sphere.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"

namespace nebula::test {
namespace {

// A 2 pc cube at the origin seen from 6 pc along +y; one nebula of `dust` and `stars` from
// `file`; HDR straight (exposure 0, no jitter so every comparison is per pixel).
std::string sphereScene(const std::string& file, const std::string& dust, const std::string& stars,
                        int size = 64, const std::string& extra = "")
{
    return "[render]\nwidth = " + std::to_string(size) + "\nheight = " + std::to_string(size) +
           "\nsteps = 128\njitter = false\ntone_map = \"linear\"\n" +
           "[camera]\nposition = [0.0, -6.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 24.0\n" +
           extra + "[[nebula]]\nname = \"sphere\"\nsize_pc = 2.0\ndata = \"" + file + "\"\n" +
           "[nebula.dust]\n" + dust + "\n" + stars;
}

const char* kCentralStar =
    "[[nebula.star]]\ntemperature_k = 10000.0\nluminosity_lsun = 100.0\nvisible = false\n";

glm::dvec3 textureFromWorld(const Scene& scene, const glm::dvec3& world)
{
    const glm::dmat4 toTex = glm::inverse(worldFromTexture(scene.nebulae[0]));
    return glm::dvec3(toTex * glm::dvec4(world, 1.0));
}

TEST(ReflectionOptics, HomogeneousSphereProfileMatchesExactSingleScattering)
{
    ASSERT_TRUE(haveGlContext());
    const std::string file = writeAnalyticNebula("sphere64.h5", 64, sphereDensity);
    const Scene scene = sceneFromText(
        sphereScene(file, "density_scale = 2.0\nalbedo = 0.6\ng = 0.6", kCentralStar));
    const HdrImage gl = renderHdr(scene);

    HomogeneousSphereScene exact;
    exact.radius = kSphereRadius;
    exact.sizePc = 2.0;
    exact.luminosityRgb = starSpectrumRgb(10000.0, 100.0);
    exact.rMinPc = 0.5 / 64 * 2.0;
    exact.optics = reflectionOptics(scene.nebulae[0]);
    const PinholeCamera camera = sceneCamera(scene);
    const glm::dvec3 eyeTex = textureFromWorld(scene, camera.eye);

    // Radial bins of the impact parameter b (cube edges) from 0.1 R to 0.85 R: the rim (one
    // voxel of trilinear blur) and the star's own pixel (the r clamp) are left out.
    constexpr int kBins = 6;
    glm::dvec3 sumGl[kBins] = {}, sumExact[kBins] = {};
    for (int row = 0; row < gl.height; ++row)
        for (int x = 0; x < gl.width; ++x) {
            const glm::dvec3 d = pixelRayDirection(camera, x + 0.5, gl.height - 1 - row + 0.5);
            const glm::dvec3 toCentre = glm::dvec3(0.5) - eyeTex;
            const double along = glm::dot(toCentre, d);
            const double b = std::sqrt(std::max(0.0, glm::dot(toCentre, toCentre) - along * along));
            const double f = (b / kSphereRadius - 0.1) / 0.75;
            if (f < 0.0 || f >= 1.0) continue;
            const int bin = int(f * kBins);
            sumGl[bin] += gl.pixel(x, row);
            sumExact[bin] += singleScatteringSphereRadiance(exact, eyeTex, d);
        }
    double worst = 0.0;
    for (int bin = 0; bin < kBins; ++bin)
        for (int c = 0; c < 3; ++c) {
            const double ratio = sumGl[bin][c] / sumExact[bin][c];
            worst = std::max(worst, std::fabs(ratio - 1.0));
            std::cout << "[ReflectionOptics] sphere profile bin " << bin << " band " << c
                      << ": rendered / exact = " << ratio << "\n";
            // 6 %: the voxelised sphere (a 64^3 staircase smoothed by trilinear filtering moves
            // the edge by up to half a voxel, 1.4 % of R, ~3 % of the chord near the rim), 128
            // steps per edge (~1 %, reflection_integrator_test), the sweep's interpolation
            // (0.2 %), the table's MC noise at 2^17 photons a row (~1 %) and the cell's own
            // multiple-scattering gain (+0.5 .. +1 %). A wrong phase angle, band or 1/r^2 is
            // tens of per cent off.
            EXPECT_NEAR(ratio, 1.0, 0.06) << "bin " << bin << " band " << c;
        }
    std::cout << "[ReflectionOptics] sphere profile: worst |rendered / exact - 1| = " << worst
              << "\n";
}

// The GL image of a generated nebula lit by two stars against the CPU mirror on the same
// uploaded data, with the opacity control at `opacity` (1: the physical image).
void expectGlMatchesTheCpuMirror(double opacity)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = sceneFromText(
        "[render]\nwidth = 96\nheight = 64\nsteps = 96\njitter = true\njitter_seed = 3\n"
        "opacity = " +
        std::to_string(opacity) +
        "\n"
        "[camera]\nposition = [4.0, -17.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 40.0\n"
        "[[nebula]]\nname = \"generated\"\nsize_pc = 10.0\nrotation_deg = [0.0, 0.0, 20.0]\n"
        "[nebula.generator]\nseed = 11\nresolution = 64\n"
        "[nebula.dust]\ndensity_scale = 5.0\n"
        "[nebula.emission]\nhalpha_strength = 20.0\noiii_strength = 5.0\n"
        "[[nebula.star]]\noffset_pc = [0.5, -0.3, 0.2]\ntemperature_k = 25000.0\n"
        "luminosity_lsun = 20000.0\nvisible = false\n"
        "[[nebula.star]]\noffset_pc = [-3.0, 2.0, 1.0]\ntemperature_k = 6000.0\n"
        "luminosity_lsun = 3000.0\nvisible = false\n");
    SceneRenderer renderer(scene, testTableSource());
    const HdrImage gl = renderer.render(0).hdr;
    const NebulaNode& node = renderer.built().nebulae[0];

    // The half-rounded channels and transmittances the textures hold.
    const VolumeLevel& level = node.volume->finest();
    GridF density = level.density, emission = level.emission, oiii = level.oiii;
    quantizeToHalf(density);
    quantizeToHalf(emission);
    if (oiii.empty()) oiii = emission;
    quantizeToHalf(oiii);
    auto view = [](const GridF& g) {
        return DensityGridView{g.nx(), g.ny(), g.nz(), g.values().data()};
    };
    ReflectionVolume volume;
    volume.sample = trilinearReflectionSampler(view(density), view(emission), view(oiii));
    volume.worldFromTexture = worldFromTexture(scene.nebulae[0]);
    volume.sizePc = scene.nebulae[0].sizePc;
    volume.cell = 1.0 / level.resolution();
    volume.optics = reflectionOptics(scene.nebulae[0]);
    volume.optics.viewOpacity = scene.render.opacity;
    volume.stars = illuminatingStars(scene.nebulae[0]);
    volume.transmittance = node.transmittance;
    for (StarTransmittanceField& t : volume.transmittance)
        for (float& v : t.opticalDepthV) v = halfBitsToFloat(floatToHalfBits(v));
    const ScatteringTable* perBand[3] = {node.tables[0].get(), node.tables[1].get(),
                                         node.tables[2].get()};
    // Made here from the tables, independently of the renderer's bandTableOf.
    const BandScatteringTable band =
        makeBandScatteringTable(perBand, relativeExtinctionRgb(volume.optics.R_V));
    IntegratorOptions options;
    options.stepsPerUnit = scene.render.steps;
    options.jitter = true;
    options.jitterSeed = scene.render.jitterSeed;
    const HdrImage cpu =
        renderReflectionReference({volume}, {perBand[0], &band}, sceneCamera(scene), options);
    double diff2 = 0.0, ref2 = 0.0;
    for (int row = 0; row < gl.height; ++row)
        for (int x = 0; x < gl.width; ++x) {
            const glm::dvec3 a = gl.pixel(x, row), b = cpu.pixel(x, row);
            diff2 += glm::dot(a - b, a - b);
            ref2 += glm::dot(b, b);
        }
    ASSERT_GT(ref2, 0.0);
    const double relativeRmse = std::sqrt(diff2 / ref2);
    std::cout << "[ReflectionOptics] GL vs CPU mirror, opacity " << opacity << ": relative RMSE "
              << relativeRmse << "\n";
    // Same data, formulas, sample points and jitter; what differs is float vs double (the sqrt
    // of the phase-angle coordinate, log of the table row, exp per segment) and, on GPUs, the
    // filtering weights of the hardware (8-bit fractions on many). llvmpipe filters in float:
    // 5e-5 is 10x what was measured there (4.8e-6; 5.0e-5 while the shader used acos); 2e-2
    // allows hardware filtering. A wrong angle, star, band or level is > 10 % (a sprite of an
    // illuminating star left in: 16 %).
    EXPECT_LT(relativeRmse, isLlvmpipe() ? 5e-5 : 2e-2);
}

TEST(ReflectionOptics, GlMatchesTheCpuMirrorOnTheUploadedVolume)
{
    expectGlMatchesTheCpuMirror(1.0);
}

// The opacity control (reflection_optics.h) in the shader is the mirror's: the view ray's dust
// scaled, the star light as swept. A shader that ignores it is 0.50 from this mirror (measured),
// 10^4 times the bound.
TEST(ReflectionOptics, TheOpacityControlMatchesTheCpuMirror) { expectGlMatchesTheCpuMirror(0.5); }

// Sum of HDR radiance per band over the image.
glm::dvec3 imageSum(const HdrImage& image)
{
    glm::dvec3 sum(0.0);
    for (int row = 0; row < image.height; ++row)
        for (int x = 0; x < image.width; ++x) sum += image.pixel(x, row);
    return sum;
}

// A star behind a dust slab, seen through it with the opacity control at `opacity`.
void expectSlabTransmissionFollowsTheExtinctionLaw(double opacity)
{
    ASSERT_TRUE(haveGlContext());
    // A slab across the view (0.3 < v < 0.7: 0.4 cube edges = 0.8 pc thick), density 1.
    const std::string file = writeAnalyticNebula(
        "slab32.h5", 32, [](double, double v, double) { return v > 0.3 && v < 0.7 ? 1.0 : 0.0; });
    // The nebula's own star is far and faint: the slab scatters nothing visible.
    const std::string dust = "density_scale = 1.2\nalbedo = 0.6\nr_v = 3.1";
    const std::string faint =
        "[[nebula.star]]\noffset_pc = [0.0, -0.9, 0.0]\nluminosity_lsun = 1e-9\nvisible = false\n";
    const std::string star = "[[star]]\nposition = [0.0, 30.0, 0.0]\nabs_mag = -2.0\nbv = 0.0\n";
    Scene withSlab = sceneFromText(sphereScene(file, dust, faint, 64, star));
    withSlab.render.opacity = opacity;
    Scene withoutSlab = withSlab;
    withoutSlab.nebulae[0].dust.densityScale = 0.0;
    Scene slabOnly = withSlab;
    slabOnly.starList.clear();
    const glm::dvec3 through = imageSum(renderHdr(withSlab)) - imageSum(renderHdr(slabOnly));
    const glm::dvec3 free = imageSum(renderHdr(withoutSlab)) - imageSum(renderHdr(slabOnly));

    // Expected: T_b = exp(-(densityScale / a) * (A_b / A_V) * integral of rho ds); the ray to
    // the star crosses the slab along v: 12 voxel centres of the 32^3 grid lie inside it, and
    // trilinear filtering integrates a run of ones with half-voxel ramps to exactly 12 / 32.
    const glm::dvec3 relExt = relativeExtinctionRgb(3.1);
    // The opacity control multiplies the column the eye (and the star's light to it) sees.
    const double tauV = opacity * 1.2 / 0.6 * (12.0 / 32.0);
    for (int b = 0; b < 3; ++b) {
        const double expected = std::exp(-tauV * relExt[b]);
        const double measured = through[b] / free[b];
        std::cout << "[ReflectionOptics] slab, opacity " << opacity << ", band " << b
                  << ": transmitted " << measured << ", extinction law " << expected << "\n";
        // 5 % (the bound for star fluxes); the sprite is attenuated by the
        // transmittance at its centre computed by the star pass itself, so the measured
        // error is float rounding (~1e-4).
        EXPECT_NEAR(measured / expected, 1.0, 0.05) << "band " << b;
    }
    // The colour: blue dimmed most, red least (A_B/A_V = 1.32, A_R/A_V = 0.75).
    const double blueOverRed = (through.b / free.b) / (through.r / free.r);
    EXPECT_NEAR(blueOverRed, std::exp(-tauV * (relExt.b - relExt.r)), 0.05 * blueOverRed);
}

TEST(ReflectionOptics, StarBehindADustSlabIsReddenedByTheExtinctionLaw)
{
    expectSlabTransmissionFollowsTheExtinctionLaw(1.0);
}

// Half the opacity: the star is dimmed by exp(-tau / 2), e^0.75 = 2.1x brighter in V than at
// full opacity, far outside the 5 % bound.
TEST(ReflectionOptics, TheOpacityControlThinsTheColumnInFrontOfAStar)
{
    expectSlabTransmissionFollowsTheExtinctionLaw(0.5);
}

TEST(ReflectionOptics, ForwardScatteredLightIsBluerThanBackScattered)
{
    ASSERT_TRUE(haveGlContext());
    const std::string file = writeAnalyticNebula("sphere64.h5", 64, sphereDensity);
    // Grains scatter blue light more forward than red (<cos theta> falls with wavelength
    // across the optical; Draine 2003, ApJ 598, 1017): g per band R, V, B.
    const std::string dust = "density_scale = 0.5\nalbedo = 0.6\ng_per_band = [0.45, 0.55, 0.65]";
    auto starAt = [](double y) {
        return "[[nebula.star]]\noffset_pc = [0.0, " + std::to_string(y) +
               ", 0.0]\ntemperature_k = 10000.0\nluminosity_lsun = 100.0\nvisible = false\n";
    };
    // Behind the cloud (seen through it: forward scattering) and in front (backward).
    const glm::dvec3 forward =
        imageSum(renderHdr(sceneFromText(sphereScene(file, dust, starAt(0.95)))));
    const glm::dvec3 backward =
        imageSum(renderHdr(sceneFromText(sphereScene(file, dust, starAt(-0.95)))));
    const double forwardColour = forward.b / forward.r;
    const double backwardColour = backward.b / backward.r;
    std::cout << "[ReflectionOptics] B/R forward " << forwardColour << ", backward "
              << backwardColour << "\n";
    // The effect is the ratio of HG lobes, ~(1.6 x): far above the table noise (~1 %).
    EXPECT_GT(forwardColour, 1.2 * backwardColour);
    // And it comes from g's wavelength dependence: with one g for all bands, forward light is
    // not bluer at all but redder (measured 0.85 x), its path through the dust being longer;
    // 1.02 leaves the table's noise.
    const std::string grey = "density_scale = 0.5\nalbedo = 0.6\ng = 0.55";
    const glm::dvec3 f1 = imageSum(renderHdr(sceneFromText(sphereScene(file, grey, starAt(0.95)))));
    const glm::dvec3 b1 =
        imageSum(renderHdr(sceneFromText(sphereScene(file, grey, starAt(-0.95)))));
    std::cout << "[ReflectionOptics] one g: B/R forward " << f1.b / f1.r << ", backward "
              << b1.b / b1.r << "\n";
    EXPECT_LT((f1.b / f1.r) / (b1.b / b1.r), 1.02);
}

TEST(ReflectionOptics, MultipleScatteringIsCloserToThePathTracerThanSingleScattering)
{
    ASSERT_TRUE(haveGlContext());
    const std::string file = writeAnalyticNebula("sphere64.h5", 64, sphereDensity);
    // Dense and bright dust (tau_sct ~ 4 across, a = 0.8): multiple scattering matters.
    const std::string dust = "density_scale = 6.0\nalbedo = 0.8\ng = 0.6";
    const Scene single = sceneFromText(sphereScene(file, dust, kCentralStar, 32));
    Scene multiple = single;
    multiple.nebulae[0].dust.multipleScattering = true;
    const HdrImage ss = renderHdr(single);
    const HdrImage ms = renderHdr(multiple);

    SceneRenderer reader(single, testTableSource());  // for the uploaded density grid
    const VolumeLevel& level = reader.built().nebulae[0].volume->finest();
    PathTracerVolume volume;
    volume.medium = gridMedium(DensityGridView{level.density.nx(), level.density.ny(),
                                               level.density.nz(), level.density.values().data()});
    volume.worldFromTexture = worldFromTexture(single.nebulae[0]);
    volume.sizePc = single.nebulae[0].sizePc;
    volume.optics = reflectionOptics(single.nebulae[0]);
    volume.stars = illuminatingStars(single.nebulae[0]);
    PathTracerOptions options;
    options.samplesPerPixel = 512;
    options.seed = 7;
    std::vector<float> standardError;
    const HdrImage truth = renderPathTraced(volume, sceneCamera(single), options, &standardError);
    PathTracerOptions once = options;
    once.maxOrder = 1;
    const HdrImage truthSingle = renderPathTraced(volume, sceneCamera(single), once);
    std::cout << "[ReflectionOptics] path tracer single scattering V " << imageSum(truthSingle).g
              << "\n";

    // Compared as centre-to-edge profiles (rings of the impact parameter, all bands): a
    // ring averages ~40 pixels, so the path tracer's noise is far below the differences.
    constexpr int kRings = 8;
    const PinholeCamera camera = sceneCamera(single);
    const glm::dvec3 eyeTex = textureFromWorld(single, camera.eye);
    glm::dvec3 ringTruth[kRings] = {}, ringSs[kRings] = {}, ringMs[kRings] = {},
               ringVar[kRings] = {};
    for (int row = 0; row < truth.height; ++row)
        for (int x = 0; x < truth.width; ++x) {
            const glm::dvec3 d = pixelRayDirection(camera, x + 0.5, truth.height - 1 - row + 0.5);
            const glm::dvec3 toCentre = glm::dvec3(0.5) - eyeTex;
            const double along = glm::dot(toCentre, d);
            const double b = std::sqrt(std::max(0.0, glm::dot(toCentre, toCentre) - along * along));
            const int ring = int(b / kSphereRadius * kRings);
            if (ring >= kRings) continue;
            ringTruth[ring] += truth.pixel(x, row);
            ringSs[ring] += ss.pixel(x, row);
            ringMs[ring] += ms.pixel(x, row);
            const size_t i = (size_t(row) * truth.width + x) * 3;
            for (int c = 0; c < 3; ++c)
                ringVar[ring][c] += double(standardError[i + c]) * standardError[i + c];
        }
    double eSs = 0.0, eMs = 0.0, ref = 0.0, noise = 0.0;
    for (int r = 0; r < kRings; ++r) {
        const glm::dvec3 t = ringTruth[r], a = ringSs[r] - t, m = ringMs[r] - t;
        eSs += glm::dot(a, a);
        eMs += glm::dot(m, m);
        ref += glm::dot(t, t);
        noise += ringVar[r].x + ringVar[r].y + ringVar[r].z;
    }
    const double errorSingle = std::sqrt(eSs / ref), errorMultiple = std::sqrt(eMs / ref);
    const double truthNoise = std::sqrt(noise / ref);
    const glm::dvec3 sumT = imageSum(truth), sumS = imageSum(ss), sumM = imageSum(ms);
    std::cout << "[ReflectionOptics] vs path tracer (" << options.samplesPerPixel
              << " paths/pixel, profile noise " << truthNoise << "): single scattering "
              << errorSingle << ", with multiple scattering " << errorMultiple
              << "; total light V: truth " << sumT.g << ", single " << sumS.g << ", multiple "
              << sumM.g << "\n";
    // The criterion. The path tracer's own noise is stated and must be well below
    // the difference, or the comparison would mean nothing.
    EXPECT_LT(errorMultiple, errorSingle);
    EXPECT_LT(truthNoise, 0.5 * (errorSingle - errorMultiple));
}

}  // namespace
}  // namespace nebula::test
