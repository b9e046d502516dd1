#include "scene/SceneStarCatalog.h"

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <map>
#include <mutex>
#include <tuple>

#include "physics/coordinates.h"
#include "physics/proper_motion.h"
#include "scene/Scene.h"
#include "scene/ScenePaths.h"

namespace nebula {

std::shared_ptr<const StarCatalogLoad> sharedStarCatalog(const std::string& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    const auto time = fs::last_write_time(path, ec).time_since_epoch().count();
    using Key = std::tuple<std::string, std::uintmax_t, long long>;
    static std::mutex mutex;
    static std::map<Key, std::shared_ptr<const StarCatalogLoad>> loaded;
    const Key key{path, ec ? 0 : size, ec ? 0 : (long long)time};
    std::lock_guard<std::mutex> lock(mutex);
    auto& entry = loaded[key];
    // Reading holds the lock: two threads asking for the same catalogue wait for one read
    // rather than both reading it (this runs at scene set-up, never per frame).
    if (!entry) entry = std::make_shared<const StarCatalogLoad>(loadStarCatalog(path));
    return entry;
}

glm::dvec3 starPositionAtEpoch(const Star& star, double epochJulianYear)
{
    if (epochJulianYear == 2000.0 || !std::isfinite(star.pmRaCosDecMasPerYr) ||
        !std::isfinite(star.pmDecMasPerYr))
        return star.positionPc;
    StellarAstrometry j2000;
    j2000.raDeg = star.raDeg;
    j2000.decDeg = star.decDeg;
    j2000.parallaxMas = star.atInfinity ? 0.0 : star.parallaxMas;
    j2000.pmRaCosDecMasPerYr = star.pmRaCosDecMasPerYr;
    j2000.pmDecMasPerYr = star.pmDecMasPerYr;
    const StellarAstrometry moved = propagateFromJ2000(j2000, epochJulianYear);
    const double distance = star.atInfinity || !(moved.parallaxMas > 0.0)
                                ? glm::length(star.positionPc)
                                : distancePcFromParallaxMas(moved.parallaxMas);
    return positionPcFromRaDec(moved.raDeg, moved.decDeg, distance);
}

std::string sceneStarCatalogPath(const Scene& scene)
{
    if (!scene.stars.present || !scene.stars.enabled || scene.stars.catalog.empty()) return "";
    return resolveScenePath(scene, scene.stars.catalog);
}

}  // namespace nebula
