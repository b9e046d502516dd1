#pragma once
// The star light nebula prep and nebula gen store in the file they write (--scene, --nebula):
// the optical column from each illuminating star of the scene's nebulae that will read the file
// to every voxel of every level (data/NebulaVolume.h StoredStarColumn), so that the renderer
// loads it instead of sweeping the light (docs/nebula-file.md, "Stored star light").

#include <CLI/CLI.hpp>
#include <functional>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "data/NebulaFile.h"
#include "data/NebulaVolume.h"
#include "scene/Scene.h"

namespace nebula {

struct StarsToStore {
    std::vector<glm::dvec3> positions;  // unit-cube coordinates, each star once
    std::vector<std::string> names;     // one per position
    std::string source;                 // "scene /abs/path.toml: nebula M42 (1 star), ..."
    bool empty() const { return positions.empty(); }
};

// The --scene and --nebula options that prep and gen share.
struct StarLightOptions {
    std::string scene;                 // store the light of this scene's stars; "" = none
    std::vector<std::string> nebulae;  // whose stars (default: those reading the output)
};

// Adds them to `command` in their own help group; `sweptThrough` says what is swept ("every
// level", "every level (and step)").
void addStarLightOptions(CLI::App& command, StarLightOptions& options,
                         const std::string& sweptThrough);

// The stars they name for `outputPath` (none without --scene). Throws InputError for --nebula
// without --scene, and for what the overload below refuses.
StarsToStore starsToStore(const StarLightOptions& options, const std::string& outputPath);

// The stars of the reflection/emission nebulae of `scenePath` named by `nebulaNames` (a
// nebula's name or catalogue id), or, with no names, of those whose `data` is `outputPath`.
// Throws InputError naming the scene, the nebula or the option: a scene that does not load, a
// name it lacks, a nebula with emission-absorption optics (no stars), none reading the output,
// more stars than a file stores.
StarsToStore starsToStore(const std::string& scenePath, const std::vector<std::string>& nebulaNames,
                          const std::string& outputPath);

// The illuminating stars of `nebulae` (reflection/emission ones), each distinct position once,
// with `source` ("scene FILE:") followed by the nebulae's names.
StarsToStore starsOf(const std::vector<const NebulaSettings*>& nebulae, const std::string& source);

// Sweeps every star's column through every level of `volume` (all cores) and attaches them.
// progress(done, total, detail) is told before each sweep.
using StarLightProgress = std::function<void(int done, int total, const std::string& detail)>;
void storeStarColumns(NebulaVolume& volume, const StarsToStore& stars,
                      const StarLightProgress& progress = {});

// The names and source into a file's metadata.
void describeStoredStars(NebulaFileMetadata& metadata, const StarsToStore& stars);

}  // namespace nebula
