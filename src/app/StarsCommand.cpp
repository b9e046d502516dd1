// `nebula stars octree IN -o OUT.octree` (any catalogue the project reads, as a star octree) and
// `nebula stars galaxy -o OUT.octree --count N --seed S` (a synthetic Milky Way,
// data/SyntheticGalaxy.h). data/StarOctreeFile.h has the format, docs/stars-octree.md the rest.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/Commands.h"
#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "app/ProgressLine.h"
#include "data/StarCatalog.h"
#include "data/StarOctreeCatalog.h"
#include "data/StarOctreeFile.h"
#include "data/SyntheticGalaxy.h"

namespace nebula {

namespace {

struct StarsOptions {
    std::string input;
    std::string out;
    uint64_t count = 1000000;
    uint64_t seed = 1;
    uint32_t capacity = 4096;
    int cellDepth = 3;
    bool quiet = false;
};

double secondsSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string mib(uint64_t bytes)
{
    std::ostringstream s;
    s.precision(1);
    s << std::fixed << double(bytes) / (1024.0 * 1024.0) << " MiB";
    return s.str();
}

void checkOutput(const std::string& out)
{
    const std::filesystem::path p(out);
    ensureWritableDirectory(p.has_parent_path() ? p.parent_path().string() : ".");
}

int runOctree(const StarsOptions& o)
{
    try {
        checkOutput(o.out);
        const auto start = std::chrono::steady_clock::now();
        if (!o.quiet) std::cerr << "[stars octree] reading " << o.input << " ...\n";
        const StarCatalogLoad load = loadStarCatalog(o.input);
        if (!load.ok) throw InputError(load.error);
        if (const std::string skipped = load.catalog.stats().rejectionWarning(o.input);
            !skipped.empty() && !o.quiet)
            std::cerr << "[stars octree] warning: " << skipped << "\n";
        const CatalogOctreeWrite written = writeCatalogStarOctree(o.out, load.catalog, o.capacity);
        if (!written.dropped.empty() && !o.quiet)
            std::cerr << "[stars octree] warning: " << written.dropped.size()
                      << " fields the octree cannot hold were left out, the first: "
                      << written.dropped.front() << "\n";
        const size_t count = written.stars;
        const StarOctreeOpen check = StarOctreeFile::open(o.out);
        if (!check.ok()) throw std::runtime_error("wrote an unreadable file: " + check.error);
        if (!o.quiet)
            std::cerr << "[stars octree] wrote " << o.out << ": " << count << " stars in "
                      << check.file->nodes().size() << " nodes (" << written.withoutV
                      << " without V or position left out; " << written.named << " named), "
                      << mib(check.file->fileBytes()) << ", in " << secondsSince(start) << " s\n";
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula stars octree: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "nebula stars octree: " << e.what() << "\n";
        return kExitInternal;
    }
}

int runGalaxy(const StarsOptions& o)
{
    try {
        checkOutput(o.out);
        const auto start = std::chrono::steady_clock::now();
        GalaxyWriteOptions options;
        options.count = o.count;
        options.seed = o.seed;
        options.capacity = o.capacity;
        options.cellDepth = o.cellDepth;
        ProgressLine generating("stars galaxy: generating, %", 100, o.quiet, "");
        ProgressLine writing("stars galaxy: writing the octree, %", 100, o.quiet, "");
        int lastPercent[3] = {-1, -1, -1};
        options.progress = [&](int phase, uint64_t done, uint64_t total) {
            const int percent = 5 * int(20.0 * double(done) / double(std::max<uint64_t>(total, 1)));
            if (percent == lastPercent[phase]) return;
            lastPercent[phase] = percent;
            (phase == 1 ? generating : writing).update(percent);
        };
        const GalaxyWriteStats stats = writeSyntheticGalaxy(o.out, GalaxyModel{}, options);
        if (!o.quiet) {
            const double seconds = secondsSince(start);
            std::cerr << "[stars galaxy] wrote " << o.out << ": " << stats.stars << " stars in "
                      << stats.nodes << " nodes, " << mib(stats.fileBytes) << ", in " << seconds
                      << " s (" << double(stats.stars) / seconds / 1e6
                      << " million stars/s); largest cell " << stats.largestCellStars
                      << " stars; peak resident memory " << mib(stats.peakResidentBytes) << "\n";
        }
        return kExitOk;
    } catch (const InputError& e) {
        std::cerr << "nebula stars galaxy: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "nebula stars galaxy: " << e.what() << "\n";
        return kExitInternal;
    }
}

}  // namespace

void addStarsCommand(CLI::App& app, int& exitCode)
{
    CLI::App* stars = app.add_subcommand(
        "stars",
        "Star octrees: write a catalogue or a synthetic galaxy as one (docs/stars-octree.md)");
    stars->require_subcommand(1);

    auto octree = std::make_shared<StarsOptions>();
    CLI::App* o = stars->add_subcommand(
        "octree",
        "Write a star catalogue (a folder of Stellarium catalogues, KStars stars.dat, the CSV "
        "format) as a star octree a scene's [stars] catalog can stream");
    o->add_option("input", octree->input, "Catalogue file or folder")->required();
    o->add_option("--out,-o", octree->out, "Output .octree file")->required();
    o->add_option("--capacity", octree->capacity, "Most stars one node holds")
        ->capture_default_str()
        ->check(CLI::Range(1u, kMaxStarOctreeNodeCapacity));
    o->add_flag("--quiet,-q", octree->quiet, "No progress output");
    o->callback([octree, &exitCode] { exitCode = runOctree(*octree); });

    auto galaxy = std::make_shared<StarsOptions>();
    CLI::App* g = stars->add_subcommand(
        "galaxy",
        "Write a synthetic Milky Way (exponential disc, bulge, Bahcall & Soneira luminosity "
        "function; data/SyntheticGalaxy.h) as a star octree, without holding its stars in memory");
    g->add_option("--out,-o", galaxy->out, "Output .octree file")->required();
    g->add_option("--count", galaxy->count, "Number of stars")
        ->capture_default_str()
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 36));
    g->add_option("--seed", galaxy->seed, "Random seed (the same seed gives the same file)")
        ->capture_default_str();
    g->add_option("--capacity", galaxy->capacity, "Most stars one node holds")
        ->capture_default_str()
        ->check(CLI::Range(1u, kMaxStarOctreeNodeCapacity));
    g->add_option("--cell-depth", galaxy->cellDepth,
                  "Octree depth of the spill cells (8^depth temporary files beside the output)")
        ->capture_default_str()
        ->check(CLI::Range(0, 5));
    g->add_flag("--quiet,-q", galaxy->quiet, "No progress output");
    g->callback([galaxy, &exitCode] { exitCode = runGalaxy(*galaxy); });
}

}  // namespace nebula
