#pragma once
// The HII regions scenes ask for ([nebula.hii_region]) as nebula files in the cache folder of
// ScatteringTableCache ($NEBULA_CACHE_DIR, else the XDG cache): generated once, with progress on
// stderr (100 steps of 128^3 take about a minute on two cores), named by a hash of every
// parameter and the generator's version, written atomically, reused by every later render.
// A cached file that cannot be read or has other steps is made again.

#include <string>

#include "scene/Scene.h"

namespace nebula {

// The file of `region` for a cube of sizePc; generates it when missing. Throws InputError for
// parameters the generator refuses, std::runtime_error when the cache cannot be written.
std::string hiiRegionFile(const HiiRegionSettings& region, double sizePc, bool quiet);

// `scene` with every [nebula.hii_region] nebula's `data` set to its file.
Scene withHiiRegionFiles(Scene scene, bool quiet);

}  // namespace nebula
