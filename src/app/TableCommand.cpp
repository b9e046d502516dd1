// `nebula table --out table.exr`: the Monte-Carlo scattering table P(tau_sct, theta) for a
// given albedo and Henyey-Greenstein g, written as a float EXR (our own tool; the thesis used
// MATLAB). Deterministic by seed for any thread count.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "data/ScatteringTableFile.h"

namespace nebula {

namespace {

struct TableOptions {
    std::string out;
    ScatteringTableParams params;
    std::string spacing = "log";
    bool quiet = false;
};

int runTable(TableOptions options)
{
    try {
        ScatteringTableParams& p = options.params;
        if (!(p.g > -1.0 && p.g < 1.0)) throw InputError("--g: expected -1 < g < 1");
        if (!(p.albedo > 0.0 && p.albedo <= 1.0)) throw InputError("--albedo: expected 0 < a <= 1");
        if (p.tauBins < 1 || p.tauBins > 4096 || p.thetaBins < 2 || p.thetaBins > 4096)
            throw InputError("--tau-bins 1..4096 and --theta-bins 2..4096");
        if (!(p.tauMin > 0.0 && p.tauMax > p.tauMin && p.tauMax <= 1e3))
            throw InputError("--tau-min/--tau-max: expected 0 < min < max <= 1000");
        if (options.spacing != "log" && options.spacing != "linear")
            throw InputError("--spacing: expected log or linear");
        if (p.photonsPerTau < 1 || p.photonsPerTau > (uint64_t(1) << 34))
            throw InputError("--photons: expected 1..2^34 per row");
        p.tauSpacing = options.spacing == "log" ? TauSpacing::Log : TauSpacing::Linear;
        const std::filesystem::path out(options.out);
        ensureWritableDirectory(out.has_parent_path() ? out.parent_path().string() : ".");
        if (!options.quiet)
            std::cerr << "[table] tracing " << p.photonsPerTau << " photons for each of "
                      << p.tauBins << " scattering depths (g " << p.g << ", albedo " << p.albedo
                      << ") ...\n";
        const auto start = std::chrono::steady_clock::now();
        const ScatteringTable table = buildScatteringTable(p);
        writeScatteringTableExr(options.out, table);
        if (!options.quiet)
            std::cerr
                << "[table] wrote " << options.out << " (" << p.thetaBins << "x" << p.tauBins
                << ") in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                << " s\n";
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula table: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "nebula table: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addTableCommand(CLI::App& app, int& exitCode)
{
    auto options = std::make_shared<TableOptions>();
    ScatteringTableParams& p = options->params;
    CLI::App* cmd =
        app.add_subcommand("table", "Monte-Carlo scattering table P(tau, theta) as EXR");
    cmd->add_option("--out,-o", options->out, "Output EXR file")->required();
    cmd->add_option("--g", p.g, "Henyey-Greenstein anisotropy")->capture_default_str();
    cmd->add_option("--albedo", p.albedo, "Single-scattering albedo")->capture_default_str();
    cmd->add_option("--tau-bins", p.tauBins, "Rows (scattering depths)")->capture_default_str();
    cmd->add_option("--theta-bins", p.thetaBins, "Columns (angle bins over [0, pi))")
        ->capture_default_str();
    cmd->add_option("--tau-min", p.tauMin, "Scattering depth of the first row")
        ->capture_default_str();
    cmd->add_option("--tau-max", p.tauMax, "Scattering depth of the last row")
        ->capture_default_str();
    cmd->add_option("--spacing", options->spacing, "Row spacing: log or linear")
        ->capture_default_str();
    cmd->add_option("--photons", p.photonsPerTau, "Photons per row")->capture_default_str();
    cmd->add_option("--seed", p.seed, "Random seed")->capture_default_str();
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");
    cmd->callback([options, &exitCode] { exitCode = runTable(*options); });
}

}  // namespace nebula
