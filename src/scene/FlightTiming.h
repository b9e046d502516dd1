#pragma once
// When a flight is where: maps from animation time to progress along a segment or a run of them.
//
// A run of spline segments is timed as a whole so that the camera's speed is continuous across
// its keys: the distance travelled s(t) is a monotone C1 cubic Hermite through the points
// (t_i, s_i), s_i the cumulative arc length at key i (Fritsch & Carlson, "Monotone piecewise
// cubic interpolation", SIAM J. Numer. Anal. 17, 1980, with the weighted harmonic mean of
// Fritsch & Butland 1984 for the slopes, as in PCHIP: it satisfies Fritsch-Carlson's monotonicity
// conditions by construction, so the camera never backs up). At a key where the camera rests
// (an eased key) the slope is set to 0, which keeps the interpolant monotone and C1.
//
// A single FlyTo or Orbit segment is timed by easeFraction: the cubic Hermite on [0, 1] from 0 to
// 1 whose end slopes are 0 at an eased end and 1 at the other. The same family as above, so an
// eased key looks the same on every kind of segment; its end slope 1 at an uneased end is the
// speed of the uneased segment (u = x), so the ease changes the pace only near the eased end.
// Compared with a sine ease it is a polynomial (exact derivative, no trigonometry) and it peaks
// lower (1.5 against pi/2 for InOut); it is C1 and monotone for every ease (slopes 0 and 1 keep
// alpha^2 + beta^2 <= 9, Fritsch-Carlson's region).

#include <vector>

#include "scene/Flight.h"

namespace nebula {

class ArcLengthTiming {
public:
    // times strictly increasing, distances non-decreasing, restAtKey[i] when the camera is at rest
    // at key i; all three the same size, >= 2 (throws std::invalid_argument otherwise).
    ArcLengthTiming(std::vector<double> times, std::vector<double> distances,
                    std::vector<bool> restAtKey);

    double distanceAt(double time) const;  // clamped to the ends; exactly distances[i] at times[i]
    double speedAt(double time) const;     // d distance / d time; 0 outside the ends
    double slopeAtKey(size_t key) const { return _slopes[key]; }

private:
    size_t intervalOf(double time) const;
    std::vector<double> _times, _distances, _slopes;
};

// u(x) on [0, 1], x the fraction of the segment's time: u(0) = 0, u(1) = 1, monotone, C1; its
// derivative is 0 at an eased end (In: x = 0, Out: x = 1, InOut: both) and 1 at an uneased one.
double easeFraction(FlightEase ease, double x);
double easeFractionDerivative(FlightEase ease, double x);  // du/dx

// Whether a segment with this ease starts / ends at rest.
bool easesIn(FlightEase ease);
bool easesOut(FlightEase ease);
// The ease that rests at whichever ends are asked to.
FlightEase easeOf(bool restAtStart, bool restAtEnd);

}  // namespace nebula
