#include "ReflectionTestSupport.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <mutex>

#include "data/NebulaFile.h"
#include "data/ScatteringTableFile.h"
#include "scene/CameraPath.h"
#include "scene/SceneLoader.h"

namespace nebula::test {

ScatteringTableSource testTableSource()
{
    return [](double albedo, double g, const std::string&) {
        static std::mutex mutex;
        static std::map<std::pair<double, double>, std::shared_ptr<const ScatteringTable>> tables;
        std::lock_guard<std::mutex> lock(mutex);
        auto& slot = tables[{albedo, g}];
        if (!slot) {
            ScatteringTableParams p;
            p.albedo = albedo;
            p.g = g;
            p.tauBins = 32;
            p.thetaBins = 90;
            p.photonsPerTau = uint64_t(1) << 17;
            // Through the table file, as every table the renderer uses: what the tests check is
            // what `nebula render` draws from its cache (a table that skipped the file once
            // hid a renderer that read half of it).
            char name[96];
            std::snprintf(name, sizeof name, "test-table-a%.6f-g%+.6f.exr", albedo, g);
            writeScatteringTableExr(outputPath(name), buildScatteringTable(p));
            slot =
                std::make_shared<const ScatteringTable>(readScatteringTableExr(outputPath(name)));
        }
        return slot;
    };
}

void writeNebulaLevel(const std::string& path, const GridF& density)
{
    NebulaVolume volume;
    VolumeLevel level;
    level.density = density;
    level.emission = GridF(density.nx(), density.ny(), density.nz(), 0.0f);
    volume.levels.push_back(std::move(level));
    buildMipPyramid(volume);
    writeNebulaFile(path, volume, "nebula gl tests", "analytic test volume");
}

double sphereDensity(double u, double v, double w)
{
    const double dx = u - 0.5, dy = v - 0.5, dz = w - 0.5;
    return dx * dx + dy * dy + dz * dz < kSphereRadius * kSphereRadius ? 1.0 : 0.0;
}

Scene sceneFromText(const std::string& text)
{
    SceneLoadResult result = loadSceneString(text, outputPath("scene.toml"));
    for (const SceneError& e : result.errors) ADD_FAILURE() << e.format();
    result.scene.baseDirectory = outputPath("");
    return result.scene;
}

PinholeCamera sceneCamera(const Scene& scene)
{
    const CameraPose pose = cameraPoseAtFrame(scene, 0);
    PinholeCamera camera;
    camera.eye = pose.eye;
    camera.forward = pose.forward();
    camera.up = pose.trueUp();
    camera.fovYDegrees = scene.camera.fovDegrees;
    camera.width = scene.render.width;
    camera.height = scene.render.height;
    return camera;
}

HdrImage renderHdr(const Scene& scene)
{
    SceneRenderer renderer(scene, testTableSource());
    return renderer.render(0).hdr;
}

}  // namespace nebula::test
