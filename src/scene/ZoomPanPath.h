#pragma once
// The optimal zoom-and-pan path of van Wijk & Nuij, "Smooth and efficient zooming and panning"
// (InfoVis 2003): how a FlyTo segment of a camera flight crosses orders of magnitude of distance.
//
// The view is a point (u, w): u the pan, the distance travelled along the straight line from the
// first look-at point to the second (0 to u1), and w the zoom, here the camera's distance to its
// look-at point (the paper's "width of the view" is proportional to it at a fixed field of view).
// rho trades zooming against panning: large rho zooms out further before panning.
//
// The metric. The paper's path is a geodesic, parametrised by arc length s, of
//     ds^2 = (rho^2 du^2 + dw^2 / rho^2) / w^2,
// the hyperbolic half-plane with u scaled by rho^2 (zoomPanMetricLength): moving the view by its
// own width, or changing its width by a factor e^rho, costs the same. One checks it on the closed
// form below: with z = rho s + r0 and A = w0 cosh r0,
//     w = A / cosh z,   du/ds = A / (rho cosh^2 z),   dw/ds = -rho A tanh z / cosh z,
// so rho (du/ds) / w = 1 / cosh z and (dw/ds) / (rho w) = -tanh z, whose squares sum to 1.
// Travelling s at a constant rate is therefore constant perceived speed.
//
// The closed form (paper eqs. 9-11 with b_i, r_i, S as there):
//     b_i = (w1^2 - w0^2 + (-1)^i rho^4 u1^2) / (2 w_i rho^2 u1),
//     r_i = ln(-b_i + sqrt(b_i^2 + 1)),   S = (r1 - r0) / rho,
//     w(s) = w0 cosh r0 / cosh(rho s + r0),
//     u(s) = w0 / rho^2 (cosh r0 tanh(rho s + r0) - sinh r0).
// Written that way u cancels catastrophically when the pan is small against the change of zoom
// (|b| large, cosh r0 huge, tanh(rho s + r0) - tanh r0 tiny). So: r_i = -asinh(b_i) (the same
// number, no cancellation), and u(s) = w0 / rho^2 sinh(rho s) / cosh(rho s + r0) (from
// tanh z - tanh r0 = sinh(z - r0) / (cosh z cosh r0)); w keeps the paper's form, a ratio of two
// cosh that are each accurate (the expanded cosh(rho s) + tanh r0 sinh(rho s) is not).
//
// The degenerate case, u1 ~ 0 (the paper's pure zoom): w = w0 exp(k rho s), k = sign(w1 - w0),
// S = |ln(w1 / w0)| / rho. A tiny but nonzero pan is still made, so that the path ends exactly on
// the second look-at point: the limit of the closed form as u1 -> 0 is
//     u(s) = u1 (w(s)^2 - w0^2) / (w1^2 - w0^2) = u1 expm1(2 k rho s) / expm1(2 k rho S).
// The small parameter is eps = rho^2 u1 / sqrt|w1^2 - w0^2|: expanding the closed form, it
// differs from the degenerate one by O(eps^2) relative in u, w and S, whatever the zoom ratio
// (a threshold on |b| alone would not do: the error there grows with (w1 / w0)^2). The degenerate
// form is used for eps < 1e-8, where the two agree to ~1e-16 (FlightZoomPanTest checks continuity
// across the switch); above it |b| <= 1e8 w_max / w_min, so cosh(r) cannot overflow for any
// ratio of distances below 1e290.
// With u1 == 0 and w0 == w1 nothing moves: S = 0.

namespace nebula {

// The length element of the metric above: ds for a step (du, dw) at zoom w.
double zoomPanMetricLength(double du, double dw, double w, double rho);

class ZoomPanPath {
public:
    // w0, w1 > 0, u1 >= 0, rho > 0 (throws std::invalid_argument otherwise).
    ZoomPanPath(double w0, double w1, double u1, double rho = 1.42);

    double length() const { return _length; }  // S, in the metric
    // s in [0, S] (clamped). panAt(0) == 0 and zoomAt(0) == w0 exactly; at S they meet u1, w1
    // to rounding (FlightZoomPanTest states the error).
    double panAt(double s) const;   // u(s)
    double zoomAt(double s) const;  // w(s)
    // u(s) / u1, in [0, 1]: how far the pan has gone. With u1 == 0 and a change of zoom it is the
    // limit of that ratio, (w^2 - w0^2) / (w1^2 - w0^2); with no motion at all, 0.
    double panFraction(double s) const;
    bool isPureZoom() const { return _pureZoom; }

    // eps = rho^2 u1 / sqrt|w1^2 - w0^2| below which the pure-zoom form is used (top of this file).
    static constexpr double kPureZoomBelowEps = 1e-8;

private:
    double _w0, _w1, _u1, _rho;
    bool _pureZoom = false;
    double _r0 = 0.0, _length = 0.0;
};

}  // namespace nebula
