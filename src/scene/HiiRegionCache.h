#pragma once
// The HII regions scenes ask for ([nebula.hii_region]) as nebula files in the cache folder of
// ScatteringTableCache ($NEBULA_CACHE_DIR, else the XDG cache): generated once, with progress on
// stderr (100 steps of 128^3 take about a minute on two cores), named by a hash of every
// parameter and the generator's version, written atomically, reused by every later render.
// A cached file that cannot be read or has other steps is made again. The file stores the light
// of the nebula's illuminating stars (StoredStarLight.h), so playback streams its steps without
// sweeping them; their positions are part of the name: a star moved makes the region again.

#include <string>

#include "scene/Scene.h"

namespace nebula {

// The file of `nebula`'s [nebula.hii_region] (a cube of its size_pc, lit by its stars);
// generates it when missing. Throws InputError for parameters the generator refuses,
// std::runtime_error when the cache cannot be written.
std::string hiiRegionFile(const NebulaSettings& nebula, bool quiet);

// `scene` with every [nebula.hii_region] nebula's `data` set to its file.
Scene withHiiRegionFiles(Scene scene, bool quiet);

}  // namespace nebula
