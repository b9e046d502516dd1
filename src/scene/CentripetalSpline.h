#pragma once
// A centripetal Catmull-Rom spline (alpha = 1/2) through a list of points: the curve of a run of
// spline keys of a camera flight (Flight.h). Centripetal, because the uniform (alpha 0) and
// chordal (alpha 1) variants overshoot or form cusps and loops where the keys are unevenly spaced,
// and the centripetal one provably does neither within a segment (Yuksel, Schaefer & Keyser,
// "Parameterization and applications of Catmull-Rom curves", CAD 2011).
//
// Segment k runs from point k to point k + 1; its local parameter u runs over [0, 1]. The knot
// interval of segment k is |P[k+1] - P[k]|^(1/2); the curve is C1 in the knot parameter
// t = t_k + u * knotInterval(k), so a derivative in u must be divided by the knot interval before
// two segments' derivatives can be compared.
//
// Ends: a phantom point is reflected through each end point (P[-1] = 2 P[0] - P[1], likewise at
// the far end), so that a two-point spline is the straight segment travelled at constant speed.
//
// Consecutive duplicate points give a zero-length segment. The loader refuses them (a camera
// cannot arrive at a key it is already at), but the math must not turn them into NaN: knot
// intervals are floored at 1e-12 of the largest one, so a zero-length segment is a constant point
// and its neighbours stay finite (their end tangent there tends to zero).
//
// Arc length: composite Gauss-Legendre (8 panels x 8 nodes per segment). The integrand |C'(u)|
// is the square root of a quartic, smooth except near a zero of the speed; on the test curve the
// segment length agrees with a 2e5-panel Simpson reference to 7e-16 relative, i.e. to rounding
// (FlightSplineTest asserts 1e-14). The inverse, parameterAtLength, uses Newton's method on that
// same quadrature, falling back to bisection whenever a Newton step leaves the bracket, so it
// converges also where the speed vanishes.

#include <cstddef>
#include <glm/vec3.hpp>
#include <vector>

namespace nebula {

class CentripetalSpline {
public:
    // points.size() >= 2 (throws std::invalid_argument otherwise).
    explicit CentripetalSpline(std::vector<glm::dvec3> points);

    size_t segmentCount() const { return _points.size() - 1; }
    const std::vector<glm::dvec3>& points() const { return _points; }
    double knotInterval(size_t segment) const { return _knots[segment + 2] - _knots[segment + 1]; }

    // u in [0, 1] (clamped). position(k, 0) is exactly point k.
    glm::dvec3 position(size_t segment, double u) const;
    glm::dvec3 derivative(size_t segment, double u) const;  // d position / du

    double segmentLength(size_t segment) const { return _lengths[segment]; }
    double lengthTo(size_t segment, double u) const;  // arc length from u = 0 to u
    // The u at which lengthTo(segment, u) == length; length is clamped to [0, segmentLength].
    // Absolute error in arc length <= 1e-13 * segmentLength (plus rounding).
    double parameterAtLength(size_t segment, double length) const;

private:
    // The four control points of a segment relative to its start point (so that a curve 10 kpc
    // from the origin keeps its 1e-6 pc detail) and their knots relative to the segment's start.
    struct Local {
        glm::dvec3 p0, p2, p3;  // p1 is the origin
        double t0, t2, t3;      // t1 = 0
    };
    Local local(size_t segment) const;
    // The first two levels of Barry & Goldman's pyramid at local knot time t (position and
    // derivative both start from them).
    struct Pyramid {
        glm::dvec3 a1, a2, a3, b1, b2;
    };
    static Pyramid pyramid(const Local& c, double t);

    std::vector<glm::dvec3> _points;
    std::vector<glm::dvec3> _extended;  // phantom, points..., phantom
    std::vector<double> _knots;         // one per extended point
    std::vector<double> _lengths;
};

}  // namespace nebula
