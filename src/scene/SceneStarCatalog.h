#pragma once
// The [stars] catalogue of a scene, read once per process and shared: the loader resolves
// catalogue stars with it ([[nebula.star]] catalog, nebula members), the graph builder draws it,
// navigation offers its names. For a star octree it is the octree's named stars
// (data/StarOctreeCatalog.h, with StarCatalogLoad::octreeRecords): looked up as a flat
// catalogue's, drawn by the octree's field except where Scene::catalogStars places them. Keyed by
// path, size and modification time, so a file rewritten between two loads (the viewer's reload) is
// read again.

#include <glm/vec3.hpp>
#include <limits>
#include <memory>
#include <string>

#include "data/StarCatalog.h"

namespace nebula {

struct Scene;

// The catalogue at `path` (already resolved against the scene's folder). Never null; a failed
// load is returned (and cached) like a good one, with ok false and the reader's error.
std::shared_ptr<const StarCatalogLoad> sharedStarCatalog(const std::string& path);

// Where `star` is at the scene's [stars] epoch (J2000 when it has no proper motion): moved along
// its straight line through space (physics/proper_motion.h); a star without a parallax keeps
// kStarAtInfinityPc along its new direction.
glm::dvec3 starPositionAtEpoch(const Star& star, double epochJulianYear);

// A catalogue star as the scene draws it: moved to the epoch, or where Scene::catalogStars
// puts it (a nebula member, a star that lights a nebula), as bright as its V (or the light it
// sheds), drawn when bright enough for [stars] mag_limit or when a placement forces it.
struct DrawnCatalogStar {
    glm::dvec3 positionPc{0.0};
    double absMag = 0.0;                                             // absolute V at positionPc
    double temperatureK = std::numeric_limits<double>::quiet_NaN();  // NaN: the colour of B-V
    bool drawn = false;
    bool placed = false;  // Scene::catalogStars has it
};
// `index` is the star's position in the catalogue's stars() (what placements are keyed by).
DrawnCatalogStar drawnCatalogStar(const Scene& scene, const Star& star, size_t index);

// The scene's [stars] catalog path resolved against its folder (a flat catalogue or a star
// octree, whose named stars sharedStarCatalog reads); "" when it has none or when [stars]
// enabled = false.
std::string sceneStarCatalogPath(const Scene& scene);
// The [stars] catalog when it is a star octree (data/StarOctreeFile.h), else "".
std::string sceneStarOctreePath(const Scene& scene);

}  // namespace nebula
