// Stellarium's textures.json (data/NebulaPhotographs.h, through data/LenientJson.h), and the
// sky <-> pixel mapping of every photograph it accepts.
#include <cmath>

#include "FuzzTarget.h"
#include "data/NebulaPhotographs.h"

NEBULA_FUZZ_TARGET(nebula_photographs)
{
    const nebula::fuzz::InputFile file("nebula_photographs", data, size, ".json");
    const nebula::NebulaPhotographsLoad load = nebula::loadNebulaPhotographs(file.path);
    if (!load.ok) return 0;
    for (const nebula::Photograph& p : load.set.photographs) {
        nebula::PhotographMapping mapping;
        std::string error;
        if (!mapping.build(p, 64, 48, error)) continue;
        // Round trips through the corners and the centre must stay finite.
        for (const nebula::Equatorial& corner : p.corners) {
            const glm::dvec2 px = mapping.skyToPixel(corner.raDeg, corner.decDeg);
            if (std::isfinite(px.x) && std::isfinite(px.y)) (void)mapping.pixelToSky(px);
        }
        (void)mapping.containsSky(mapping.centre().raDeg, mapping.centre().decDeg);
    }
    return 0;
}
