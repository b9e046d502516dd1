#include "scene/HiiRegionCache.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "data/HiiRegionFile.h"
#include "data/InputError.h"
#include "data/ScatteringTableCache.h"
#include "data/TemporaryFiles.h"
#include "data/TextHash.h"
#include "physics/illumination.h"
#include "scene/StoredStarLight.h"

namespace nebula {

namespace {

// Bump when the generator's output changes for the same parameters. 2: the stars' light stored.
constexpr int kHiiCacheVersion = 2;

bool usable(const std::string& path, size_t steps)
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    const NebulaFileReadResult info = readNebulaFileInfo(path);
    return info.ok() && size_t(info.info.timeSteps) == steps;
}

}  // namespace

std::string hiiRegionFile(const NebulaSettings& nebula, bool quiet)
{
    const HiiRegionSettings& region = nebula.hiiRegion;
    HiiRegionParams params = region.params;
    params.sizePc = nebula.sizePc;
    const StarsToStore stars = starsOf({&nebula}, "scene [nebula.hii_region]:");
    std::vector<double> times;
    try {
        checkHiiRegionParams(params);
        times = hiiTimeStepsMyr(region.timeSteps, region.startMyr, region.timeSpanMyr);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("[nebula.hii_region]: ") + e.what());
    }
    std::ostringstream lit;  // the stars, to the last bit, and the sweep that lights them
    lit << std::setprecision(17);
    for (const glm::dvec3& p : stars.positions) lit << " star=" << p.x << "," << p.y << "," << p.z;
    if (!stars.empty()) lit << " sweep=" << opticalDepthSweepMethod();
    const std::string description =
        "hii v" + std::to_string(kHiiCacheVersion) + " " +
        hiiRegionDescription(params, region.timeSteps, region.startMyr, region.timeSpanMyr) +
        lit.str();
    const std::filesystem::path folder(ScatteringTableCache::cacheDirectory());
    const std::string path = (folder / ("hii-" + fnv1aHex(description) + ".h5")).string();
    if (usable(path, times.size())) return path;

    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    // A generation interrupted by a signal removes its own temporary; one killed outright
    // (SIGKILL, a crash) leaves it, and this is the next writer into the cache.
    for (const std::string& stale : removeStaleTemporaries(folder.string()))
        if (!quiet)
            std::cerr << "[hii] removed " << stale << ", left by a process that no longer runs\n";
    const auto start = std::chrono::steady_clock::now();
    if (!quiet)
        std::cerr << "[hii] generating the HII region once (" << times.size() << " steps of "
                  << params.resolution << "^3), cached in " << path << "\n";
    const HiiRegionGenerator generator(params);
    NebulaFileMetadata metadata;
    metadata.creator = std::string("nebula ") + NEBULA_VERSION;
    metadata.description = "scene [nebula.hii_region]: " + description;
    describeStoredStars(metadata, stars);
    writeHiiRegionFile(
        path, generator, times, metadata,
        [&](int step, const HiiStepReport&) {
            if (!quiet)
                std::cerr << "[hii] step " << step + 1 << "/" << times.size() << " ("
                          << std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                                 .count()
                          << " s)\n";
        },
        [&](int, NebulaVolume& volume) { storeStarColumns(volume, stars); });
    return path;
}

Scene withHiiRegionFiles(Scene scene, bool quiet)
{
    for (size_t i = 0; i < scene.nebulae.size(); ++i) {
        NebulaSettings& nebula = scene.nebulae[i];
        if (!nebula.hiiRegion.present) continue;
        nebula.dataFile = hiiRegionFile(nebula, quiet);
        // A problem found later in the cached file still points at the scene's table.
        nebula.dataLocation =
            scene.sourcePath + ": nebula[" + std::to_string(i) + "].hii_region (cached as)";
    }
    return scene;
}

}  // namespace nebula
