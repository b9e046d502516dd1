#include "app/ExrCamera.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace nebula {

glm::dmat4 exrWorldToCamera(const CameraPose& pose)
{
    const glm::dvec3 f = pose.forward();
    const glm::dvec3 up = pose.trueUp();
    const glm::dvec3 right = glm::normalize(glm::cross(f, up));
    glm::dmat4 m(1.0);  // m[column][row]
    for (int c = 0; c < 3; ++c) {
        m[c][0] = right[c];
        m[c][1] = up[c];
        m[c][2] = f[c];
    }
    m[3][0] = -glm::dot(right, pose.eye);
    m[3][1] = -glm::dot(up, pose.eye);
    m[3][2] = -glm::dot(f, pose.eye);
    return m;
}

glm::dmat4 exrWorldToNdc(const CameraPose& pose, double fovYDegrees, double aspect,
                         double orthoHeightPc, double glNdcShiftX)
{
    glm::dmat4 p(0.0);  // camera -> homogeneous NDC, p[column][row]
    if (orthoHeightPc > 0.0) {
        // x_ndc = 1/2 + x / width, y_ndc = 1/2 - y / height, w = 1.
        p[0][0] = 1.0 / (orthoHeightPc * aspect);
        p[1][1] = -1.0 / orthoHeightPc;
        p[3][0] = 0.5;
        p[3][1] = 0.5;
        p[3][3] = 1.0;
        p[3][0] += 0.5 * glNdcShiftX;  // EXR's NDC spans 1 where GL's spans 2
    } else {
        // x_ndc = 1/2 + x / (2 z tan_x), y_ndc = 1/2 - y / (2 z tan_y), w = z; z_ndc = 1/z.
        const double tanY = std::tan(glm::radians(fovYDegrees) / 2.0);
        const double tanX = tanY * aspect;
        p[0][0] = 0.5 / tanX;
        p[1][1] = -0.5 / tanY;
        p[2][0] = 0.5 + 0.5 * glNdcShiftX;  // EXR's NDC spans 1 where GL's spans 2
        p[2][1] = 0.5;
        p[3][2] = 1.0;
        p[2][3] = 1.0;
    }
    return p * exrWorldToCamera(pose);
}

}  // namespace nebula
