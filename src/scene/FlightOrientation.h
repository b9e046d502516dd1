#pragma once
// Camera orientations of a flight as unit quaternions (glm::dquat), and their interpolation.
//
// Convention: the quaternion maps the camera's frame to the world as OpenGL's camera sees it: the
// camera looks along its -Z and its up is +Y, so
//     forwardOf(q) = q * (0, 0, -1),   upOf(q) = q * (0, 1, 0).
// Roll turns the up vector right-handedly about the view direction: +90 degrees turns up to the
// camera's right (forward x up), i.e. the camera banks right.
//
// Why not glm's own slerp / squad / intermediate: glm::slerp takes acos of the dot product (no
// precision for small angles, where a camera turns slowly) and does not renormalise its linear
// fallback; glm::squad uses glm::mix, which never takes the shorter arc; glm::intermediate uses
// glm::log, whose branch for a quaternion near -1 returns a meaningless value. The functions here
// take the angle from atan2 (exact near 0 and near pi), renormalise, and make the hemispheres
// consistent before any log.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace nebula {

// up made unit and orthogonal to the unit vector forward, in the plane of forward and up. Where
// up is (nearly, |up x forward| <= 1e-12 |up|) parallel to forward, or zero, the world axis least
// aligned with forward takes its place: a camera looking straight along its own up gets a
// deterministic up rather than NaN.
glm::dvec3 orthonormalUp(const glm::dvec3& forward, const glm::dvec3& up);

// orthonormalUp turned by rollDegrees about forward (sign as above).
glm::dvec3 rolledUp(const glm::dvec3& forward, const glm::dvec3& up, double rollDegrees);

// forward need not be unit (a look-at offset will do, > 0); up as for orthonormalUp.
glm::dquat orientationFromView(const glm::dvec3& forward, const glm::dvec3& up,
                               double rollDegrees = 0.0);
glm::dvec3 forwardOf(const glm::dquat& q);  // unit
glm::dvec3 upOf(const glm::dquat& q);       // unit, orthogonal to forwardOf(q)

// The shorter of the two arcs from a to b (q and -q are the same rotation), h in [0, 1];
// slerp(a, b, 0) == a, slerp(a, b, 1) == b or -b. Unit length to rounding.
glm::dquat slerpShortest(const glm::dquat& a, const glm::dquat& b, double h);

// The great-circle interpolation of unit vectors. Antiparallel vectors have no unique great
// circle: it turns about orthonormalUp(a, (0, 0, 1)) (any axis orthogonal to a would do).
glm::dvec3 slerpDirection(const glm::dvec3& a, const glm::dvec3& b, double h);

// Flips signs so that consecutive quaternions are in the same hemisphere (dot >= 0): after it
// every interpolation between neighbours takes the shorter arc, and the logs in
// squadIntermediate are of rotations of at most pi.
void alignHemispheres(std::vector<glm::dquat>& keys);

// Shoemake's squad (SIGGRAPH 1985): C1 across keys (for uniform key spacing) where slerp is only
// C0. The intermediate of key i:
//     s_i = q_i exp(-(log(q_i^-1 q_{i+1}) + log(q_i^-1 q_{i-1})) / 4)
glm::dquat squadIntermediate(const glm::dquat& previous, const glm::dquat& current,
                             const glm::dquat& next);
// squad(q1, q2, s1, s2, h) = slerp(slerp(q1, q2, h), slerp(s1, s2, h), 2 h (1 - h)); exactly q1
// at h = 0 (to rounding), q2 at h = 1.
glm::dquat squad(const glm::dquat& q1, const glm::dquat& q2, const glm::dquat& s1,
                 const glm::dquat& s2, double h);

// The rotation angle (radians, [0, pi]) between two orientations, for tests and diagnostics.
double angleBetween(const glm::dquat& a, const glm::dquat& b);

}  // namespace nebula
