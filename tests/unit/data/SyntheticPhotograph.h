#pragma once
// A photograph's corners for the photograph tests: 0.5 deg about (84, -5) (M42's field), oriented
// as m42.png: texture (0, 0), the last row's left end, is the south-east corner, so north is up
// and east left.

#include <cmath>
#include <string>

#include "data/NebulaPhotographs.h"

namespace nebula::test {

inline Photograph orionFieldPhotograph(const std::string& imageFile)
{
    const double ra = 84.0, dec = -5.0, h = 0.25, hRa = 0.25 / std::cos(dec * M_PI / 180);
    Photograph p;
    p.imageFile = imageFile;
    p.corners = {Equatorial{ra + hRa, dec - h}, Equatorial{ra - hRa, dec - h},
                 Equatorial{ra - hRa, dec + h}, Equatorial{ra + hRa, dec + h}};
    p.textureCoords = {glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(1, 1), glm::dvec2(0, 1)};
    return p;
}

}  // namespace nebula::test
