// `nebula render SCENE`: renders a scene file's frames headless into PNG and/or EXR files.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/CommandLine.h"
#include "app/Commands.h"
#include "app/EglContext.h"
#include "app/ExitCodes.h"
#include "app/ExrCamera.h"
#include "app/FrameFiles.h"
#include "app/FrameRangeLock.h"
#include "app/HistogramCsv.h"
#include "app/ImageWriter.h"
#include "app/ProgressLine.h"
#include "app/RenderManifest.h"
#include "app/StereoFrames.h"
#include "app/VideoEncoder.h"
#include "data/MemoryBudget.h"
#include "data/TemporaryFiles.h"
#include "data/TextHash.h"
#include "render/core/HistogramCache.h"
#include "render/core/SceneRenderer.h"
#include "scene/SceneLoader.h"

namespace nebula {

namespace {

struct RenderOptions {
    std::string scenePath;
    std::string outDir = "out";
    std::string size;    // "WxH", empty: the scene's
    std::string frames;  // "A-B" or "N", empty: all
    std::string formats = "png,exr";
    int steps = 0;
    bool stepsGiven = false;
    bool quiet = false;
    std::string histogramCsv;       // --histogram: "" writes none
    std::optional<double> timeMyr;  // --time: every frame at this clock time
    bool resume = false;            // skip the frames already complete in outDir
    bool alpha = false;             // RGBA PNGs instead of RGB
    std::string video;              // --video: encode the range's PNGs into this file
    std::string videoCodec = "h264";
    std::string frameStats;  // --frame-stats: per-frame times and LOD figures as CSV
    std::string projection;  // --projection: overrides [camera] projection
    std::string stereo;      // --stereo: overrides [camera] stereo
};

struct FrameRange {
    int first = 0;
    int last = 0;  // inclusive
};

void applySize(const std::string& text, RenderSettings& render)
{
    std::smatch m;
    if (!std::regex_match(text, m, std::regex(R"((\d{1,6})[xX](\d{1,6}))")))
        throw InputError("--size: expected WIDTHxHEIGHT such as 512x512, got '" + text + "'");
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w < 16 || h < 16 || w > 16384 || h > 16384)
        throw InputError("--size: width and height must be in 16..16384, got " + text);
    render.width = w;
    render.height = h;
}

// --projection: as [camera] projection; orthographic needs the scene's ortho_height_pc.
void applyProjection(const std::string& name, CameraSettings& camera)
{
    if (name != "perspective" && name != "orthographic" && name != "fisheye" &&
        name != "equirectangular")
        throw InputError(
            "--projection: expected perspective, orthographic, fisheye or "
            "equirectangular, got '" +
            name + "'");
    if (name == "orthographic" && !(camera.orthoHeightPc > 0.0))
        throw InputError("--projection: orthographic needs [camera] ortho_height_pc in the scene");
    camera.projection = name;
}

// --stereo: as [camera] stereo; after --projection, so the pair is checked against the
// projection the render uses.
void applyStereo(const std::string& name, CameraSettings& camera)
{
    if (!name.empty()) {
        try {
            stereoLayoutOf(name);  // the one list of layouts (scene/Stereo.h)
        } catch (const std::invalid_argument&) {
            throw InputError("--stereo: expected off, side_by_side, top_bottom or separate, got '" +
                             name + "'");
        }
        camera.stereo = name;
    }
    if (camera.stereo != "off" && camera.projection != "perspective" &&
        camera.projection != "equirectangular")
        throw InputError("stereo = \"" + camera.stereo +
                         "\" needs the perspective or the equirectangular "
                         "projection (omni-directional stereo), got " +
                         camera.projection);
}

FrameRange parseFrames(const std::string& text, int frameCount)
{
    FrameRange range{0, frameCount - 1};
    if (text.empty()) return range;
    std::smatch m;
    if (std::regex_match(text, m, std::regex(R"((\d{1,9}))"))) {
        range.first = range.last = std::stoi(m[1]);
    } else if (std::regex_match(text, m, std::regex(R"((\d{1,9})-(\d{1,9}))"))) {
        range.first = std::stoi(m[1]);
        range.last = std::stoi(m[2]);
    } else {
        throw InputError("--frames: expected A-B or N (0-based frame numbers), got '" + text + "'");
    }
    if (range.first > range.last)
        throw InputError("--frames: first frame " + std::to_string(range.first) +
                         " is after last frame " + std::to_string(range.last));
    if (range.last >= frameCount)
        throw InputError("--frames: the scene has " + std::to_string(frameCount) +
                         " frame(s), numbered 0-" + std::to_string(frameCount - 1) + ", got " +
                         text);
    return range;
}

struct Formats {
    bool png = false;
    bool exr = false;
};

Formats parseFormats(const std::string& text)
{
    Formats formats;
    std::stringstream list(text);
    std::string item;
    while (std::getline(list, item, ',')) {
        if (item == "png")
            formats.png = true;
        else if (item == "exr")
            formats.exr = true;
        else
            throw InputError("--format: expected a list of png and exr, got '" + item + "'");
    }
    if (!formats.png && !formats.exr) throw InputError("--format: name at least one of png, exr");
    return formats;
}

// Fails before any rendering when the CSV could not be written afterwards.
void checkHistogramPath(const std::string& path)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError("--histogram: " + path + " is a folder; name a .csv file");
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    try {
        ensureWritableDirectory(parent.empty() ? "." : parent.string());
    } catch (const InputError& e) {
        throw InputError(std::string("--histogram: ") + e.what());
    }
}

// The frame buffers come from the scene (16384^2 is in range), so they are checked against the
// memory budget before the GL context allocates them. Per pixel: the RGBA32F render target, the
// post pass's RGBA32F and RGBA8 targets (software GL keeps them in RAM), the HDR and LDR
// read-backs and the PNG encoder's copy: 16 + 16 + 4 + 16 + 4 + 4, rounded up to 64.
void checkImageMemory(const std::string& scenePath, const RenderSettings& render, bool stereo)
{
    constexpr std::uint64_t kBytesPerPixel = 64;
    const double scale = std::max(1.0, render.resolutionScale);
    // A stereo pair holds both eyes' read-backs and the joined image: twice the pixels.
    const double eyes = stereo ? 2.0 : 1.0;
    const std::uint64_t pixels =
        std::uint64_t(double(render.width) * render.height * scale * scale * eyes);
    const std::string problem =
        memoryBudgetProblem(saturatingMultiply(pixels, kBytesPerPixel),
                            scenePath + ": a " + std::to_string(render.width) + "x" +
                                std::to_string(render.height) + " image");
    if (!problem.empty()) throw InputError(problem + "; render a smaller --size");
}

// What the pixels of this render depend on beyond the renderer itself (RenderManifest.h).
RenderManifest manifestOf(const RenderOptions& options, const Scene& scene)
{
    RenderManifest manifest;
    std::ifstream in(options.scenePath, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    manifest.set("scene_fnv1a", fnv1aHex(text.str()));
    manifest.set("size",
                 std::to_string(scene.render.width) + "x" + std::to_string(scene.render.height));
    manifest.set("steps", std::to_string(scene.render.steps));
    std::ostringstream time;
    time.precision(17);
    if (options.timeMyr) time << *options.timeMyr;
    manifest.set("time_myr", options.timeMyr ? time.str() : "scene clock");
    manifest.set("png_alpha", options.alpha ? "yes" : "no");
    manifest.set("stereo", scene.camera.stereo);
    return manifest;
}

// The frames of `range` whose files (every requested format) are not all complete yet; with
// `resume` false, every frame.
std::vector<int> framesToRender(const RenderOptions& options, const Formats& formats,
                                const std::string& stem, const FrameRange& range,
                                const Scene& scene)
{
    std::vector<int> frames;
    const std::vector<FrameOutput> outputs = frameOutputsOf(stem, scene);
    for (int frame = range.first; frame <= range.last; ++frame) {
        if (options.resume) {
            bool complete = true;
            for (const FrameOutput& o : outputs) {
                complete =
                    complete && (!formats.png ||
                                 pngFrameProblem(framePath(options.outDir, o.stem, frame, "png"),
                                                 o.width, o.height)
                                     .empty());
                complete =
                    complete && (!formats.exr ||
                                 exrFrameProblem(framePath(options.outDir, o.stem, frame, "exr"),
                                                 o.width, o.height)
                                     .empty());
            }
            if (complete) continue;
        }
        frames.push_back(frame);
    }
    return frames;
}

// With --resume, frames of another render in the folder are refused rather than mixed in.
// Returns the manifest of this render, which is written with its first frame (a render that
// fails before leaves the folder as it found it).
RenderManifest checkManifest(const RenderOptions& options, const std::string& stem,
                             const Scene& scene)
{
    const RenderManifest mine = manifestOf(options, scene);
    const std::string path = RenderManifest::pathFor(options.outDir, stem);
    RenderManifest theirs;
    if (!theirs.read(path)) return mine;
    const std::string differences = mine.differencesFrom(theirs);
    if (differences.empty()) return mine;
    if (options.resume)
        throw InputError("--resume: " + options.outDir + " holds frames of " + stem +
                         " from another render (" + differences +
                         "); render without --resume to replace them, or choose another --out");
    // This render's manifest replaces theirs, so frames of theirs outside this range would pass
    // for this render's under a later --resume: say so rather than let it happen silently.
    if (!options.quiet)
        std::cerr
            << "[render] warning: " << options.outDir << " held frames of " << stem
            << " from another render (" << differences
            << "); any outside this render's frames are still theirs, and a later --resume could "
               "take them for this render's\n";
    return mine;
}

ExrFrameInfo exrFrameInfo(const Scene& scene, int frame, const FrameView& view,
                          const RenderOptions& options, std::optional<double> clockMyr,
                          const SceneRenderer& renderer, const FrameOutput& output)
{
    const double aspect = double(scene.render.width) / scene.render.height;
    ExrFrameInfo info;
    info.worldToCamera = exrWorldToCamera(view.pose);
    info.projection = scene.camera.projection;
    const StereoLayout layout = stereoLayoutOf(scene.camera.stereo);
    if (layout != StereoLayout::Off) {
        // The scene's camera for a joined pair (no one matrix maps both halves), the eye's own
        // camera and off-axis frustum for a separate eye.
        const StereoRig rig = renderer.stereoRigOfFrame(frame);
        std::ostringstream stereo;
        stereo.precision(9);
        stereo << scene.camera.stereo << " separation_pc=" << rig.separationPc
               << " convergence_pc=" << rig.convergencePc;
        if (output.eye) stereo << (*output.eye == EyeSide::Left ? " eye=left" : " eye=right");
        info.stereo = stereo.str();
        if (output.eye && scene.camera.projection == "perspective") {
            const SceneRenderer::EyeView eye = renderer.eyeViewOfFrame(frame, *output.eye);
            info.worldToCamera = exrWorldToCamera(eye.pose);
            info.worldToNdc = exrWorldToNdc(eye.pose, view.fovDegrees, aspect, 0.0, eye.ndcShiftX);
        }
    } else if (scene.camera.projection == "perspective" || scene.camera.orthographic()) {
        info.worldToNdc =
            exrWorldToNdc(view.pose, view.fovDegrees, aspect,
                          scene.camera.orthographic() ? scene.camera.orthoHeightPc : 0.0);
    }
    info.frame = frame;
    info.framesPerSecond = scene.animation.framesPerSecond;
    info.timeSeconds = view.timeSeconds;
    info.clockMyr = clockMyr;
    info.exposureStops = renderer.lastExposureStops();
    info.scene = options.scenePath;
    info.command = currentCommandLine();
    return info;
}

// Renders `frames` (ascending) of the scene into outDir: the scene is set up once, then each
// frame is rendered, read back and written (temporary + rename) before the next.
int renderFrames(const RenderOptions& options, const Scene& scene, const Formats& formats,
                 const std::string& stem, const std::vector<int>& frames,
                 const RenderManifest& manifest, std::string& doing)
{
    std::string glError;
    std::unique_ptr<EglContext> context = EglContext::create(glError);
    if (!context) {
        std::cerr << "nebula render: " << glError << "\n";
        return kExitInternal;
    }
    if (!options.quiet) std::cerr << "[render] OpenGL: " << context->description() << "\n";

    const auto setupStart = std::chrono::steady_clock::now();
    // Set-up of a scene of thousands of nebulae takes a while: say how far it is, once it
    // has taken 2 s, at most once a second.
    std::unique_ptr<ProgressLine> setupProgress;
    auto lastReport = setupStart;
    SceneRenderer renderer(scene, {}, [&](size_t done, size_t total) {
        const auto now = std::chrono::steady_clock::now();
        if (options.quiet || now - setupStart < std::chrono::seconds(2) ||
            (setupProgress && now - lastReport < std::chrono::seconds(1) && done < total))
            return;
        if (!setupProgress)
            setupProgress = std::make_unique<ProgressLine>("render", int(total), false);
        setupProgress->update(int(done), "setting up nebulae");
        lastReport = now;
    });
    if (setupProgress)
        setupProgress->finish("set up " + std::to_string(scene.nebulae.size()) + " nebulae");
    renderer.setFixedClockTime(options.timeMyr);
    if (!options.quiet && !renderer.playback().empty()) {
        const ClockRange range = renderer.playback().clock().range();
        std::cerr << "[render] " << renderer.playback().nebulae().size()
                  << " time-evolving nebula(e); clock " << range.beginMyr << " .. " << range.endMyr
                  << " Myr\n";
    }
    if (!options.quiet)
        std::cerr
            << "[render] scene ready in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - setupStart).count()
            << " s (" << scene.nebulae.size() << " nebula(e))\n";

    ProgressLine progress("render", int(frames.size()), options.quiet, "frames");
    const StereoLayout layout = stereoLayoutOf(scene.camera.stereo);
    const std::vector<FrameOutput> outputs = frameOutputsOf(stem, scene);
    std::string lastWritten;
    HistogramCsv histogramCsv;
    HistogramCache& histogram = renderer.renderer().histogramCache();
    // Data for every frame; the normalisation range still changes only when asked.
    if (!options.histogramCsv.empty()) histogram.setMeasureEveryFrame(true);
    // One row per frame for benchmarks (tools/bench-flight): where a sequence's time goes.
    std::string stats =
        "frame,render_ms,write_ms,impostor_captures,full_resolution_resident_mib,exposure_stops\n";
    int done = 0;
    for (const int frame : frames) {
        doing = "rendering frame " + std::to_string(frame) + " of " + options.scenePath;
        const auto renderStart = std::chrono::steady_clock::now();
        // Read back: the frame is finished. A stereo pair is drawn eye by eye.
        std::vector<FrameImages> images;
        if (layout == StereoLayout::Off) {
            images.push_back(renderer.render(frame));
        } else {
            renderer.setStereoEye(EyeSide::Left);
            FrameImages left = renderer.render(frame);
            renderer.setStereoEye(EyeSide::Right);
            FrameImages right = renderer.render(frame);
            if (layout == StereoLayout::Separate) {
                images.push_back(std::move(left));
                images.push_back(std::move(right));
            } else {
                images.push_back(joinStereoPair(left, right, layout));
            }
        }
        const auto writeStart = std::chrono::steady_clock::now();
        if (!options.histogramCsv.empty())
            histogramCsv.addFrame(frame, histogram.histogram(), histogram.range());
        doing = "writing frame " + std::to_string(frame) + " of " + options.scenePath;
        if (done == 0) manifest.write(RenderManifest::pathFor(options.outDir, stem));
        for (size_t i = 0; i < outputs.size(); ++i) {
            const FrameOutput& output = outputs[i];
            if (formats.png)
                writePng(lastWritten = framePath(options.outDir, output.stem, frame, "png"),
                         images[i].ldr, options.alpha);
            if (formats.exr) {
                const ExrFrameInfo info =
                    exrFrameInfo(scene, frame, renderer.camera().at(frame), options,
                                 renderer.clockTimeOfFrame(frame), renderer, output);
                writeExr(lastWritten = framePath(options.outDir, output.stem, frame, "exr"),
                         images[i].hdr, &info);
            }
        }
        progress.update(++done, lastWritten);
        if (!options.frameStats.empty()) {
            const auto end = std::chrono::steady_clock::now();
            const double renderMs =
                std::chrono::duration<double, std::milli>(writeStart - renderStart).count();
            const double writeMs =
                std::chrono::duration<double, std::milli>(end - writeStart).count();
            const int captures =
                renderer.impostors() ? renderer.impostors()->lastFrame().captures : 0;
            const double residentMib = renderer.residency()
                                           ? renderer.residency()->stats().residentBytes / 1048576.0
                                           : 0.0;
            char row[192];
            std::snprintf(row, sizeof row, "%d,%.3f,%.3f,%d,%.3f,%.6f\n", frame, renderMs, writeMs,
                          captures, residentMib, renderer.lastExposureStops());
            stats += row;
        }
    }
    if (!options.frameStats.empty())
        writeAtomically(options.frameStats, [&](const std::string& tmp) {
            std::ofstream out(tmp);
            out << stats;
            out.close();
            if (!out) throw InputError("cannot write " + options.frameStats);
        });
    if (!options.histogramCsv.empty()) histogramCsv.write(options.histogramCsv);
    progress.finish("wrote " + std::to_string(frames.size()) + " frame(s) of " +
                    std::to_string(outputs[0].width) + "x" + std::to_string(outputs[0].height) +
                    (outputs.size() > 1 ? " per eye" : "") + " to " + options.outDir);
    return kExitOk;
}

int runRender(const RenderOptions& options)
{
    SceneLoadResult loaded = loadSceneFile(options.scenePath);
    if (!loaded.ok()) {
        for (const SceneError& error : loaded.errors) std::cerr << error.format() << "\n";
        return kExitBadInput;
    }
    Scene& scene = loaded.scene;
    // What the process was doing, for the one message std::bad_alloc gets.
    std::string doing = "setting up " + options.scenePath;
    try {
        if (!options.size.empty()) applySize(options.size, scene.render);
        if (!options.projection.empty()) applyProjection(options.projection, scene.camera);
        applyStereo(options.stereo, scene.camera);
        checkImageMemory(options.scenePath, scene.render, scene.camera.stereo != "off");
        if (options.stepsGiven) {
            if (options.steps < 1 || options.steps > 4096)
                throw InputError("--steps: expected 1..4096, got " + std::to_string(options.steps));
            scene.render.steps = options.steps;
        }
        if (options.timeMyr && !std::isfinite(*options.timeMyr))
            throw InputError("--time: expected a finite time in Myr");
        const FrameRange range = parseFrames(options.frames, scene.animation.frames);
        const Formats formats = parseFormats(options.formats);
        VideoRequest video;
        if (!options.video.empty()) {
            if (!formats.png)
                throw InputError("--video encodes the PNG frames: add png to --format");
            if (scene.camera.stereo == "separate")
                throw InputError(
                    "--video encodes one sequence; stereo = \"separate\" writes two: use "
                    "side_by_side or top_bottom for a stereo video");
            video.outputPath = options.video;
            video.codec = options.videoCodec;
            video.framesPerSecond = scene.animation.framesPerSecond;
            if (const std::string problem = videoRequestProblem(video); !problem.empty())
                throw InputError(problem);
        }
        ensureWritableDirectory(options.outDir);
        const std::string stem = std::filesystem::path(options.scenePath).stem().string();
        // Held until return: a second render of any of these frames into this folder is refused,
        // not interleaved; renders of other frames (a farm's tasks) go on beside it.
        const FrameRangeLock frameLock(options.outDir, stem, range.first, range.last);
        const RenderManifest manifest = checkManifest(options, stem, scene);
        if (!options.histogramCsv.empty()) checkHistogramPath(options.histogramCsv);
        const std::vector<int> pending = framesToRender(options, formats, stem, range, scene);
        const int skipped = range.last - range.first + 1 - int(pending.size());
        if (!options.quiet && options.resume)
            std::cerr << "[render] --resume: " << skipped << " of " << range.last - range.first + 1
                      << " frame(s) already complete in " << options.outDir << ", "
                      << pending.size() << " to render\n";
        if (!pending.empty()) {
            if (const int status =
                    renderFrames(options, scene, formats, stem, pending, manifest, doing);
                status != kExitOk)
                return status;
        }
        if (!options.video.empty()) {
            // Every frame of the range must be there now; a farm's encode job finds out here
            // when a task failed.
            const FrameOutput sequence = frameOutputsOf(stem, scene).front();
            for (int frame = range.first; frame <= range.last; ++frame)
                if (const std::string problem =
                        pngFrameProblem(framePath(options.outDir, stem, frame, "png"),
                                        sequence.width, sequence.height);
                    !problem.empty())
                    throw InputError("--video: frame " + std::to_string(frame) +
                                     " is missing or incomplete (" + problem +
                                     "); render it (--resume) first");
            video.framePattern = framePattern(options.outDir, stem, "png");
            video.firstFrame = range.first;
            video.frameCount = range.last - range.first + 1;
            doing = "encoding " + options.video;
            if (!options.quiet)
                std::cerr << "[render] encoding " << video.frameCount << " frame(s) into "
                          << options.video << "\n";
            encodeVideo(video);
            if (!options.quiet) std::cerr << "[render] wrote " << options.video << "\n";
        }
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula render: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const SceneDataError& e) {
        std::cerr << "nebula render: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::bad_alloc&) {
        // The budget checks (data/MemoryBudget.h) should have refused whatever got us here.
        std::cerr << "nebula render: out of memory while " << doing << "\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        std::cerr << "nebula render: internal error: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode)
{
    auto options = std::make_shared<RenderOptions>();
    CLI::App* cmd =
        app.add_subcommand("render", "Render a scene file's frames to PNG/EXR, headless (EGL)");
    cmd->add_option("scene", options->scenePath, "Scene file (TOML); see docs/scene-reference.md")
        ->required();
    cmd->add_option("--out,-o", options->outDir, "Output folder (created if missing)")
        ->capture_default_str();
    cmd->add_option("--size", options->size, "Image size WIDTHxHEIGHT, overriding [render]");
    cmd->add_option("--frames", options->frames,
                    "Frames to render: A-B or N (0-based); default all");
    cmd->add_option("--format", options->formats,
                    "Comma-separated: png (sRGB, tone-mapped), exr (linear HDR)")
        ->capture_default_str();
    CLI::Option* steps = cmd->add_option("--steps", options->steps,
                                         "Ray segments per volume edge, overriding [render].steps");
    cmd->add_option("--histogram", options->histogramCsv,
                    "Write each frame's histogram (bin edges, counts per band, K_min/K_max) to "
                    "this CSV file");
    cmd->add_option(
        "--projection", options->projection,
        "perspective, orthographic, fisheye (dome master) or equirectangular (360 x 180), "
        "overriding [camera] projection");
    cmd->add_option("--stereo", options->stereo,
                    "off, side_by_side, top_bottom or separate (NAME-left/NAME-right files): a "
                    "stereo pair of the perspective view, or omni-directional stereo of the "
                    "equirectangular one; overriding [camera] stereo");
    cmd->add_option("--time", options->timeMyr,
                    "Every frame at this scene-clock time in Myr (time-evolving nebulae), "
                    "instead of the [clock]'s");
    cmd->add_flag("--resume", options->resume,
                  "Skip the frames already complete in --out (every --format present, whole, of "
                  "this size), after checking they come from the same scene and settings; render "
                  "the rest (an interrupted render, a render farm's failed task)");
    cmd->add_option("--video", options->video,
                    "After the frames, encode the range's PNG frames into this video file with "
                    "ffmpeg (.mp4; the scene's frames per second)");
    cmd->add_option("--video-codec", options->videoCodec,
                    "h264 (yuv420p), hevc, or prores (4:2:2 10 bit, .mov)")
        ->capture_default_str();
    cmd->add_option("--frame-stats", options->frameStats,
                    "Write per-frame figures (render and write ms, impostor re-makes, resident "
                    "full-resolution MiB) to this CSV file");
    cmd->add_flag("--alpha", options->alpha, "PNG frames with alpha (coverage); RGB otherwise");
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");
    cmd->callback([options, steps, &exitCode] {
        options->stepsGiven = steps->count() > 0;
        exitCode = runRender(*options);
    });
}

}  // namespace nebula
