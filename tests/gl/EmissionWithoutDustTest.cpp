// Gas that glows where there is no dust: a ray that meets emission but no density keeps its
// transmittance at 1 and writes alpha 0, and OSG's default state discards fragments of alpha 0
// (its alpha test). Found on a volume reconstructed from M42's photograph: every column whose
// light the fit gave to the lines alone was black in the render. Both optics models.

#include <gtest/gtest.h>

#include <string>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "data/NebulaFile.h"
#include "physics/reflection_optics.h"

namespace nebula::test {
namespace {

constexpr int kN = 32;
constexpr double kRadius = 0.3;  // cube edges: a sphere of uniform emission 1, no dust

std::string writeEmissionOnlySphere()
{
    NebulaVolume volume;
    VolumeLevel level;
    level.density = GridF(kN, kN, kN, 0.0f);
    level.emission = GridF(kN, kN, kN, 0.0f);
    for (int z = 0; z < kN; ++z)
        for (int y = 0; y < kN; ++y)
            for (int x = 0; x < kN; ++x) {
                const double dx = (x + 0.5) / kN - 0.5, dy = (y + 0.5) / kN - 0.5,
                             dz = (z + 0.5) / kN - 0.5;
                if (dx * dx + dy * dy + dz * dz < kRadius * kRadius) level.emission.at(x, y, z) = 1;
            }
    volume.levels.push_back(std::move(level));
    buildMipPyramid(volume);
    const std::string path = outputPath("emission_only_sphere.h5");
    writeNebulaFile(path, volume, "nebula gl tests", "emission without dust");
    return path;
}

std::string sceneText(const std::string& model)
{
    return "[render]\nwidth = 33\nheight = 33\nsteps = 256\njitter = false\n"
           "[camera]\nposition = [0.0, -200.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 1.0\n"
           "[[nebula]]\nname = \"glow\"\nsize_pc = 1.0\ndata = \"emission_only_sphere.h5\"\n"
           "optics_model = \"" +
           model + "\"\n" +
           (model == "emission_absorption"
                ? "[nebula.optics]\nemission_strength = 1.0\nemission_color = [1.0, 1.0, 1.0]\n"
                  "dust_color = [0.0, 0.0, 0.0]\n"
                : "[nebula.emission]\nhalpha_strength = 1.0\n"
                  // The default star would be drawn as a sprite on the centre pixel.
                  "[[nebula.star]]\nvisible = false\n");
}

TEST(EmissionWithoutDust, IsDrawnInBothOpticsModels)
{
    writeEmissionOnlySphere();
    for (const std::string model : {"emission_absorption", "reflection_emission"}) {
        const HdrImage image = renderHdr(sceneFromText(sceneText(model)));
        // The centre ray runs along y between four columns of voxels (x and z at a voxel
        // boundary), all alike: its emission is 1 over the voxels whose centres lie inside
        // the sphere, plus half a voxel of trilinear ramp at each end, less half a voxel of
        // ramp inside: the count of those voxels over N (20 of 32: 0.625 cube edges). The
        // unit is per cube edge of path (docs/optics.md), so that times the line's colour.
        // 1 %: 256 segments a cube edge put the ramps' midpoint samples within 1/256 edge.
        int inside = 0;
        for (int k = 0; k < kN; ++k) {
            const double c = (k + 0.5) / kN - 0.5, off = 0.5 / kN;
            inside += c * c + 2.0 * off * off < kRadius * kRadius;
        }
        const double path = double(inside) / kN;
        const glm::dvec3 colour =
            model == "emission_absorption" ? glm::dvec3(1.0) : ReflectionEmissionOptics{}.haColor;
        const size_t centre = (size_t(16) * 33 + 16) * 4;
        for (int b = 0; b < 3; ++b)
            EXPECT_NEAR(image.rgba[centre + b], path * colour[b], 0.01 * path * colour[b])
                << model << ", band " << b << ": emission without dust was not drawn";
    }
}

}  // namespace
}  // namespace nebula::test
