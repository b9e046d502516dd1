#pragma once
// Shared by the reflection/emission GL tests: small Monte-Carlo tables made in memory (the
// renderer's own cache would cost ~10 s a table), nebula files of analytic volumes, scenes
// from text, and the CPU references on exactly what was uploaded.

#include <memory>
#include <string>

#include "GlTestSupport.h"
#include "physics/reference_integrator.h"
#include "render/core/SceneRenderer.h"
#include "scene/Scene.h"

namespace nebula::test {

// 32 log rows over 1e-3 .. 10, 90 columns, 2^17 photons a row, seed 1: ~1 % MC noise per
// entry, enough for the bounds below and ~1 s to make. Cached per (albedo, g) in the process.
ScatteringTableSource testTableSource();

// Writes a nebula file (levels n .. 16) of density rho(uvw) and no emission.
template <class Density>
std::string writeAnalyticNebula(const std::string& fileName, int n, Density rho);
void writeNebulaLevel(const std::string& path, const GridF& density);

// The homogeneous sphere of the optics tests: density 1 within kSphereRadius (cube edges) of
// the cube's centre, 0 outside.
constexpr double kSphereRadius = 0.35;
double sphereDensity(double u, double v, double w);

// Loads scene text (asserting it is valid); relative paths resolve against the test output
// folder, where writeAnalyticNebula puts its files.
Scene sceneFromText(const std::string& text);

// The pinhole camera of a scene's first frame.
PinholeCamera sceneCamera(const Scene& scene);

// Renders the scene's first frame with the test tables; HDR.
HdrImage renderHdr(const Scene& scene);

template <class Density>
std::string writeAnalyticNebula(const std::string& fileName, int n, Density rho)
{
    GridF grid(n, n, n, 0.0f);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                grid.at(x, y, z) = float(rho((x + 0.5) / n, (y + 0.5) / n, (z + 0.5) / n));
    const std::string path = outputPath(fileName);
    writeNebulaLevel(path, grid);
    return path;
}

}  // namespace nebula::test
