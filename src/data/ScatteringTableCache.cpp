#include "data/ScatteringTableCache.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "data/InputError.h"
#include "data/ScatteringTableFile.h"

namespace nebula {

namespace {

bool sameParameter(double a, double b) { return std::fabs(a - b) <= 1e-9; }

std::string cacheFileName(double albedo, double g)
{
    char name[96];
    std::snprintf(name, sizeof name, "scattering-a%.6f-g%+.6f-v%d.exr", albedo, g,
                  kScatteringTableFileVersion);
    return name;
}

bool matches(const ScatteringTable& table, const ScatteringTableParams& wanted)
{
    const ScatteringTableParams& p = table.params;
    return sameParameter(p.albedo, wanted.albedo) && sameParameter(p.g, wanted.g) &&
           p.tauBins == wanted.tauBins && p.thetaBins == wanted.thetaBins &&
           sameParameter(p.tauMin, wanted.tauMin) && sameParameter(p.tauMax, wanted.tauMax) &&
           p.tauSpacing == wanted.tauSpacing && p.photonsPerTau >= wanted.photonsPerTau &&
           p.maxOrder == wanted.maxOrder;
}

}  // namespace

ScatteringTableCache::ScatteringTableCache(bool quiet) : _quiet(quiet) {}

std::string ScatteringTableCache::cacheDirectory()
{
    if (const char* dir = std::getenv("NEBULA_CACHE_DIR"); dir && *dir) return dir;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return std::string(xdg) + "/nebula-sandbox";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::string(home) + "/.cache/nebula-sandbox";
    return ".nebula-cache";
}

ScatteringTableParams ScatteringTableCache::defaultParams(double albedo, double g)
{
    ScatteringTableParams p;
    p.albedo = albedo;
    p.g = g;
    return p;
}

std::shared_ptr<const ScatteringTable> ScatteringTableCache::table(double albedo, double g,
                                                                   const std::string& file)
{
    if (!file.empty()) {
        auto table = std::make_shared<ScatteringTable>(readScatteringTableExr(file));
        if (!sameParameter(table->params.albedo, albedo) || !sameParameter(table->params.g, g))
            throw InputError(file + ": scattering table made for albedo " +
                             std::to_string(table->params.albedo) + ", g " +
                             std::to_string(table->params.g) + "; the scene asks for albedo " +
                             std::to_string(albedo) + ", g " + std::to_string(g));
        return table;
    }
    std::promise<Table> promise;
    std::shared_future<Table> future;
    bool mine = false;
    {
        std::lock_guard<std::mutex> lock(_mutex);
        auto [slot, inserted] = _tables.try_emplace({albedo, g});
        if (inserted) {
            slot->second = promise.get_future().share();
            mine = true;
        }
        future = slot->second;
    }
    if (!mine) return future.get();
    try {
        promise.set_value(loadOrBuild(albedo, g));
    } catch (...) {
        promise.set_exception(std::current_exception());
        std::lock_guard<std::mutex> lock(_mutex);
        _tables.erase({albedo, g});  // a later call tries again
    }
    return future.get();
}

ScatteringTableCache::Table ScatteringTableCache::loadOrBuild(double albedo, double g) const
{
    const ScatteringTableParams wanted = defaultParams(albedo, g);
    const std::filesystem::path path =
        std::filesystem::path(cacheDirectory()) / cacheFileName(albedo, g);
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) {
        try {
            auto cached = std::make_shared<ScatteringTable>(readScatteringTableExr(path.string()));
            if (matches(*cached, wanted)) return cached;
            if (!_quiet)
                std::cerr << "[table] recomputing " << path.string()
                          << ": made with other parameters\n";
        } catch (const std::exception& e) {
            if (!_quiet) std::cerr << "[table] recomputing: " << e.what() << "\n";
        }
    }
    if (!_quiet)
        std::cerr << "[table] computing the scattering table for albedo " << albedo << ", g " << g
                  << " (once; cached in " << path.parent_path().string() << ") ...\n";
    const auto start = std::chrono::steady_clock::now();
    auto built = std::make_shared<ScatteringTable>(buildScatteringTable(wanted));
    if (!_quiet)
        std::cerr << "[table] done in "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                  << " s\n";
    // Handed out as every later run will read it (the file's float axis and tallies), so that
    // the first render and the next are the same image: read back from the cache, or, where the
    // cache cannot be written, from a temporary file.
    try {
        std::filesystem::create_directories(path.parent_path());
        writeScatteringTableExr(path.string(), *built);
        return std::make_shared<ScatteringTable>(readScatteringTableExr(path.string()));
    } catch (const std::exception& e) {
        if (!_quiet)
            std::cerr << "[table] warning: could not cache it (" << e.what()
                      << "); it will be computed again next time\n";
    }
    const std::filesystem::path temporary =
        std::filesystem::temp_directory_path(ec) /
        ("nebula-table-" + std::to_string(::getpid()) + "-" + cacheFileName(albedo, g));
    Table result = built;
    try {
        writeScatteringTableExr(temporary.string(), *built);
        result = std::make_shared<ScatteringTable>(readScatteringTableExr(temporary.string()));
    } catch (const std::exception& e) {
        if (!_quiet) std::cerr << "[table] warning: " << e.what() << "\n";
    }
    std::filesystem::remove(temporary, ec);
    return result;
}

}  // namespace nebula
