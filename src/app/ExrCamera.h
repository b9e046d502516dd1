#pragma once
// The camera of a frame as OpenEXR's standard attributes describe it (ImfStandardAttributes.h),
// so a compositor can place 3D elements over our frames:
//   worldToCamera: world (the scene's frame, pc) to a left-handed camera space with +x right,
//     +y up in the image and +z the viewing direction, origin at the eye;
//   worldToNDC: world to the image plane, (0, 0) the top-left and (1, 1) the bottom-right corner
//     of the display window, after the homogeneous divide (z is to be discarded).
// OpenEXR multiplies row vectors (p * M); the matrices here are glm's column-vector ones, whose
// memory layout is exactly the row-vector matrix Imath expects (glm m[i][j] = Imath x[i][j]).

#include <glm/mat4x4.hpp>

#include "scene/CameraPath.h"

namespace nebula {

glm::dmat4 exrWorldToCamera(const CameraPose& pose);
// Perspective with vertical field of view fovYDegrees, or orthographic orthoHeightPc tall when
// that is > 0; aspect = width / height. glNdcShiftX: the image shifted by that much of GL's
// [-1, 1] NDC (a stereo eye's off-axis frustum, OffscreenRenderer::setCamera).
glm::dmat4 exrWorldToNdc(const CameraPose& pose, double fovYDegrees, double aspect,
                         double orthoHeightPc, double glNdcShiftX = 0.0);

}  // namespace nebula
