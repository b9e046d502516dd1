#include "scene/ZoomPanPath.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nebula {

double zoomPanMetricLength(double du, double dw, double w, double rho)
{
    return std::sqrt(rho * rho * du * du + dw * dw / (rho * rho)) / w;
}

ZoomPanPath::ZoomPanPath(double w0, double w1, double u1, double rho)
    : _w0(w0), _w1(w1), _u1(u1), _rho(rho)
{
    if (!(w0 > 0.0) || !(w1 > 0.0) || !(u1 >= 0.0) || !(rho > 0.0) || !std::isfinite(w0) ||
        !std::isfinite(w1) || !std::isfinite(u1) || !std::isfinite(rho))
        throw std::invalid_argument("ZoomPanPath: needs w0, w1, rho > 0 and u1 >= 0, all finite");
    const double rho2 = rho * rho;
    // (w1 - w0)(w1 + w0) keeps its relative precision when w1 ~ w0; w1^2 - w0^2 would not.
    const double zoomTerm = (w1 - w0) * (w1 + w0);
    // eps < limit, asked without dividing so that a zero zoom change needs no case of its own.
    if (u1 == 0.0 || rho2 * u1 < kPureZoomBelowEps * std::sqrt(std::fabs(zoomTerm))) {
        _pureZoom = true;
        _length = std::fabs(std::log(w1 / w0)) / rho;
        return;
    }
    const double panTerm = rho2 * rho2 * u1 * u1;
    const double b0 = (zoomTerm + panTerm) / (2.0 * w0 * rho2 * u1);  // paper eq. 10
    const double b1 = (zoomTerm - panTerm) / (2.0 * w1 * rho2 * u1);
    _r0 = -std::asinh(b0);  // = ln(-b0 + sqrt(b0^2 + 1)), paper eq. 11
    const double r1 = -std::asinh(b1);
    _length = (r1 - _r0) / rho;
}

double ZoomPanPath::zoomAt(double s) const
{
    const double t = std::clamp(s, 0.0, _length);
    if (_pureZoom) return _w0 * std::exp((_w1 >= _w0 ? 1.0 : -1.0) * _rho * t);
    return _w0 * std::cosh(_r0) / std::cosh(_rho * t + _r0);
}

double ZoomPanPath::panFraction(double s) const
{
    if (_pureZoom) {
        if (!(_length > 0.0)) return 0.0;  // no zoom, and a pan too small to be a path
        const double k = _w1 >= _w0 ? 2.0 * _rho : -2.0 * _rho;
        const double t = std::clamp(s, 0.0, _length);
        // (w^2 - w0^2) / (w1^2 - w0^2) without the cancellation of w^2 - w0^2 near s = 0.
        return std::clamp(std::expm1(k * t) / std::expm1(k * _length), 0.0, 1.0);
    }
    return std::clamp(panAt(s) / _u1, 0.0, 1.0);
}

double ZoomPanPath::panAt(double s) const
{
    if (_pureZoom) return _u1 * panFraction(s);
    const double rs = _rho * std::clamp(s, 0.0, _length);
    return _w0 / (_rho * _rho) * std::sinh(rs) / std::cosh(rs + _r0);
}

}  // namespace nebula
