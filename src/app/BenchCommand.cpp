// `nebula bench`: median frame time of one generated nebula ray-cast at a given size, steps and
// resolution. tools/bench runs it beside VTK's GPU ray caster on the same volume. With --stars the
// whole catalogue is drawn too (every star, attenuated by the nebula); --no-nebula leaves the
// nebula out, so the star pass and the nebula pass can be timed apart. --optics picks the
// nebula's light: the reflection/emission model with single scattering (default) or with the
// multi-resolution multiple scattering, or the emission-absorption model. Each frame is timed
// with glFinish; scene set-up (illumination, tables) is timed apart as setup_ms. With --play a
// scene's clock runs (frame i at the clock's time of frame i) and time-evolving nebulae stream
// their steps as an interactive viewer would, never waiting: the worst frame, the frames that
// had to hold an older step and the GPU bytes resident per nebula are reported too. A scene is
// drawn as an interactive viewer draws it (nothing waits for data); with [lod] what the
// full-resolution residency loaded and dropped is reported; --dolly moves the camera in.

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <glm/common.hpp>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "app/Commands.h"
#include "app/EglContext.h"
#include "app/ExitCodes.h"
#include "physics/extinction.h"
#include "physics/star_transmittance.h"
#include "render/core/SceneRenderer.h"
#include "scene/CameraPath.h"
#include "scene/SceneLoader.h"

namespace nebula {

namespace {

struct BenchOptions {
    int size = 512;
    int steps = 128;
    int resolution = 128;
    int frames = 30;
    int warmup = 3;
    int height = 0;     // 0: square (size x size)
    std::string stars;  // star catalogue drawn with every star; "" none
    bool noNebula = false;
    std::string dumpVolume;         // raw float32 density, x fastest, for the VTK peer
    std::string optics = "single";  // single | multiple | emission-absorption
    bool timeIllumination = false;  // also time the star-transmittance sweep of the volume
    std::string scene;              // a scene file instead of the generated bench nebula
    double orbitDegPerFrame = 0.0;  // the camera orbits look_at by this much each frame
    double dolly = 0.0;             // the camera moves this fraction of the way to look_at
    bool play = false;              // run the scene clock, streaming time steps
    bool playExact = false;         // run it with each frame's steps resident first (untimed)
    double paceMs = 0.0;            // each frame starts at least this long after the last
    bool sizeGiven = false;
};

// The benchmark view: a 10 pc nebula at the origin seen from -y at 22 pc through a 30 degree
// field of view, so the cube covers most of the image. tools/vtk_peer.py uses the same numbers.
Scene benchScene(const BenchOptions& options)
{
    Scene scene;
    scene.sourcePath = "<bench>";
    scene.render.width = options.size;
    scene.render.height = options.height > 0 ? options.height : options.size;
    scene.render.steps = options.steps;
    scene.render.jitter = true;
    scene.camera.position = {0.0, -22.0, 0.0};
    scene.camera.lookAt = {0.0, 0.0, 0.0};
    scene.camera.up = {0.0, 0.0, 1.0};
    scene.camera.fovDegrees = 30.0;
    NebulaSettings nebula;
    nebula.name = "bench";
    nebula.sizePc = 10.0;
    nebula.generator.resolution = options.resolution;
    if (options.optics == "emission-absorption")
        nebula.opticsModel = OpticsModel::EmissionAbsorption;
    nebula.dust.multipleScattering = options.optics == "multiple";
    if (!options.noNebula) scene.nebulae.push_back(nebula);
    if (!options.stars.empty()) {
        scene.stars.present = true;
        scene.stars.catalog = options.stars;
        scene.stars.magLimit = 30.0;  // all of it
    }
    return scene;
}

double processCpuMs()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

uint64_t residentBytes()
{
    std::ifstream statm("/proc/self/statm");
    uint64_t pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * uint64_t(sysconf(_SC_PAGESIZE));
}

uint64_t peakResidentBytes()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return uint64_t(usage.ru_maxrss) * 1024;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

double percentile(std::vector<double> v, double p)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, size_t(p * (v.size() - 1) + 0.5))];
}

int runBench(const BenchOptions& options)
{
    if (options.size < 16 || options.size > 16384 || options.steps < 1 || options.steps > 4096 ||
        options.frames < 1 || options.warmup < 0 || options.height < 0 || options.height > 16384 ||
        (options.noNebula && !options.dumpVolume.empty()) ||
        (!options.scene.empty() && (options.noNebula || !options.dumpVolume.empty())) ||
        (options.optics != "single" && options.optics != "multiple" &&
         options.optics != "emission-absorption")) {
        std::cerr << "nebula bench: need size 16..16384, steps 1..4096, frames >= 1, warmup >= 0, "
                     "--optics single, multiple or emission-absorption\n";
        return kExitBadInput;
    }
    std::string glError;
    std::unique_ptr<EglContext> context = EglContext::create(glError);
    if (!context) {
        std::cerr << "nebula bench: " << glError << "\n";
        return kExitInternal;
    }
    try {
        Scene scene = benchScene(options);
        if (!options.scene.empty()) {
            SceneLoadResult load = loadSceneFile(options.scene);
            if (!load.ok()) throw InputError(load.errors.front().format());
            scene = load.scene;
            if (options.sizeGiven) {
                scene.render.width = options.size;
                scene.render.height = options.height > 0 ? options.height : options.size;
            }
        }
        // Frame i of an orbit of orbitDegPerFrame a frame (frame 0 when standing still).
        const int totalFrames = options.warmup + options.frames;
        scene.animation.frames = totalFrames;
        scene.animation.orbitDegrees = options.orbitDegPerFrame * totalFrames;
        using Clock = std::chrono::steady_clock;
        const auto setupStart = Clock::now();
        SceneRenderer renderer(scene);
        const double setupMs =
            std::chrono::duration<double, std::milli>(Clock::now() - setupStart).count();
        if (!options.stars.empty())
            std::printf("stars: %u\n", renderer.built().starFields.front()->starCount());
        if (!options.dumpVolume.empty()) {
            const auto& density =
                renderer.built().nebulae.front().volume->finest().density.values();
            std::ofstream out(options.dumpVolume, std::ios::binary);
            out.write(reinterpret_cast<const char*>(density.data()),
                      density.size() * sizeof(float));
            if (!out) throw InputError("cannot write " + options.dumpVolume);
        }
        if (options.play && options.playExact)
            throw InputError("--play and --play-exact: one or the other");
        if (options.play || options.playExact) {
            if (options.scene.empty()) throw InputError("--play needs --scene FILE");
            if (renderer.playback().empty())
                throw InputError("--play: no nebula of " + options.scene + " has time steps");
        }
        if (!(options.dolly >= 0.0 && options.dolly < 1.0))
            throw InputError("--dolly: expected a fraction from 0 to below 1");
        // A scene is timed as an interactive viewer draws it: nothing waits for data (time
        // steps, full resolution) but --play-exact's time steps.
        if (!options.scene.empty()) renderer.setExactTime(options.playExact);
        std::vector<double> times;
        std::vector<double> cpuTimes;  // the process's CPU time per frame, all threads
        double firstFrame = 0.0;
        for (int i = 0; i < options.warmup + options.frames; ++i) {
            // --play-exact: the frame's steps read, lit and uploaded before the clock starts, so
            // the time is the frame's with its data in place: the static reference of streaming.
            if (options.playExact) {
                renderer.playback().setClockTime(renderer.playback().clockTimeAtFrame(i), true);
                renderer.renderFrame(i);  // the upload of what was just made resident
            }
            const int frame =
                options.orbitDegPerFrame != 0.0 || options.play || options.playExact ? i : 0;
            CameraPose camera = cameraPoseAtFrame(scene, frame);
            camera.eye = glm::mix(camera.eye, camera.lookAt,
                                  options.dolly * i / std::max(1, totalFrames - 1));
            const auto start = Clock::now();
            const double cpuStart = processCpuMs();
            renderer.renderFrame(frame, camera);
            const double ms =
                std::chrono::duration<double, std::milli>(Clock::now() - start).count();
            const double cpuMs = processCpuMs() - cpuStart;
            if (i == 0) firstFrame = ms;
            if (i >= options.warmup) {
                times.push_back(ms);
                cpuTimes.push_back(cpuMs);
            }
            // A presentation rate (a dome recorder, a display's refresh): the rest of the period is
            // idle, time the background work (streaming) can use. Not counted in the frame time.
            if (options.paceMs > ms)
                std::this_thread::sleep_for(
                    std::chrono::duration<double, std::milli>(options.paceMs - ms));
        }
        std::printf("renderer: %s\n", context->description().c_str());
        if (options.scene.empty())
            std::printf(
                "workload: %d^3 volume, %dx%d, %d steps per edge, optics %s, %d frames after "
                "%d warm-up\n",
                options.resolution, scene.render.width, scene.render.height, options.steps,
                options.optics.c_str(), options.frames, options.warmup);
        else
            std::printf(
                "workload: %s, %zu nebulae, %dx%d, %d steps per edge, orbit %g deg/frame, "
                "dolly %g, %d frames after %d warm-up\n",
                options.scene.c_str(), scene.nebulae.size(), scene.render.width,
                scene.render.height, scene.render.steps, options.orbitDegPerFrame, options.dolly,
                options.frames, options.warmup);
        std::printf("setup_ms %.2f\n", setupMs);
        if (options.timeIllumination && !scene.nebulae.empty()) {
            // The sweep the renderer runs when a star or the dust changes (one star, 3 bands,
            // every core), on the bench volume's finest level.
            const GridF& d = renderer.built().nebulae.front().volume->finest().density;
            const DensityGridView view{d.nx(), d.ny(), d.nz(), d.values().data()};
            std::vector<double> sweeps;
            for (int i = 0; i < 3; ++i) {
                const auto start = Clock::now();
                const StarTransmittanceField field = computeStarTransmittance(
                    view, glm::dvec3(0.5), 4.0, 0.6, relativeExtinctionRgb());
                sweeps.push_back(
                    std::chrono::duration<double, std::milli>(Clock::now() - start).count());
                if (field.opticalDepthV.empty()) throw std::runtime_error("empty illumination");
            }
            std::printf("illumination_ms %.2f (median of 3; %d^3, 1 star, 3 bands, %u threads)\n",
                        median(sweeps), d.nx(), std::thread::hardware_concurrency());
        }
        std::printf("first_frame_ms %.2f\n", firstFrame);
        std::printf("median_ms %.2f\n", median(times));
        std::printf("p95_ms %.2f\n", percentile(times, 0.95));
        std::printf("min_ms %.2f\n", *std::min_element(times.begin(), times.end()));
        std::printf("max_ms %.2f\n", *std::max_element(times.begin(), times.end()));
        std::printf("median_cpu_ms %.2f (all threads of the process; llvmpipe's included)\n",
                    median(cpuTimes));
        std::printf("resident_mib %.1f, peak_resident_mib %.1f (the whole process)\n",
                    double(residentBytes()) / 1048576.0, double(peakResidentBytes()) / 1048576.0);
        if (const StarOctreeField* octree = renderer.built().starOctree.get()) {
            const StarOctreeStreamStats s = octree->stats();
            std::printf(
                "star_octree: %zu stars in %zu nodes, budget_mib %.1f, admitted_mib %.1f, "
                "peak_admitted_mib %.1f, resident_stars %llu, resident_nodes %llu, drawn_nodes "
                "%llu, "
                "wanted_nodes %u, "
                "over_budget_nodes %u, loads %llu, evictions %llu, failures %llu\n",
                size_t(octree->file().starCount()), octree->file().nodes().size(),
                double(s.budgetBytes) / 1048576.0, double(s.admittedBytes) / 1048576.0,
                double(s.peakAdmittedBytes) / 1048576.0, (unsigned long long)s.residentStars,
                (unsigned long long)octree->residentNodes(),
                (unsigned long long)octree->drawnNodes(), s.wantedNodes, s.overBudgetNodes,
                (unsigned long long)s.loads, (unsigned long long)s.evictions,
                (unsigned long long)s.failures);
        } else if (!renderer.built().starFields.empty()) {
            std::printf("star_fields: %u stars drawn\n",
                        renderer.built().starFields.front()->starCount());
        }
        if (const FullResolutionResidency* residency = renderer.residency()) {
            const ResidencyStats& r = residency->stats();
            std::printf(
                "full_resolution: budget_bytes %zu, resident_bytes %zu, peak_bytes %zu, "
                "resident %d, loads %d, drops %d, coarse_frames %d\n",
                residency->budgetBytes(), r.residentBytes, r.peakResidentBytes, r.resident, r.loads,
                r.drops, r.coarseFrames);
        }
        if (!renderer.playback().empty()) {
            const ScenePlayback& playback = renderer.playback();
            std::printf("clock: %.4g .. %.4g Myr over frames 0..%d\n", playback.clockTimeAtFrame(0),
                        playback.clockTimeAtFrame(totalFrames - 1), totalFrames - 1);
            for (const auto& nebula : playback.nebulae()) {
                const PlaybackStats& stats = nebula->stats();
                std::printf(
                    "playback %s: %zu steps of %d^3, resident_gpu_bytes %zu, steps_prepared "
                    "%d, steps_uploaded %d, frames_held %d of %d\n",
                    nebula->source().name.c_str(), nebula->source().timesMyr.size(),
                    nebula->source().resolution, stats.residentBytes, nebula->stepsPrepared(),
                    stats.stepsUploaded, stats.framesHeld, stats.framesShown);
                if (!nebula->error().empty())
                    std::printf("playback error: %s\n", nebula->error().c_str());
            }
            std::printf("upload_budget_bytes_per_frame %zu\n",
                        playback.uploader()->bytesPerFrame());
        }
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula bench: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "nebula bench: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exitCode)
{
    auto options = std::make_shared<BenchOptions>();
    CLI::App* cmd = app.add_subcommand("bench", "Time the nebula ray caster (median frame time)");
    cmd->add_option("--size", options->size, "Square image size in pixels")->capture_default_str();
    cmd->add_option("--steps", options->steps, "Ray segments per volume edge")
        ->capture_default_str();
    cmd->add_option("--resolution", options->resolution, "Volume resolution (power of two)")
        ->capture_default_str();
    cmd->add_option("--frames", options->frames, "Timed frames")->capture_default_str();
    cmd->add_option("--warmup", options->warmup, "Untimed frames first")->capture_default_str();
    cmd->add_option("--height", options->height, "Image height in pixels (0: square)")
        ->capture_default_str();
    cmd->add_option("--stars", options->stars, "Also draw every star of this catalogue");
    cmd->add_flag("--no-nebula", options->noNebula, "Leave the nebula out (time the stars alone)");
    cmd->add_option("--scene", options->scene,
                    "Time this scene file instead of the generated nebula (its own size unless "
                    "--size is given)");
    cmd->add_option("--orbit-deg", options->orbitDegPerFrame,
                    "Orbit the camera about look_at by this many degrees every frame (0: still)")
        ->capture_default_str();
    cmd->add_option("--dolly", options->dolly,
                    "Move the camera toward look_at over the frames, ending this fraction of the "
                    "way there (with --scene: nebulae come near, switch to full and load)")
        ->capture_default_str();
    cmd->add_flag("--play", options->play,
                  "Run the scene's clock, one frame a frame, streaming time steps without waiting "
                  "(with --scene)");
    cmd->add_flag("--play-exact", options->playExact,
                  "Run the scene's clock with every frame's steps in place before it is timed "
                  "(the reference --play is compared with)");
    cmd->add_option("--pace-ms", options->paceMs,
                    "Start frames at most every this many ms (an output rate; idle time left to "
                    "background work); frame times exclude the wait")
        ->capture_default_str();
    cmd->add_flag("--time-illumination", options->timeIllumination,
                  "Also time the illumination sweep of the volume for one star");
    cmd->add_option("--optics", options->optics,
                    "single: reflection/emission, single scattering; multiple: with the "
                    "multi-resolution multiple scattering; emission-absorption: the simple model")
        ->capture_default_str();
    cmd->add_option("--dump-volume", options->dumpVolume,
                    "Also write the density as raw float32 (x fastest) for a peer renderer");
    CLI::Option* sizeOption = cmd->get_option("--size");
    cmd->callback([options, sizeOption, &exitCode] {
        options->sizeGiven = sizeOption->count() > 0;
        exitCode = runBench(*options);
    });
}

}  // namespace nebula
