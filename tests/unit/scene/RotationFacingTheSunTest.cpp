// The rotation a reconstructed nebula is placed with (scene/NebulaPlacement.h): its cube faces
// the Sun as its photograph does, composed exactly as the renderer composes rotation_deg.

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "physics/coordinates.h"
#include "scene/NebulaPlacement.h"

namespace nebula {
namespace {

TEST(RotationFacingTheSun, TheCubeFacesTheSunNorthUpWestRight)
{
    for (const auto& [ra, dec] :
         {std::pair{83.82, -5.39}, std::pair{0.5, 10.0}, std::pair{359.5, -60.0},
          std::pair{200.0, 75.0}, std::pair{270.0, 0.0}}) {
        NebulaSettings n;
        n.position = unitVectorFromRaDec(ra, dec) * 400.0;
        n.sizePc = 2.0;
        n.rotationDegrees = rotationFacingTheSun(ra, dec);
        const glm::dmat4 m = worldFromTexture(n);
        const auto axis = [&](int i) { return glm::normalize(glm::dvec3(m[i])); };
        const glm::dvec3 toNebula = unitVectorFromRaDec(ra, dec);
        const glm::dvec3 east = glm::normalize(glm::cross(glm::dvec3(0, 0, 1), toNebula));
        const glm::dvec3 north = glm::cross(toNebula, east);
        // 1e-12: double rounding through degrees and back.
        EXPECT_LT(glm::length(axis(2) + toNebula), 1e-12) << ra << " " << dec;  // +z to the Sun
        EXPECT_LT(glm::length(axis(1) - north), 1e-12) << ra << " " << dec;     // +y north
        EXPECT_LT(glm::length(axis(0) + east), 1e-12) << ra << " " << dec;      // +x west
    }
}

}  // namespace
}  // namespace nebula
