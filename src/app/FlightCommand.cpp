// `nebula flight export SCENE -o camera.csv`: the camera of every frame of a scene's animation
// (its [flight], a played-back camera file, or the [animation] orbit) as a per-frame camera file
// (scene/CameraPathFile.h), which a scene's [flight] camera_file plays back bitwise the same.

#include <iostream>
#include <memory>

#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "data/TemporaryFiles.h"
#include "scene/CameraPath.h"
#include "scene/CameraPathFile.h"
#include "scene/SceneLoader.h"

namespace nebula {

namespace {

struct FlightExportOptions {
    std::string scenePath;
    std::string output;
};

int runFlightExport(const FlightExportOptions& options)
{
    SceneLoadResult loaded = loadSceneFile(options.scenePath);
    if (!loaded.ok()) {
        for (const SceneError& error : loaded.errors) std::cerr << error.format() << "\n";
        return kExitBadInput;
    }
    const Scene& scene = loaded.scene;
    try {
        const SceneCamera camera(scene);
        std::vector<CameraSample> samples;
        samples.reserve(size_t(scene.animation.frames));
        for (int frame = 0; frame < scene.animation.frames; ++frame) {
            const FrameView view = camera.at(frame);
            CameraSample sample;
            sample.timeSeconds = view.timeSeconds;
            sample.eye = view.pose.eye;
            sample.forward = view.forward;
            sample.up = view.up;
            sample.fovDegrees = view.fovDegrees;
            sample.exposureStops = view.exposureStops.value_or(scene.render.exposure);
            // Only where the flight keys it: without, playback keeps the [overlay] as written.
            sample.overlayOpacity = view.overlayOpacity;
            samples.push_back(sample);
        }
        const std::string text = cameraPathText(
            samples, "camera of " + options.scenePath + ", " + std::to_string(samples.size()) +
                         " frame(s) at " + std::to_string(scene.animation.framesPerSecond) +
                         " frames/s");
        writeTextAtomically(options.output, text);
        std::cerr << "[flight] wrote " << samples.size() << " camera(s) to " << options.output
                  << "\n";
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula flight export: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {
        std::cerr << "nebula flight export: " << options.scenePath << ": " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "nebula flight export: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addFlightCommand(CLI::App& app, int& exitCode)
{
    CLI::App* flight =
        app.add_subcommand("flight", "Camera flights: export a scene's per-frame camera");
    flight->require_subcommand(1);
    auto options = std::make_shared<FlightExportOptions>();
    CLI::App* exportCmd = flight->add_subcommand(
        "export",
        "Write the camera of every frame (flight, camera file or orbit) as a CSV file that "
        "[flight] camera_file plays back");
    exportCmd->add_option("scene", options->scenePath, "Scene file (TOML)")->required();
    exportCmd->add_option("--out,-o", options->output, "CSV file to write")->required();
    exportCmd->callback([options, &exitCode] { exitCode = runFlightExport(*options); });
}

}  // namespace nebula
