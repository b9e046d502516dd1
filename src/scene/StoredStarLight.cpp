#include "scene/StoredStarLight.h"

#include <filesystem>
#include <sstream>

#include "data/InputError.h"
#include "physics/illumination.h"
#include "physics/star_transmittance.h"
#include "scene/NebulaOptics.h"
#include "scene/SceneLoader.h"
#include "scene/ScenePaths.h"

namespace nebula {

namespace {

namespace fs = std::filesystem;

// The same file, whether it exists yet or not.
bool samePath(const std::string& a, const std::string& b)
{
    std::error_code ea, eb;
    const fs::path pa = fs::weakly_canonical(fs::absolute(a), ea);
    const fs::path pb = fs::weakly_canonical(fs::absolute(b), eb);
    return !ea && !eb && pa == pb;
}

std::string nebulaList(const Scene& scene)
{
    std::string list;
    for (const NebulaSettings& n : scene.nebulae) list += (list.empty() ? "" : ", ") + n.name;
    return list.empty() ? "none" : list;
}

bool named(const NebulaSettings& nebula, const std::string& name)
{
    return nebula.name == name || (!nebula.catalog.empty() && nebula.catalog == name);
}

}  // namespace

void addStarLightOptions(CLI::App& command, StarLightOptions& options,
                         const std::string& sweptThrough)
{
    const std::string group =
        "Stored star light (the renderer then loads it instead of sweeping it)";
    command
        .add_option("--scene", options.scene,
                    "Scene file whose nebulae will read OUT: the light of their illuminating stars "
                    "is swept through " +
                        sweptThrough + " and stored")
        ->group(group);
    command
        .add_option("--nebula", options.nebulae,
                    "With --scene: a nebula (name or catalog id) whose stars to store, repeatable "
                    "(default: every "
                    "reflection/emission nebula whose data is OUT)")
        ->group(group);
}

StarsToStore starsToStore(const StarLightOptions& options, const std::string& outputPath)
{
    if (!options.nebulae.empty() && options.scene.empty())
        throw InputError("--nebula names a nebula of a scene: give the scene with --scene FILE");
    return options.scene.empty() ? StarsToStore{}
                                 : starsToStore(options.scene, options.nebulae, outputPath);
}

StarsToStore starsToStore(const std::string& scenePath, const std::vector<std::string>& nebulaNames,
                          const std::string& outputPath)
{
    const SceneLoadResult load = loadSceneFile(scenePath);
    if (!load.ok()) {
        std::string message = "--scene: the scene does not load:";
        for (const SceneError& e : load.errors) message += "\n  " + e.format();
        throw InputError(message);
    }
    const Scene& scene = load.scene;
    std::vector<const NebulaSettings*> chosen;
    for (const std::string& name : nebulaNames) {
        const NebulaSettings* found = nullptr;
        for (const NebulaSettings& n : scene.nebulae)
            if (named(n, name)) found = found ? found : &n;
        if (!found)
            throw InputError(
                "--nebula " + name + ": " + scenePath +
                " has no such [[nebula]] (name or catalog); it has: " + nebulaList(scene));
        if (found->opticsModel != OpticsModel::ReflectionEmission)
            throw InputError("--nebula " + name + ": " + scenePath +
                             ": uses emission-absorption optics, which has no illuminating stars");
        chosen.push_back(found);
    }
    if (nebulaNames.empty()) {
        for (const NebulaSettings& n : scene.nebulae)
            if (n.opticsModel == OpticsModel::ReflectionEmission && !n.dataFile.empty() &&
                samePath(resolveScenePath(scene, n.dataFile), outputPath))
                chosen.push_back(&n);
        if (chosen.empty())
            throw InputError("--scene " + scenePath +
                             ": no reflection/emission [[nebula]] has data = " + outputPath +
                             "; name the nebulae to light it with --nebula NAME (the scene has: " +
                             nebulaList(scene) + ")");
    }

    StarsToStore stars =
        starsOf(chosen, "scene " + fs::absolute(scenePath).lexically_normal().string() + ":");
    if (int(stars.positions.size()) > kNebulaFileMaxStoredStars)
        throw InputError("--scene " + scenePath + ": " + std::to_string(stars.positions.size()) +
                         " distinct illuminating stars; a nebula file stores at most " +
                         std::to_string(kNebulaFileMaxStoredStars) +
                         " (name fewer nebulae with --nebula)");
    return stars;
}

StarsToStore starsOf(const std::vector<const NebulaSettings*>& nebulae, const std::string& source)
{
    StarsToStore stars;
    std::ostringstream described;
    described << source;
    for (size_t i = 0; i < nebulae.size(); ++i) {
        const NebulaSettings& nebula = *nebulae[i];
        if (nebula.opticsModel != OpticsModel::ReflectionEmission) continue;
        const std::vector<NebulaStarSettings> settings = effectiveIlluminatingStars(nebula);
        for (const NebulaStarSettings& star : settings) {
            const glm::dvec3 position = starPositionTex(nebula, star);
            bool known = false;
            for (const glm::dvec3& p : stars.positions) known = known || p == position;
            if (known) continue;
            stars.positions.push_back(position);
            // One line per star in the file's star_names: a name's own line breaks become spaces.
            std::string name = star.name.empty() ? nebula.name + " star" : star.name;
            for (char& c : name)
                if (c == '\n' || c == '\r') c = ' ';
            stars.names.push_back(name);
        }
        described << (i ? ", " : " ") << "nebula " << nebula.name << " (" << settings.size()
                  << (settings.size() == 1 ? " star)" : " stars)");
    }
    stars.source = described.str();
    return stars;
}

void storeStarColumns(NebulaVolume& volume, const StarsToStore& stars,
                      const StarLightProgress& progress)
{
    const std::string method = opticalDepthSweepMethod();
    const int total = int(volume.levels.size() * stars.positions.size());
    int done = 0;
    for (VolumeLevel& level : volume.levels) {
        // Swept through the density as the file holds it (binary16) and the renderer reads it,
        // not through the float values before writing: a column of the other would differ.
        GridF d = level.density;
        quantizeToHalf(d);
        const DensityGridView density{d.nx(), d.ny(), d.nz(), d.values().data()};
        level.starColumns.clear();
        for (size_t s = 0; s < stars.positions.size(); ++s) {
            if (progress)
                progress(done, total,
                         "star light: " + stars.names[s] + " through " +
                             std::to_string(level.resolution()) + "^3");
            StoredStarColumn stored;
            stored.positionTex = stars.positions[s];
            stored.method = method;
            stored.column = GridF(d.nx(), d.ny(), d.nz());
            stored.column.values() = opticalColumnSweep(density, stars.positions[s]);
            level.starColumns.push_back(std::move(stored));
            ++done;
        }
    }
}

void describeStoredStars(NebulaFileMetadata& metadata, const StarsToStore& stars)
{
    metadata.starNames = stars.names;
    metadata.starLightSource = stars.source;
}

}  // namespace nebula
