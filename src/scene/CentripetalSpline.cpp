#include "scene/CentripetalSpline.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

namespace nebula {
namespace {

// Gauss-Legendre nodes and weights on [-1, 1], 8 points (exact for polynomials of degree 15).
constexpr int kNodes = 8;
constexpr double kGaussX[kNodes] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                    -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                    0.7966664774136267,  0.9602898564975363};
constexpr double kGaussW[kNodes] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                    0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                    0.2223810344533745, 0.1012285362903763};
// Panels per integral: the speed of a segment whose neighbours are very unevenly spaced varies
// steeply near one end. On the test curve 4 panels left 1.3e-12 relative on such a segment and
// 8 panels leave 7e-16 (rounding), for twice the work.
constexpr int kPanels = 8;

}  // namespace

CentripetalSpline::CentripetalSpline(std::vector<glm::dvec3> points) : _points(std::move(points))
{
    if (_points.size() < 2)
        throw std::invalid_argument("CentripetalSpline: needs at least 2 points");
    const size_t n = _points.size();
    _extended.reserve(n + 2);
    _extended.push_back(2.0 * _points[0] - _points[1]);
    _extended.insert(_extended.end(), _points.begin(), _points.end());
    _extended.push_back(2.0 * _points[n - 1] - _points[n - 2]);

    std::vector<double> intervals(_extended.size() - 1);
    double largest = 0.0;
    for (size_t i = 0; i + 1 < _extended.size(); ++i) {
        intervals[i] = std::sqrt(glm::length(_extended[i + 1] - _extended[i]));  // alpha = 1/2
        largest = std::max(largest, intervals[i]);
    }
    // A floor relative to the curve's own scale, and a positive one even when all points coincide.
    const double floor = std::max(1e-12 * largest, 1e-300);
    _knots.assign(_extended.size(), 0.0);
    for (size_t i = 0; i < intervals.size(); ++i)
        _knots[i + 1] = _knots[i] + std::max(intervals[i], floor);

    _lengths.resize(segmentCount());
    for (size_t k = 0; k < segmentCount(); ++k) _lengths[k] = lengthTo(k, 1.0);
}

CentripetalSpline::Local CentripetalSpline::local(size_t segment) const
{
    // Extended index segment + 1 is the segment's start point.
    const glm::dvec3& p1 = _extended[segment + 1];
    const double t1 = _knots[segment + 1];
    return Local{_extended[segment] - p1, _extended[segment + 2] - p1, _extended[segment + 3] - p1,
                 _knots[segment] - t1,    _knots[segment + 2] - t1,    _knots[segment + 3] - t1};
}

// Barry & Goldman's pyramid (1988): three levels of linear interpolation between the knots,
// which for these knots is the Catmull-Rom curve; its derivative by the product rule level by
// level, so that position and derivative are the same polynomial.
CentripetalSpline::Pyramid CentripetalSpline::pyramid(const Local& c, double t)
{
    const glm::dvec3 p1(0.0);
    Pyramid l;
    l.a1 = ((0.0 - t) * c.p0 + (t - c.t0) * p1) / (0.0 - c.t0);
    l.a2 = ((c.t2 - t) * p1 + (t - 0.0) * c.p2) / (c.t2 - 0.0);
    l.a3 = ((c.t3 - t) * c.p2 + (t - c.t2) * c.p3) / (c.t3 - c.t2);
    l.b1 = ((c.t2 - t) * l.a1 + (t - c.t0) * l.a2) / (c.t2 - c.t0);
    l.b2 = ((c.t3 - t) * l.a2 + (t - 0.0) * l.a3) / (c.t3 - 0.0);
    return l;
}

glm::dvec3 CentripetalSpline::position(size_t segment, double u) const
{
    const Local c = local(segment);
    const double t = std::clamp(u, 0.0, 1.0) * c.t2;
    const Pyramid l = pyramid(c, t);
    const glm::dvec3 offset = ((c.t2 - t) * l.b1 + (t - 0.0) * l.b2) / (c.t2 - 0.0);
    return _extended[segment + 1] + offset;
}

glm::dvec3 CentripetalSpline::derivative(size_t segment, double u) const
{
    const Local c = local(segment);
    const double t = std::clamp(u, 0.0, 1.0) * c.t2;
    const Pyramid l = pyramid(c, t);
    const glm::dvec3 p1(0.0);
    const glm::dvec3 da1 = (p1 - c.p0) / (0.0 - c.t0);
    const glm::dvec3 da2 = (c.p2 - p1) / (c.t2 - 0.0);
    const glm::dvec3 da3 = (c.p3 - c.p2) / (c.t3 - c.t2);
    const glm::dvec3 db1 = (l.a2 - l.a1 + (c.t2 - t) * da1 + (t - c.t0) * da2) / (c.t2 - c.t0);
    const glm::dvec3 db2 = (l.a3 - l.a2 + (c.t3 - t) * da2 + (t - 0.0) * da3) / (c.t3 - 0.0);
    const glm::dvec3 dt = (l.b2 - l.b1 + (c.t2 - t) * db1 + (t - 0.0) * db2) / (c.t2 - 0.0);
    return dt * c.t2;  // dt/du = knot interval
}

double CentripetalSpline::lengthTo(size_t segment, double u) const
{
    const double end = std::clamp(u, 0.0, 1.0);
    const double panel = end / kPanels;
    double sum = 0.0;
    for (int p = 0; p < kPanels; ++p) {
        const double mid = (p + 0.5) * panel;
        for (int i = 0; i < kNodes; ++i)
            sum += kGaussW[i] * glm::length(derivative(segment, mid + 0.5 * panel * kGaussX[i]));
    }
    return 0.5 * panel * sum;
}

double CentripetalSpline::parameterAtLength(size_t segment, double length) const
{
    const double total = _lengths[segment];
    if (!(total > 0.0) || !(length > 0.0)) return 0.0;
    if (length >= total) return 1.0;
    const double tolerance = 1e-13 * total;
    double lo = 0.0, hi = 1.0;
    double u = length / total;  // exact for a segment travelled at constant speed
    for (int iteration = 0; iteration < 100; ++iteration) {
        const double error = lengthTo(segment, u) - length;
        if (std::fabs(error) <= tolerance) return u;
        if (error > 0.0)
            hi = u;
        else
            lo = u;
        const double speed = glm::length(derivative(segment, u));
        const double newton = speed > 0.0 ? u - error / speed : -1.0;
        u = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
        if (hi - lo <= 1e-16) return u;
    }
    return u;
}

}  // namespace nebula
