#include "scene/FlightTiming.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nebula {
namespace {

// The cubic Hermite on [0, 1] from 0 to 1 with end slopes m0, m1, and its derivative.
double hermiteUnit(double x, double m0, double m1)
{
    const double x2 = x * x, x3 = x2 * x;
    return (3.0 * x2 - 2.0 * x3) + m0 * (x3 - 2.0 * x2 + x) + m1 * (x3 - x2);
}

double hermiteUnitDerivative(double x, double m0, double m1)
{
    const double x2 = x * x;
    return (6.0 * x - 6.0 * x2) + m0 * (3.0 * x2 - 4.0 * x + 1.0) + m1 * (3.0 * x2 - 2.0 * x);
}

// PCHIP's one-sided end slope (a three-point formula), kept of the sign of the first secant and
// within three times it, Fritsch-Carlson's monotone region.
double endSlope(double h0, double h1, double delta0, double delta1)
{
    double slope = ((2.0 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
    if (slope * delta0 <= 0.0) return 0.0;
    if (delta0 * delta1 <= 0.0 && std::fabs(slope) > 3.0 * std::fabs(delta0)) return 3.0 * delta0;
    return slope;
}

}  // namespace

bool easesIn(FlightEase ease) { return ease == FlightEase::In || ease == FlightEase::InOut; }
bool easesOut(FlightEase ease) { return ease == FlightEase::Out || ease == FlightEase::InOut; }

FlightEase easeOf(bool restAtStart, bool restAtEnd)
{
    if (restAtStart) return restAtEnd ? FlightEase::InOut : FlightEase::In;
    return restAtEnd ? FlightEase::Out : FlightEase::None;
}

double easeFraction(FlightEase ease, double x)
{
    const double clamped = std::clamp(x, 0.0, 1.0);
    if (ease == FlightEase::None) return clamped;
    return hermiteUnit(clamped, easesIn(ease) ? 0.0 : 1.0, easesOut(ease) ? 0.0 : 1.0);
}

double easeFractionDerivative(FlightEase ease, double x)
{
    if (!(x >= 0.0 && x <= 1.0)) return 0.0;
    if (ease == FlightEase::None) return 1.0;
    return hermiteUnitDerivative(x, easesIn(ease) ? 0.0 : 1.0, easesOut(ease) ? 0.0 : 1.0);
}

ArcLengthTiming::ArcLengthTiming(std::vector<double> times, std::vector<double> distances,
                                 std::vector<bool> restAtKey)
    : _times(std::move(times)), _distances(std::move(distances))
{
    const size_t n = _times.size();
    if (n < 2 || _distances.size() != n || restAtKey.size() != n)
        throw std::invalid_argument(
            "ArcLengthTiming: needs >= 2 keys, as many distances and flags");
    std::vector<double> h(n - 1), delta(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
        h[i] = _times[i + 1] - _times[i];
        if (!(h[i] > 0.0))
            throw std::invalid_argument("ArcLengthTiming: key times must be strictly increasing");
        if (_distances[i + 1] < _distances[i])
            throw std::invalid_argument("ArcLengthTiming: distances must not decrease");
        delta[i] = (_distances[i + 1] - _distances[i]) / h[i];
    }
    _slopes.assign(n, 0.0);
    if (n == 2) {
        _slopes[0] = _slopes[1] = delta[0];
    } else {
        _slopes[0] = endSlope(h[0], h[1], delta[0], delta[1]);
        _slopes[n - 1] = endSlope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
        for (size_t i = 1; i + 1 < n; ++i) {
            if (delta[i - 1] * delta[i] <= 0.0) continue;  // a resting interval next to it
            // Fritsch-Butland: weighted harmonic mean, never above 3 times the smaller secant.
            const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
            _slopes[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
        }
    }
    for (size_t i = 0; i < n; ++i)
        if (restAtKey[i]) _slopes[i] = 0.0;
}

size_t ArcLengthTiming::intervalOf(double time) const
{
    const auto after = std::upper_bound(_times.begin(), _times.end(), time);
    const size_t i = size_t(std::max<std::ptrdiff_t>(after - _times.begin() - 1, 0));
    return std::min(i, _times.size() - 2);
}

double ArcLengthTiming::distanceAt(double time) const
{
    if (!(time > _times.front())) return _distances.front();
    if (!(time < _times.back())) return _distances.back();
    const size_t i = intervalOf(time);
    const double h = _times[i + 1] - _times[i];
    const double x = (time - _times[i]) / h;
    const double ds = _distances[i + 1] - _distances[i];
    if (!(ds > 0.0)) return _distances[i];
    // In the unit square the end slopes are m * h / ds.
    return _distances[i] + ds * hermiteUnit(x, _slopes[i] * h / ds, _slopes[i + 1] * h / ds);
}

double ArcLengthTiming::speedAt(double time) const
{
    if (!(time >= _times.front() && time <= _times.back())) return 0.0;
    const size_t i = intervalOf(time);
    const double h = _times[i + 1] - _times[i];
    const double x = (time - _times[i]) / h;
    const double ds = _distances[i + 1] - _distances[i];
    if (!(ds > 0.0)) return 0.0;
    return ds / h * hermiteUnitDerivative(x, _slopes[i] * h / ds, _slopes[i + 1] * h / ds);
}

}  // namespace nebula
