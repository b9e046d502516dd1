#pragma once
// Ray / axis-aligned box intersection (slab method), used by the CPU reference integrator and
// mirrored in shaders/common/ray_box.glsl. Entry is clamped to t >= 0 so a camera inside the box
// starts its ray at the eye (thesis 3.5: ray origin at the camera, not at a near plane).

#include <glm/vec3.hpp>

namespace nebula {

struct RaySpan {
    bool hit = false;
    double tEnter = 0.0;  // >= 0
    double tExit = 0.0;   // > tEnter when hit
};

// Box [boxMin, boxMax]; direction need not be normalised (t is in units of |dir|).
// Components of dir equal to zero are handled (IEEE infinities in the slab test).
RaySpan intersectRayBox(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& boxMin,
                        const glm::dvec3& boxMax);

}  // namespace nebula
