#pragma once
// What the [overlay] draws, in world space: constellation figures as segments between the
// [stars] catalogue's stars where they are drawn (Scene::catalogStars applied), and labels for
// figures, named stars and the scene's nebulae. The renderer projects them each frame
// (render/sky/SkyOverlay.h); nothing here knows about GL.

#include <glm/vec3.hpp>
#include <limits>
#include <string>
#include <vector>

#include "scene/Scene.h"

namespace nebula {

struct OverlaySegment {
    glm::dvec3 a{0.0}, b{0.0};  // world pc
};

enum class OverlayLabelKind { Constellation, Star, Nebula };

struct OverlayLabel {
    OverlayLabelKind kind = OverlayLabelKind::Star;
    std::string text;
    glm::dvec3 positionPc{0.0};
    double absMag = std::numeric_limits<double>::quiet_NaN();  // stars: named when bright enough
    double radiusPc = 0.0;  // nebulae: the name goes below a sphere this big
};

struct SkyOverlayContent {
    std::vector<OverlaySegment> segments;
    std::vector<OverlayLabel> labels;
    double starNamesMagLimit = 2.0;
    bool empty() const { return segments.empty() && labels.empty(); }
};

struct SkyOverlayLoad {
    bool ok = false;
    std::string error;  // names the scene key and the file
    SkyOverlayContent content;
};

SkyOverlayLoad skyOverlayContent(const Scene& scene);

// Where [overlay] sky_culture points, or the repository's catalogs/stellarium/skycultures/western
// searched upward from the scene's folder; "" with `error` set when there is none.
std::string findSkyCulture(const Scene& scene, std::string& error);

}  // namespace nebula
