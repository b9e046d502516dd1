// `nebula render SCENE`: renders a scene file's frames headless into PNG and/or EXR files.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>

#include "app/Commands.h"
#include "app/EglContext.h"
#include "app/ExitCodes.h"
#include "app/HistogramCsv.h"
#include "app/ImageWriter.h"
#include "app/OutputFolderLock.h"
#include "app/ProgressLine.h"
#include "app/SceneRenderer.h"
#include "data/MemoryBudget.h"
#include "render/core/HistogramCache.h"
#include "scene/SceneLoader.h"

namespace nebula {

namespace {

struct RenderOptions {
    std::string scenePath;
    std::string outDir = "out";
    std::string size;     // "WxH", empty: the scene's
    std::string frames;   // "A-B" or "N", empty: all
    std::string formats = "png,exr";
    int steps = 0;
    bool stepsGiven = false;
    bool quiet = false;
    std::string histogramCsv;  // --histogram: "" writes none
    std::optional<double> timeMyr;  // --time: every frame at this clock time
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
                         " frame(s), numbered 0-" + std::to_string(frameCount - 1) + ", got " + text);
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
        if (item == "png") formats.png = true;
        else if (item == "exr") formats.exr = true;
        else throw InputError("--format: expected a list of png and exr, got '" + item + "'");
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
void checkImageMemory(const std::string& scenePath, const RenderSettings& render)
{
    constexpr std::uint64_t kBytesPerPixel = 64;
    const double scale = std::max(1.0, render.resolutionScale);
    const std::uint64_t pixels =
        std::uint64_t(double(render.width) * render.height * scale * scale);
    const std::string problem = memoryBudgetProblem(
        saturatingMultiply(pixels, kBytesPerPixel),
        scenePath + ": a " + std::to_string(render.width) + "x" + std::to_string(render.height) + " image");
    if (!problem.empty()) throw InputError(problem + "; render a smaller --size");
}

std::string framePath(const std::string& dir, const std::string& stem, int frame, const char* ext)
{
    char name[32];
    std::snprintf(name, sizeof name, "_%04d.%s", frame, ext);
    return (std::filesystem::path(dir) / (stem + name)).string();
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
        checkImageMemory(options.scenePath, scene.render);
        if (options.stepsGiven) {
            if (options.steps < 1 || options.steps > 4096)
                throw InputError("--steps: expected 1..4096, got " + std::to_string(options.steps));
            scene.render.steps = options.steps;
        }
        const FrameRange range = parseFrames(options.frames, scene.animation.frames);
        const Formats formats = parseFormats(options.formats);
        ensureWritableDirectory(options.outDir);
        // Held until return: a second render into this folder is refused, not interleaved.
        const OutputFolderLock outputLock(options.outDir);
        if (!options.histogramCsv.empty()) checkHistogramPath(options.histogramCsv);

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
            if (!setupProgress) setupProgress = std::make_unique<ProgressLine>("render", int(total), false);
            setupProgress->update(int(done), "setting up nebulae");
            lastReport = now;
        });
        if (setupProgress) setupProgress->finish("set up " + std::to_string(scene.nebulae.size()) + " nebulae");
        if (options.timeMyr) {
            if (!std::isfinite(*options.timeMyr))
                throw InputError("--time: expected a finite time in Myr");
            renderer.setFixedClockTime(options.timeMyr);
        }
        if (!options.quiet && !renderer.playback().empty()) {
            const ClockRange range = renderer.playback().clock().range();
            std::cerr << "[render] " << renderer.playback().nebulae().size()
                      << " time-evolving nebula(e); clock " << range.beginMyr << " .. "
                      << range.endMyr << " Myr\n";
        }
        if (!options.quiet)
            std::cerr << "[render] scene ready in "
                      << std::chrono::duration<double>(std::chrono::steady_clock::now() - setupStart).count()
                      << " s (" << scene.nebulae.size() << " nebula(e))\n";

        const std::string stem = std::filesystem::path(options.scenePath).stem().string();
        const int total = range.last - range.first + 1;
        ProgressLine progress("render", total, options.quiet);
        std::string lastWritten;
        HistogramCsv histogramCsv;
        HistogramCache& histogram = renderer.renderer().histogramCache();
        // Data for every frame; the normalisation range still changes only when asked.
        if (!options.histogramCsv.empty()) histogram.setMeasureEveryFrame(true);
        for (int frame = range.first; frame <= range.last; ++frame) {
            doing = "rendering frame " + std::to_string(frame) + " of " + options.scenePath;
            const FrameImages images = renderer.render(frame);
            if (!options.histogramCsv.empty())
                histogramCsv.addFrame(frame, histogram.histogram(), histogram.range());
            if (formats.png) writePng(lastWritten = framePath(options.outDir, stem, frame, "png"), images.ldr);
            if (formats.exr) writeExr(lastWritten = framePath(options.outDir, stem, frame, "exr"), images.hdr);
            progress.update(frame - range.first + 1, lastWritten);
        }
        if (!options.histogramCsv.empty()) histogramCsv.write(options.histogramCsv);
        progress.finish("wrote " + std::to_string(total) + " frame(s) of " +
                        std::to_string(scene.render.width) + "x" + std::to_string(scene.render.height) +
                        " to " + options.outDir);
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
    CLI::App* cmd = app.add_subcommand("render", "Render a scene file's frames to PNG/EXR, headless (EGL)");
    cmd->add_option("scene", options->scenePath, "Scene file (TOML); see docs/scene-reference.md")
        ->required();
    cmd->add_option("--out,-o", options->outDir, "Output folder (created if missing)")
        ->capture_default_str();
    cmd->add_option("--size", options->size, "Image size WIDTHxHEIGHT, overriding [render]");
    cmd->add_option("--frames", options->frames, "Frames to render: A-B or N (0-based); default all");
    cmd->add_option("--format", options->formats, "Comma-separated: png (sRGB, tone-mapped), exr (linear HDR)")
        ->capture_default_str();
    CLI::Option* steps =
        cmd->add_option("--steps", options->steps, "Ray segments per volume edge, overriding [render].steps");
    cmd->add_option("--histogram", options->histogramCsv,
                    "Write each frame's histogram (bin edges, counts per band, K_min/K_max) to "
                    "this CSV file");
    cmd->add_option("--time", options->timeMyr,
                    "Every frame at this scene-clock time in Myr (time-evolving nebulae), "
                    "instead of the [clock]'s");
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");
    cmd->callback([options, steps, &exitCode] {
        options->stepsGiven = steps->count() > 0;
        exitCode = runRender(*options);
    });
}

}  // namespace nebula
