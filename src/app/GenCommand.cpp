// `nebula gen --out FILE.h5`: writes a procedurally generated nebula as a nebula file: the
// static generator (NebulaGenerator.h) or, with --time-steps, an HII region growing in a
// turbulent cloud over time (HiiRegionGenerator.h).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

#include "app/CommandLine.h"
#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "app/ProgressLine.h"
#include "data/HiiRegionFile.h"
#include "data/HiiRegionGenerator.h"
#include "data/HiiRegionModel.h"
#include "data/NebulaFile.h"
#include "data/NebulaGenerator.h"
#include "scene/StoredStarLight.h"

namespace nebula {

namespace {

struct GenOptions {
    std::string out;
    GeneratorParams params;
    bool quiet = false;
    // The time-evolving HII region: used when --time-steps is given.
    HiiRegionParams hii;
    int timeSteps = 0;
    bool timeStepsGiven = false;  // --time-steps on the command line (even a bad value)
    double timeSpanMyr = 0.5;
    double startMyr = 0.0;
    std::vector<std::string> staticOnlyGiven, hiiOnlyGiven;
    StarLightOptions light;  // --scene, --nebula
};

// Sweeps the stored star light of `stars` through `volume`, one progress line per sweep.
void addStarLight(NebulaVolume& volume, const StarsToStore& stars, bool quiet,
                  const std::string& label = "")
{
    if (stars.empty()) return;
    ProgressLine progress("gen", int(volume.levels.size() * stars.positions.size()), quiet);
    storeStarColumns(volume, stars, [&](int done, int, const std::string& detail) {
        progress.update(done, detail + label);
    });
    progress.finish("star light of " + std::to_string(stars.positions.size()) + " star(s) stored" +
                    label);
}

std::string describeParams(const GeneratorParams& p)
{
    std::ostringstream s;
    s << "nebula gen: seed=" << p.seed << " resolution=" << p.resolution << " octaves=" << p.octaves
      << " base_frequency=" << p.baseFrequency << " turbulence=" << p.turbulence
      << " cavity_radius=" << p.cavityRadius << " shell_radius=" << p.shellRadius
      << " shell_thickness=" << p.shellThickness << " shell_density=" << p.shellDensity
      << " emission_strength=" << p.emissionStrength;
    return s.str();
}

std::string describeHii(const GenOptions& o)
{
    return "nebula gen (HII region): " +
           hiiRegionDescription(o.hii, o.timeSteps, o.startMyr, o.timeSpanMyr) +
           "; channels: density n/n0, emission emission_strength (n_e/n0)^2; star at the cube "
           "centre";
}

double secondsSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void runHii(const GenOptions& options, const StarsToStore& stars)
{
    if (!options.staticOnlyGiven.empty())
        throw InputError(options.staticOnlyGiven.front() +
                         " is an option of the static generator; with --time-steps use the "
                         "physical options (nebula gen --help)");
    std::vector<double> times;
    try {
        times = hiiTimeStepsMyr(options.timeSteps, options.startMyr, options.timeSpanMyr);
        checkHiiRegionParams(options.hii);
    } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
    }
    if (options.timeSteps > 1 && !(options.timeSpanMyr > 0.0))
        throw InputError("--time-span-myr must be > 0 for more than one time step");
    const HiiRegionParams& p = options.hii;
    const auto start = std::chrono::steady_clock::now();
    const bool talk = !options.quiet;
    if (talk)
        std::cerr << "[gen] turbulent cloud " << p.resolution << "^3 (seed " << p.seed << ", Mach "
                  << p.mach << ", slope " << p.spectralSlope << ") ...\n";
    const HiiRegionGenerator generator(p);
    const double rs = generator.stromgrenRadiusPc();
    const double rEnd = generator.spitzerRadiusPc(times.back());
    if (talk) {
        std::cerr << std::setprecision(3) << "[gen] Stromgren radius " << rs << " pc ("
                  << rs / p.sizePc << " of the edge), Spitzer radius at " << times.back() << " Myr "
                  << rEnd << " pc; cloud in " << secondsSince(start) << " s\n";
        if (rEnd > 0.5 * p.sizePc)
            std::cerr << "[gen] note: the front passes the cube's half-edge before the last step "
                         "(raise --size-pc or --cloud-density, or shorten --time-span-myr)\n";
        if (rs < p.sizePc / p.resolution)
            std::cerr << "[gen] note: the Stromgren radius is under a voxel: the first steps "
                         "show no ionised region\n";
    }
    NebulaFileMetadata metadata;
    metadata.creator = std::string("nebula ") + NEBULA_VERSION;
    metadata.description = describeHii(options);
    metadata.commandLine = currentCommandLine();
    describeStoredStars(metadata, stars);
    auto stepStart = std::chrono::steady_clock::now();
    const size_t levels = writeHiiRegionFile(
        options.out, generator, times, metadata,
        [&](int i, const HiiStepReport& report) {
            if (talk)
                std::cerr << std::setprecision(3) << "[gen] step " << i + 1 << "/"
                          << options.timeSteps << " t=" << report.timeMyr << " Myr: Spitzer radius "
                          << report.spitzerRadiusPc << " pc, front median " << report.medianFrontPc
                          << " pc, n_i/n0 " << report.ionizedDensityRatio << ", "
                          << 100.0 * report.breakoutFraction << "% of rays broke out, mass "
                          << 100.0 * report.massRatio << "% of the cloud ("
                          << secondsSince(stepStart) << " s)\n";
            stepStart = std::chrono::steady_clock::now();
        },
        [&](int i, NebulaVolume& volume) {
            addStarLight(
                volume, stars, !talk,
                " (step " + std::to_string(i + 1) + "/" + std::to_string(options.timeSteps) + ")");
        });
    if (talk)
        std::cerr << "[gen] wrote " << options.out << " (" << options.timeSteps << " time steps, "
                  << levels << " levels) in " << secondsSince(start) << " s\n";
}

int runGen(const GenOptions& options)
{
    try {
        const std::filesystem::path out(options.out);
        ensureWritableDirectory(out.has_parent_path() ? out.parent_path().string() : ".");
        const StarsToStore stars = starsToStore(options.light, options.out);
        if (options.timeStepsGiven || !options.hiiOnlyGiven.empty()) {
            if (!options.timeStepsGiven)
                throw InputError(options.hiiOnlyGiven.front() +
                                 " needs --time-steps N (the time-evolving HII region)");
            runHii(options, stars);
            return kExitOk;
        }
        const auto start = std::chrono::steady_clock::now();
        if (!options.quiet)
            std::cerr << "[gen] generating " << options.params.resolution << "^3 (seed "
                      << options.params.seed << ") ...\n";
        NebulaVolume volume;
        try {
            volume = generateNebula(options.params);
        } catch (const std::invalid_argument& e) {
            throw InputError(e.what());
        }
        addStarLight(volume, stars, options.quiet);
        NebulaFileMetadata metadata;
        metadata.creator = std::string("nebula ") + NEBULA_VERSION;
        metadata.description = describeParams(options.params);
        describeStoredStars(metadata, stars);
        writeNebulaFile(options.out, volume, metadata);
        if (!options.quiet)
            std::cerr
                << "[gen] wrote " << options.out << " (" << volume.levels.size() << " levels) in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                << " s\n";
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula gen: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::bad_alloc&) {
        std::cerr << "nebula gen: out of memory while generating " << options.out
                  << " (try a smaller --resolution)\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        std::cerr << "nebula gen: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addGenCommand(CLI::App& app, int& exitCode)
{
    auto options = std::make_shared<GenOptions>();
    GeneratorParams& p = options->params;
    HiiRegionParams& h = options->hii;
    CLI::App* cmd = app.add_subcommand(
        "gen",
        "Generate a procedural nebula into a nebula file (HDF5): a static one, or with "
        "--time-steps an HII region expanding in a turbulent cloud");
    cmd->add_option("--out,-o", options->out, "Output nebula file (.h5)")->required();
    cmd->add_option("--seed", p.seed, "Random seed")->capture_default_str();
    cmd->add_option("--resolution", p.resolution, "Finest level, power of two 16..512")
        ->capture_default_str();
    cmd->add_option("--emission-strength", p.emissionStrength, "Scale of the ionised-gas channel")
        ->capture_default_str();
    addStarLightOptions(*cmd, options->light, "every level (and step)");
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");

    const std::string st = "Static generator (without --time-steps)";
    std::vector<CLI::Option*> staticOnly = {
        cmd->add_option("--octaves", p.octaves, "fBm octaves")->capture_default_str()->group(st),
        cmd->add_option("--base-frequency", p.baseFrequency, "Noise cycles across the cube")
            ->capture_default_str()
            ->group(st),
        cmd->add_option("--turbulence", p.turbulence, "0 smooth .. 1 strongly warped")
            ->capture_default_str()
            ->group(st),
        cmd->add_option("--cavity-radius", p.cavityRadius,
                        "Wind-blown cavity, fraction of the edge")
            ->capture_default_str()
            ->group(st),
        cmd->add_option("--shell-radius", p.shellRadius, "Swept-up shell, fraction of the edge")
            ->capture_default_str()
            ->group(st),
        cmd->add_option("--shell-thickness", p.shellThickness,
                        "Shell thickness, fraction of the edge")
            ->capture_default_str()
            ->group(st),
        cmd->add_option("--shell-density", p.shellDensity, "Shell density relative to the cloud")
            ->capture_default_str()
            ->group(st)};

    const std::string ti = "Time-evolving HII region (README: 'nebula gen: the physics')";
    CLI::Option* timeSteps =
        cmd->add_option("--time-steps", options->timeSteps,
                        "Number of time steps N (1..100000): turns on the HII-region generator")
            ->group(ti);
    std::vector<CLI::Option*> hiiOnly = {
        cmd->add_option("--time-span-myr", options->timeSpanMyr,
                        "Time from the first to the last step, Myr")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--start-myr", options->startMyr,
                        "Time of the first step after the star switched on, Myr")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--size-pc", h.sizePc, "Edge of the volume cube, pc")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--photon-rate", h.ionizingPhotonRate,
                        "Star's ionising photon rate Q, s^-1 (1e49 ~ an O6.5 V star; 1e40..1e54)")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--cloud-density", h.cloudDensity,
                        "Cloud's mean hydrogen density n0, cm^-3")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option(
               "--mach", h.mach,
               "Sonic Mach number of the cloud's turbulence (log-normal width; 0 = uniform)")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option(
               "--spectral-slope", h.spectralSlope,
               "beta of the log-density power spectrum P(k) ~ k^-beta (11/3 Kolmogorov; 2..6)")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--sound-speed", h.soundSpeedKms,
                        "Sound speed of the ionised gas c_s, km/s")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--shell-sound-speed", h.shellSoundSpeedKms,
                        "Sound speed of the swept-up shell (thermal + turbulent), km/s")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--cloud-radius", h.cloudRadius,
                        "The cloud's outer edge, fraction of the cube edge")
            ->capture_default_str()
            ->group(ti),
        cmd->add_option("--oiii-fraction", h.oiiiFraction,
                        "[OIII] zone's 1/e radius, fraction of the front radius R(t)")
            ->capture_default_str()
            ->group(ti)};

    cmd->callback([options, staticOnly, hiiOnly, timeSteps, &exitCode] {
        options->timeStepsGiven = timeSteps->count() > 0;
        for (CLI::Option* o : staticOnly)
            if (o->count() > 0) options->staticOnlyGiven.push_back(o->get_name());
        for (CLI::Option* o : hiiOnly)
            if (o->count() > 0) options->hiiOnlyGiven.push_back(o->get_name());
        HiiRegionParams& h = options->hii;
        h.seed = options->params.seed;
        h.resolution = options->params.resolution;
        h.emissionStrength = options->params.emissionStrength;
        exitCode = runGen(*options);
    });
}

}  // namespace nebula
