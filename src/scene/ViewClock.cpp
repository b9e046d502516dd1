#include "scene/ViewClock.h"

#include <algorithm>
#include <cmath>

namespace nebula {

ViewClock::ViewClock(double framesPerSecond) : _framesPerSecond(framesPerSecond) {}

void ViewClock::advance(double dtSeconds)
{
    if (_playing) _seconds = std::max(0.0, _seconds + dtSeconds * _rate);
}

void ViewClock::faster()
{
    _rate = std::copysign(std::min(kMaxRate, 2.0 * std::abs(_rate)), _rate);
}

void ViewClock::slower()
{
    _rate = std::copysign(std::max(1.0 / kMaxRate, 0.5 * std::abs(_rate)), _rate);
}

void ViewClock::step(int frames)
{
    _playing = false;
    // From the frame shown, so a step lands exactly on a frame.
    _seconds = std::max(0, frame() + frames) / _framesPerSecond;
}

int ViewClock::frame() const { return int(std::lround(_seconds * _framesPerSecond)); }

}  // namespace nebula
