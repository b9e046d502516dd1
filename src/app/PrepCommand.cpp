// `nebula prep INPUT -o OUT.h5`: simulation data (a raw brick of values or an HDF5 dataset) made
// into a nebula file: resampled to a power-of-two cube, filtered, normalised, faded at the
// faces, with emission and [OIII] channels and a mip pyramid (the steps: data/VolumePrep.h).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/CommandLine.h"
#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "app/ProgressLine.h"
#include "data/Hdf5VolumeReader.h"
#include "data/InputFile.h"
#include "data/NebulaFile.h"
#include "data/RawVolumeReader.h"
#include "data/VolumePrep.h"
#include "scene/StoredStarLight.h"

namespace nebula {

namespace {

namespace fs = std::filesystem;

struct PrepOptions {
    std::string input, out;
    std::string rawDims, rawType = "float32", rawEndian = "little";
    uint64_t rawOffset = 0;
    std::string dataset, emissionDataset, timeStep = "0";
    std::string normalize = "percentile", negative = "error", star = "0.5,0.5,0.5";
    bool noAntiAlias = false, noOiii = false, quiet = false;
    bool resolutionGiven = false;  // --resolution 0 is an error, not "the default"
    StarLightOptions light;        // --scene, --nebula
    PrepParams params;
};

// "A,B,C" as three numbers; InputError naming the option otherwise.
template <class T>
std::array<T, 3> parseTriple(const std::string& text, const char* option)
{
    std::array<T, 3> values{};
    std::istringstream in(text);
    char comma1 = 0, comma2 = 0;
    in >> values[0] >> comma1 >> values[1] >> comma2 >> values[2];
    if (!in || comma1 != ',' || comma2 != ',' || (in >> std::ws, !in.eof()))
        throw InputError(std::string(option) + ": expected three comma-separated numbers, got '" +
                         text + "'");
    return values;
}

std::string absolutePath(const std::string& path)
{
    std::error_code ec;
    const fs::path p = fs::absolute(path, ec);
    return ec ? path : p.lexically_normal().string();
}

// The input, read and checked: one time step of density (and emission, when given).
struct InputReader {
    const PrepOptions& options;
    bool raw = false;
    RawVolumeLayout layout;
    int timeSteps = 1;
    std::string density, emission;  // HDF5 dataset paths
    NegativeValues negatives = NegativeValues::Reject;

    explicit InputReader(const PrepOptions& o) : options(o)
    {
        if (const std::string problem = regularFileProblem(o.input); !problem.empty())
            throw InputError(problem);
        if (o.negative == "clamp")
            negatives = NegativeValues::Clamp;
        else if (o.negative != "error")
            throw InputError("--negative: expected error or clamp, got '" + o.negative + "'");
        raw = !o.rawDims.empty();
        if (raw) {
            const std::array<long long, 3> d = parseTriple<long long>(o.rawDims, "--raw-dims");
            checkImportDims("--raw-dims", d[0], d[1], d[2]);
            layout.nx = int(d[0]), layout.ny = int(d[1]), layout.nz = int(d[2]);
            if (!parseRawElementType(o.rawType, layout.type))
                throw InputError(
                    "--raw-type: expected uint8, uint16, int16, float32 or float64, got '" +
                    o.rawType + "'");
            if (!parseByteOrder(o.rawEndian, layout.byteOrder))
                throw InputError("--raw-endian: expected little or big, got '" + o.rawEndian + "'");
            layout.headerBytes = o.rawOffset;
            if (!o.dataset.empty() || !o.emissionDataset.empty())
                throw InputError(
                    "--dataset and --emission-dataset are for HDF5 input, not with --raw-dims");
            return;
        }
        if (!looksLikeHdf5(o.input)) {
            std::ifstream probe(o.input, std::ios::binary);
            throw InputError(o.input +
                             (probe ? ": not an HDF5 file; for a raw file give --raw-dims X,Y,Z"
                                    : ": cannot open"));
        }
        density = o.dataset.empty() ? findOnlyHdf5Volume(o.input) : o.dataset;
        const Hdf5VolumeShape shape = inspectHdf5Volume(o.input, density);
        timeSteps = shape.timeSteps;
        if (!o.emissionDataset.empty()) {
            emission = o.emissionDataset;
            const Hdf5VolumeShape e = inspectHdf5Volume(o.input, emission);
            if (e.nx != shape.nx || e.ny != shape.ny || e.nz != shape.nz ||
                e.timeSteps != timeSteps)
                throw InputError(o.input + ":" + emission + ": shape differs from the density's " +
                                 density + " (" + std::to_string(timeSteps) + " steps of " +
                                 std::to_string(shape.nx) + "x" + std::to_string(shape.ny) + "x" +
                                 std::to_string(shape.nz) + ")");
        }
    }

    PrepInput read(int step) const
    {
        PrepInput in;
        if (raw) {
            in.density = readRawVolume(options.input, layout);
            checkImportValues(in.density, options.input + " (density)", negatives);
            return in;
        }
        in.density = readHdf5Volume(options.input, density, step);
        checkImportValues(
            in.density,
            options.input + ":" + density + " (density, time step " + std::to_string(step) + ")",
            negatives);
        if (!emission.empty()) {
            in.emission = readHdf5Volume(options.input, emission, step);
            checkImportValues(in.emission,
                              options.input + ":" + emission + " (emission, time step " +
                                  std::to_string(step) + ")",
                              negatives);
        }
        return in;
    }

    std::string describeSource() const
    {
        std::ostringstream s;
        s << absolutePath(options.input);
        if (raw) {
            s << " (raw " << rawElementTypeName(layout.type) << " " << options.rawEndian
              << "-endian, " << layout.nx << "x" << layout.ny << "x" << layout.nz << ", header "
              << layout.headerBytes << " bytes)";
        } else {
            s << ":" << density;
            if (!emission.empty()) s << " (density), " << emission << " (emission)";
        }
        std::error_code ec;
        const auto size = fs::file_size(options.input, ec);
        if (!ec) s << ", " << size << " bytes";
        return s.str();
    }
};

std::string describeParams(const PrepParams& p, const PrepReport& r, const std::string& steps)
{
    std::ostringstream s;
    s << "nebula prep: resolution=" << r.resolution
      << " anti_alias_sigma_input_voxels=" << r.antiAliasSigma
      << " lowpass_sigma=" << p.lowpassSigma << " normalize="
      << (p.normalization == Normalization::Percentile ? "percentile"
          : p.normalization == Normalization::Max      ? "max"
                                                       : "none");
    if (p.normalization == Normalization::Percentile) s << " percentile=" << p.percentile;
    s << " density_scale=" << r.densityScale << " edge_fade=" << p.edgeFade
      << " emission=" << (r.emissionDerived ? "rho^2" : "from input");
    if (r.emissionDerived)
        s << " ionized_radius=" << p.ionizedRadius;
    else
        s << " emission_scale=" << r.emissionScale;
    s << " star=" << p.star[0] << "," << p.star[1] << "," << p.star[2];
    if (p.oiii)
        s << " oiii_radius=" << p.oiiiRadius;
    else
        s << " oiii=none";
    s << " time_step" << (steps.find("..") == std::string::npos ? "=" : "s=") << steps;
    return s.str();
}

int runPrep(PrepOptions options)
{
    const char* const tag = "nebula prep: ";
    try {
        PrepParams& params = options.params;
        if (options.normalize == "percentile")
            params.normalization = Normalization::Percentile;
        else if (options.normalize == "max")
            params.normalization = Normalization::Max;
        else if (options.normalize == "none")
            params.normalization = Normalization::None;
        else
            throw InputError("--normalize: expected percentile, max or none, got '" +
                             options.normalize + "'");
        params.antiAlias = !options.noAntiAlias;
        params.oiii = !options.noOiii;
        params.star = parseTriple<double>(options.star, "--star");
        // 0 inside PrepParams means "choose for me"; typed on the command line it is a mistake.
        if (options.resolutionGiven && params.resolution == 0)
            throw InputError("--resolution: resolution must be a power of two in 16..512, got 0");
        try {
            checkPrepParams(params);
        } catch (const std::invalid_argument& e) {
            throw InputError(e.what());
        }
        std::error_code ec;
        if (fs::equivalent(options.input, options.out, ec))
            throw InputError(options.out + ": is the input file; write the nebula file elsewhere");
        const fs::path out(options.out);
        ensureWritableDirectory(out.has_parent_path() ? out.parent_path().string() : ".");

        const auto start = std::chrono::steady_clock::now();
        const StarsToStore stars = starsToStore(options.light, options.out);
        const InputReader reader(options);
        int first = 0, count = reader.timeSteps;
        if (options.timeStep != "all") {
            std::istringstream in(options.timeStep);
            if (!(in >> first) || !(in >> std::ws).eof() || first < 0)
                throw InputError("--time-step: expected a step number >= 0 or 'all', got '" +
                                 options.timeStep + "'");
            if (first >= reader.timeSteps)
                throw InputError(options.input + ":" + reader.density + ": --time-step " +
                                 std::to_string(first) + " does not exist; the input has " +
                                 std::to_string(reader.timeSteps) + " time step(s)");
            count = 1;
        }

        NebulaFileMetadata metadata;
        metadata.creator = std::string("nebula ") + NEBULA_VERSION;
        metadata.commandLine = currentCommandLine();
        metadata.source = reader.describeSource();
        describeStoredStars(metadata, stars);
        std::unique_ptr<NebulaFileWriter> writer;
        PrepReport report;
        for (int t = 0; t < count; ++t) {
            const std::string stepLabel = count > 1 ? " (time step " + std::to_string(t + 1) + "/" +
                                                          std::to_string(count) + ")"
                                                    : "";
            // Stage 8 sweeps the stored star light (--scene), when there is any.
            const int writing = stars.empty() ? 8 : 9;
            ProgressLine progress("prep", writing + 1, options.quiet);
            progress.update(0, "reading " + options.input + stepLabel);
            PrepInput input = reader.read(first + t);
            NebulaVolume volume;
            try {
                volume = prepareVolume(
                    std::move(input), params,
                    [&](const std::string& name, int done, int total) {
                        if (done < total) progress.update(1 + done, name + stepLabel);
                    },
                    &report);
            } catch (const std::invalid_argument& e) {
                throw InputError(options.input + ": " + e.what());
            }
            if (!stars.empty())
                storeStarColumns(
                    volume, stars, [&](int done, int total, const std::string& detail) {
                        progress.update(8, detail + " (" + std::to_string(done + 1) + "/" +
                                               std::to_string(total) + ")" + stepLabel);
                    });
            // Every later step is scaled as the first, so changes in brightness over time stay.
            params.densityScale = report.densityScale;
            params.emissionScale = report.emissionScale;
            if (!writer) {
                metadata.description = describeParams(
                    params, report,
                    count > 1 ? std::to_string(first) + ".." + std::to_string(first + count - 1)
                              : std::to_string(first));
                writer = std::make_unique<NebulaFileWriter>(options.out, metadata, count);
            }
            progress.update(writing, "writing " + options.out + stepLabel);
            writer->writeTimeStep(t, volume);
            progress.finish("step done" + stepLabel + ": " + std::to_string(report.resolution) +
                            "^3, " + std::to_string(volume.levels.size()) + " levels");
        }
        writer->commit();
        if (!options.quiet)
            std::cerr
                << "[prep] wrote " << options.out << " (" << report.resolution << "^3, " << count
                << " time step" << (count > 1 ? "s" : "") << ", channels density,emission"
                << (params.oiii ? ",oiii" : "")
                << (stars.empty()
                        ? std::string()
                        : "; star light of " + std::to_string(stars.positions.size()) + " star(s)")
                << ") in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                << " s\n";
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << tag << e.what() << "\n";
        return kExitBadInput;
    } catch (const VolumeImportError& e) {
        std::cerr << tag << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::bad_alloc&) {
        std::cerr << tag << "out of memory while preparing " << options.input << " into "
                  << options.out << " (try a smaller --resolution or input)\n";
        return kExitInternal;
    } catch (const std::exception& e) {
        std::cerr << tag << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addPrepCommand(CLI::App& app, int& exitCode)
{
    auto options = std::make_shared<PrepOptions>();
    PrepParams& p = options->params;
    CLI::App* cmd = app.add_subcommand(
        "prep",
        "Make a nebula file (HDF5) from simulation data: a raw binary volume or an HDF5 dataset. "
        "Steps: anti-alias, resample to a power-of-two cube (aspect kept, zero-padded), low-pass, "
        "normalise, fade to 0 at the faces, emission = density^2 unless given, [OIII] = emission x "
        "exp(-(r/R)^2) around the star, mip pyramid down to 16^3. Distances are fractions of the "
        "cube edge (the input's longest extent).");
    cmd->add_option("input", options->input, "Input: an HDF5 file, or a raw file with --raw-dims")
        ->required();
    cmd->add_option("--out,-o", options->out, "Output nebula file (.h5); written atomically")
        ->required();
    // Grouped in --help. A raw file is headerless binary, x varying fastest, then y, then z.
    const std::string raw = "Raw input (headerless binary, x fastest, then y, z)";
    cmd->add_option("--raw-dims", options->rawDims,
                    "Voxels along x,y,z, e.g. 128,128,96 (each 1..1024); makes INPUT a raw file")
        ->group(raw);
    cmd->add_option("--raw-type", options->rawType,
                    "Element type: uint8, uint16, int16, float32, float64")
        ->capture_default_str()
        ->group(raw);
    cmd->add_option("--raw-endian", options->rawEndian, "Byte order: little or big")
        ->capture_default_str()
        ->group(raw);
    cmd->add_option("--raw-offset", options->rawOffset, "Header bytes to skip before the data")
        ->capture_default_str()
        ->group(raw);
    const std::string h5 =
        "HDF5 input (datasets 3D [z][y][x] or 4D [t][z][y][x], any integer or float type)";
    cmd->add_option("--dataset", options->dataset,
                    "Density dataset, e.g. /density (default: the file's only 3D/4D dataset)")
        ->group(h5);
    cmd->add_option("--emission-dataset", options->emissionDataset,
                    "Emission dataset, same shape (default: emission = density^2)")
        ->group(h5);
    cmd->add_option("--time-step", options->timeStep,
                    "Time step of a 4D dataset: a number from 0, or 'all' for a time series")
        ->capture_default_str()
        ->group(h5);
    CLI::Option* resolution =
        cmd->add_option("--resolution", p.resolution,
                        "Cube voxels per edge, a power of two 16..512 (default: the next power of "
                        "two >= the largest input dim, at most 256)");
    cmd->add_option("--lowpass", p.lowpassSigma,
                    "Gaussian low-pass after resampling, sigma in output voxels (0: none)")
        ->capture_default_str();
    cmd->add_flag(
        "--no-antialias", options->noAntiAlias,
        "No Gaussian before down-sampling (default: sigma = 0.5 x input voxels per output voxel)");
    cmd->add_option("--normalize", options->normalize,
                    "Density scaling: percentile (the --percentile of positive voxels = 1), max "
                    "(max = 1), none")
        ->capture_default_str();
    cmd->add_option("--percentile", p.percentile, "Percentile for --normalize percentile, (0, 100]")
        ->capture_default_str();
    cmd->add_option("--negative", options->negative,
                    "Negative input values: error, or clamp (to 0)")
        ->capture_default_str();
    cmd->add_option(
           "--edge-fade", p.edgeFade,
           "Smoothstep fade to 0 at the faces over this fraction of the cube edge, [0, 0.5)")
        ->capture_default_str();
    cmd->add_option(
           "--star", options->star,
           "Ionising star at x,y,z, fractions 0..1 of the input's extent (default: its centre)")
        ->capture_default_str();
    cmd->add_option("--ionized-radius", p.ionizedRadius,
                    "Derived emission only within this distance of the star, fraction of the cube "
                    "edge (0: everywhere)")
        ->capture_default_str();
    cmd->add_option("--oiii-radius", p.oiiiRadius,
                    "[OIII] zone: oiii = emission x exp(-(r/R)^2), R a fraction of the cube edge")
        ->capture_default_str();
    cmd->add_flag("--no-oiii", options->noOiii, "Write no oiii channel");
    addStarLightOptions(*cmd, options->light, "every level");
    cmd->add_flag("--quiet,-q", options->quiet, "No progress output");
    cmd->callback([options, resolution, &exitCode] {
        options->resolutionGiven = resolution->count() > 0;
        exitCode = runPrep(*options);
    });
}

}  // namespace nebula
