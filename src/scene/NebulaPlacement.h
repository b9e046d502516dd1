#pragma once
// Where a nebula's volume sits: the map from texture space (the unit cube) to world space (pc).
// One definition, used by the scene graph and the CPU reference alike.

#include <glm/mat4x4.hpp>

#include "scene/Scene.h"

namespace nebula {

// worldFromTexture = T(position) * Rz * Ry * Rx * S(size_pc) * T(-0.5): the cube is centred on
// position, rotated about world x, then world y, then world z (degrees), edge size_pc.
glm::dmat4 worldFromTexture(const NebulaSettings& nebula);

// The rotation_deg that turns a cube at (raDeg, decDeg) to face the Sun as a photograph of it
// does: its +z axis toward the Sun, +y toward the celestial north pole (as projected on the
// sky there), +x toward the west, i.e. to the right in a north-up picture seen from the Sun.
// A volume reconstructed from a photograph (data/PhotoReconstruction.h: pixel (i, j) is the
// column x = i, y = N - 1 - j, seen from +z) is placed with it. Undefined at the poles (|dec|
// > 89.9999 deg): there +y is taken toward RA 180 deg.
glm::dvec3 rotationFacingTheSun(double raDeg, double decDeg);

}  // namespace nebula
