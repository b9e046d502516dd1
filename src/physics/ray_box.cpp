#include "physics/ray_box.h"

#include <algorithm>
#include <limits>

namespace nebula {

RaySpan intersectRayBox(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& boxMin,
                        const glm::dvec3& boxMax)
{
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double tNear = -kInf;
    double tFar = kInf;
    for (int i = 0; i < 3; ++i) {
        // A zero component would give 0 * inf = NaN in the IEEE slab test when the origin lies
        // exactly on a face plane (a ray grazing a face), so decide that slab directly: the
        // ray is inside it for all t or for none. The box is closed, so "on the face" is inside.
        if (dir[i] == 0.0) {
            if (origin[i] < boxMin[i] || origin[i] > boxMax[i]) return {};
            continue;
        }
        const double inv = 1.0 / dir[i];
        double t0 = (boxMin[i] - origin[i]) * inv;
        double t1 = (boxMax[i] - origin[i]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        tNear = std::max(tNear, t0);
        tFar = std::min(tFar, t1);
    }
    RaySpan span;
    span.tEnter = std::max(tNear, 0.0);  // camera inside: start at the eye (thesis 3.5)
    span.tExit = tFar;
    // tFar stays infinite only for dir == 0, which is no ray at all. A span of zero length
    // (touching an edge or corner, or the box entirely behind the origin) is a miss.
    span.hit = tFar < kInf && span.tExit > span.tEnter;
    return span.hit ? span : RaySpan{};
}

}  // namespace nebula
