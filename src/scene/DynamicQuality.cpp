#include "scene/DynamicQuality.h"

#include <algorithm>
#include <cmath>

namespace nebula {

DynamicQuality::DynamicQuality(double targetMs, int fullSteps, double minFraction,
                               double stillSeconds, double gain)
    : _targetMs(targetMs),
      _fullSteps(std::max(1, fullSteps)),
      _minFraction(std::clamp(minFraction, 1e-6, 1.0)),
      _stillSeconds(stillSeconds),
      _gain(gain)
{
    _quality = qualityOf(1.0);
}

FrameQuality DynamicQuality::qualityOf(double cost) const
{
    FrameQuality q;
    const double f = std::cbrt(cost);
    q.resolutionScale =
        std::min(1.0, std::max(kScaleQuantum, std::round(f / kScaleQuantum) * kScaleQuantum));
    q.steps = std::max(1, int(std::lround(_fullSteps * f)));
    q.full = cost >= 1.0;
    if (q.full) {
        q.resolutionScale = 1.0;
        q.steps = _fullSteps;
    }
    return q;
}

FrameQuality DynamicQuality::update(double frameMs, bool moving, double nowSeconds)
{
    if (moving) _lastMoved = nowSeconds;
    if (nowSeconds - _lastMoved >= _stillSeconds) {
        _cost = 1.0;  // still: full quality at once
    } else if (frameMs > 0.0 && std::isfinite(frameMs)) {
        // The frame just measured was drawn at _quality; its cost is what the change scales.
        const double drawnCost = _quality.full
                                     ? 1.0
                                     : _quality.resolutionScale * _quality.resolutionScale *
                                           double(_quality.steps) / _fullSteps;
        _cost = std::clamp(drawnCost * std::pow(_targetMs / frameMs, _gain), _minFraction, 1.0);
    }
    _quality = qualityOf(_cost);
    return _quality;
}

}  // namespace nebula
