#pragma once
// Where the [milky_way] image is: the path written in the scene (relative to the scene file's
// folder), or, when none is written, the panorama tools/fetch-milky-way puts in
// catalogs/sky/milkyway.png, searched for in the scene file's folder and each folder above it
// (as [catalogs] finds catalogs/nebulae.csv), so scenes/ and tests/ find it without a path.

#include <string>

#include "scene/Scene.h"

namespace nebula {

// Relative to a folder searched: where tools/fetch-milky-way writes the panorama.
inline constexpr const char* kDefaultMilkyWayImage = "catalogs/sky/milkyway.png";

struct MilkyWayImageLookup {
    std::string path;   // the file to read; "" when not found
    std::string error;  // "" when found: "expected an existing image file, got ..."
};

MilkyWayImageLookup findMilkyWayImage(const Scene& scene);

}  // namespace nebula
