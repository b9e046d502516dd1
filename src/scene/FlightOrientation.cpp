#include "scene/FlightOrientation.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace nebula {
namespace {

constexpr double kDegrees = 3.14159265358979323846 / 180.0;

double dot4(const glm::dquat& a, const glm::dquat& b)
{
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

double norm4(const glm::dquat& q) { return std::sqrt(dot4(q, q)); }

glm::dquat normalized(const glm::dquat& q)
{
    const double n = norm4(q);
    return glm::dquat(q.w / n, q.x / n, q.y / n, q.z / n);
}

// log of a unit quaternion with w >= 0: the pure quaternion (0, axis * half-angle).
glm::dvec3 logUnit(const glm::dquat& q)
{
    const glm::dvec3 v(q.x, q.y, q.z);
    const double s = glm::length(v);
    if (!(s > 0.0)) return glm::dvec3(0.0);
    return v * (std::atan2(s, q.w) / s);
}

glm::dquat expPure(const glm::dvec3& v)
{
    const double angle = glm::length(v);
    // sin(a) / a to full precision near 0 (Taylor to a^4 below 1e-4, error < 1e-24).
    const double sinc = angle > 1e-4
                            ? std::sin(angle) / angle
                            : 1.0 - angle * angle / 6.0 + angle * angle * angle * angle / 120.0;
    return glm::dquat(std::cos(angle), v.x * sinc, v.y * sinc, v.z * sinc);
}

glm::dquat negated(const glm::dquat& q) { return glm::dquat(-q.w, -q.x, -q.y, -q.z); }

// slerp along the arc from a to b as given (no hemisphere choice).
glm::dquat slerpAsGiven(const glm::dquat& a, const glm::dquat& b, double h)
{
    // The angle between a and b as 4-vectors from atan2 of |a - b| and |a + b|: accurate
    // everywhere.
    const glm::dquat difference(a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z);
    const glm::dquat sum(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z);
    const double angle = 2.0 * std::atan2(norm4(difference), norm4(sum));
    double wa, wb;
    if (angle < 1e-6) {  // normalised lerp: its error in angle is O(angle^3) < 1e-18
        wa = 1.0 - h;
        wb = h;
    } else {
        const double sine = std::sin(angle);
        wa = std::sin((1.0 - h) * angle) / sine;
        wb = std::sin(h * angle) / sine;
    }
    return normalized(glm::dquat(wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y,
                                 wa * a.z + wb * b.z));
}

}  // namespace

glm::dvec3 orthonormalUp(const glm::dvec3& forward, const glm::dvec3& up)
{
    const glm::dvec3 f = glm::normalize(forward);
    glm::dvec3 candidate = up;
    const double upLength = glm::length(up);
    if (!(glm::length(glm::cross(f, up)) > 1e-12 * upLength)) {
        const glm::dvec3 a = glm::abs(f);
        candidate = (a.x <= a.y && a.x <= a.z) ? glm::dvec3(1.0, 0.0, 0.0)
                    : (a.y <= a.z)             ? glm::dvec3(0.0, 1.0, 0.0)
                                               : glm::dvec3(0.0, 0.0, 1.0);
    }
    // Gram-Schmidt; twice, so that the result is orthogonal to rounding even for a nearly
    // parallel up.
    glm::dvec3 u = candidate - glm::dot(candidate, f) * f;
    u = glm::normalize(u);
    u = glm::normalize(u - glm::dot(u, f) * f);
    return u;
}

glm::dvec3 rolledUp(const glm::dvec3& forward, const glm::dvec3& up, double rollDegrees)
{
    const glm::dvec3 f = glm::normalize(forward);
    const glm::dvec3 u = orthonormalUp(f, up);
    if (rollDegrees == 0.0) return u;
    const double a = rollDegrees * kDegrees;
    return glm::normalize(std::cos(a) * u + std::sin(a) * glm::cross(f, u));
}

glm::dquat orientationFromView(const glm::dvec3& forward, const glm::dvec3& up, double rollDegrees)
{
    const glm::dvec3 f = glm::normalize(forward);
    const glm::dvec3 u = rolledUp(f, up, rollDegrees);
    const glm::dvec3 right = glm::cross(f, u);
    // Columns: the images of the camera's +X (right), +Y (up), +Z (backwards).
    const glm::dmat3 frame(right, u, -f);
    return normalized(glm::quat_cast(frame));
}

glm::dvec3 forwardOf(const glm::dquat& q) { return glm::normalize(q * glm::dvec3(0.0, 0.0, -1.0)); }

glm::dvec3 upOf(const glm::dquat& q) { return glm::normalize(q * glm::dvec3(0.0, 1.0, 0.0)); }

glm::dquat slerpShortest(const glm::dquat& a, const glm::dquat& b, double h)
{
    return slerpAsGiven(a, dot4(a, b) < 0.0 ? negated(b) : b, h);
}

glm::dvec3 slerpDirection(const glm::dvec3& a, const glm::dvec3& b, double h)
{
    const double angle = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    if (angle < 1e-6) return glm::normalize((1.0 - h) * a + h * b);
    if (std::fabs(angle - 3.14159265358979323846) < 1e-9) {
        const glm::dvec3 axis = glm::cross(a, orthonormalUp(a, glm::dvec3(0.0, 0.0, 1.0)));
        const double turn = h * angle;
        return glm::normalize(std::cos(turn) * a + std::sin(turn) * glm::cross(axis, a));
    }
    const double sine = std::sin(angle);
    return glm::normalize(std::sin((1.0 - h) * angle) / sine * a + std::sin(h * angle) / sine * b);
}

void alignHemispheres(std::vector<glm::dquat>& keys)
{
    for (size_t i = 1; i < keys.size(); ++i)
        if (dot4(keys[i - 1], keys[i]) < 0.0) keys[i] = negated(keys[i]);
}

glm::dquat squadIntermediate(const glm::dquat& previous, const glm::dquat& current,
                             const glm::dquat& next)
{
    const glm::dquat inverse = glm::conjugate(current);
    glm::dquat toNext = inverse * next, toPrevious = inverse * previous;
    // The rotation, not the sign: each relative turn taken as at most pi.
    if (toNext.w < 0.0) toNext = negated(toNext);
    if (toPrevious.w < 0.0) toPrevious = negated(toPrevious);
    const glm::dvec3 tangent = -(logUnit(toNext) + logUnit(toPrevious)) / 4.0;
    glm::dquat s = normalized(current * expPure(tangent));
    return s;
}

glm::dquat squad(const glm::dquat& q1, const glm::dquat& q2, const glm::dquat& s1,
                 const glm::dquat& s2, double h)
{
    // Shortest arcs: with aligned keys and their intermediates (each within a quarter turn of its
    // key) the choice never flips within a segment, so this is Shoemake's curve.
    return slerpShortest(slerpShortest(q1, q2, h), slerpShortest(s1, s2, h), 2.0 * h * (1.0 - h));
}

double angleBetween(const glm::dquat& a, const glm::dquat& b)
{
    const glm::dquat relative = glm::conjugate(a) * b;
    const double s = glm::length(glm::dvec3(relative.x, relative.y, relative.z));
    return 2.0 * std::atan2(s, std::fabs(relative.w));
}

}  // namespace nebula
