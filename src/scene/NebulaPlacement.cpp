#include "scene/NebulaPlacement.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "physics/coordinates.h"

namespace nebula {

glm::dmat4 worldFromTexture(const NebulaSettings& nebula)
{
    const glm::dvec3 angles = glm::radians(nebula.rotationDegrees);
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), nebula.position);
    m = glm::rotate(m, angles.z, glm::dvec3(0, 0, 1));
    m = glm::rotate(m, angles.y, glm::dvec3(0, 1, 0));
    m = glm::rotate(m, angles.x, glm::dvec3(1, 0, 0));
    m = glm::scale(m, glm::dvec3(nebula.sizePc));
    return glm::translate(m, glm::dvec3(-0.5));
}

glm::dvec3 rotationFacingTheSun(double raDeg, double decDeg)
{
    const SkyBasis sky = skyBasis(raDeg, decDeg);
    // The columns of R = Rz(c) Ry(b) Rx(a) are where the cube's x, y and z axes go.
    const glm::dvec3 x = -sky.east, y = sky.north, z = -sky.toward;
    // R's rows: R[row][col]; with R = Rz Ry Rx, R[2][0] = -sin b, R[2][1] = cos b sin a,
    // R[2][2] = cos b cos a, R[1][0] = sin c cos b, R[0][0] = cos c cos b.
    const double b = std::asin(std::clamp(-x.z, -1.0, 1.0));
    const double a = std::atan2(y.z, z.z);
    const double c = std::atan2(x.y, x.x);
    return glm::degrees(glm::dvec3(a, b, c));
}

}  // namespace nebula
