#include "scene/SceneClock.h"

#include <algorithm>
#include <cmath>

namespace nebula {

namespace {

// x mod period in [0, period), exactly 0 at every whole multiple of period (also negative ones:
// std::fmod is exact, and its -0 for negative multiples is not < 0). Adding period to a tiny
// negative remainder can round up to period itself, which belongs to the next period: 0.
double floorMod(double x, double period)
{
    double r = std::fmod(x, period);
    if (r < 0.0) r += period;
    return r < period ? r : 0.0;
}

ClockRange resolveRange(const ClockSettings& settings, ClockRange data)
{
    ClockRange range{settings.beginMyr.value_or(data.beginMyr),
                     settings.endMyr.value_or(data.endMyr)};
    if (range.endMyr >= range.beginMyr) return range;
    // The number the user wrote wins over the data's default (header comment).
    if (settings.endMyr && !settings.beginMyr)
        range.beginMyr = range.endMyr;
    else
        range.endMyr = range.beginMyr;
    return range;
}

}  // namespace

SceneClock::SceneClock(const ClockSettings& settings, ClockRange dataRange)
    : _range(resolveRange(settings, dataRange)),
      _startMyr(settings.startMyr.value_or(_range.beginMyr)),
      _rateMyrPerSecond(settings.rateMyrPerSecond),
      _mode(settings.mode)
{
}

double SceneClock::timeAtSeconds(double seconds) const
{
    const double begin = _range.beginMyr, end = _range.endMyr;
    const double length = end - begin;
    if (!(length > 0.0)) return begin;
    // Offset from begin, summed before begin is added back: with the default start it is
    // rate * seconds exactly, so whole periods come out exactly.
    const double offset = (_startMyr - begin) + _rateMyrPerSecond * seconds;
    // An offset that overflowed has no phase within a period (Once still clamps it); NaN (a
    // NaN seconds) has no place at all.
    if (std::isnan(offset) || (std::isinf(offset) && _mode != ClockMode::Once)) return begin;
    switch (_mode) {
        case ClockMode::Once:
            return std::clamp(begin + offset, begin, end);
        // min(): begin + phase can round up past end when end - begin rounded down.
        case ClockMode::Loop:
            return std::min(begin + floorMod(offset, length), end);
        case ClockMode::Bounce: {
            const double phase = floorMod(offset, 2.0 * length);
            return std::min(phase <= length ? begin + phase : begin + (2.0 * length - phase), end);
        }
    }
    return begin;
}

double SceneClock::timeAtFrame(int frame, double framesPerSecond) const
{
    if (!(framesPerSecond > 0.0)) return timeAtSeconds(0.0);
    return timeAtSeconds(double(frame) / framesPerSecond);
}

}  // namespace nebula
