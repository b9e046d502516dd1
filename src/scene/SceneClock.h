#pragma once
// The scene clock: nebula time (Myr) as a function of animation time, from the [clock] table.
// Pure arithmetic (no OSG) so that every mode can be tested at its edges; the renderer asks it
// for the time of each frame and brackets that time between two time steps (data/TimeSteps.h).
//
// The raw time is t = start + rate * seconds (start defaults to the range's begin). What happens
// outside [begin, end] is the mode's job:
//   once    clamps: the clock stops at whichever end it reaches;
//   loop    wraps into [begin, end): at end it is at begin again;
//   bounce  ping-pongs: begin -> end -> begin -> ... with period 2 (end - begin).
// The arithmetic is done on the offset from begin, so a start that lies outside the range, a
// negative rate and whole multiples of the period all land exactly where they should.
//
// The range. A begin or end the settings leave out comes from the data (the span of the
// nebulae's time steps). Where that puts end before begin (only begin_myr given, and it lies
// after the data's last step; or only end_myr, before the first), the time the settings give
// wins and the range shrinks to it: the user's number is the one they meant, the data's is
// only a default. Any range left with end < begin (a bad dataRange) is taken as empty at begin.
// An empty range (begin == end) always gives begin.

#include "scene/Scene.h"

namespace nebula {

struct ClockRange {
    double beginMyr = 0.0;
    double endMyr = 0.0;
};

class SceneClock {
public:
    // dataRange: the span of the nebulae's time steps, used where the settings give no begin/end.
    SceneClock(const ClockSettings& settings, ClockRange dataRange);

    double timeAtSeconds(double seconds) const;  // Myr
    // Frame f is at f / framesPerSecond seconds. A framesPerSecond that is not > 0 (the schema
    // refuses it) gives the time of frame 0: this is called per frame from the viewer, where an
    // exception must not escape.
    double timeAtFrame(int frame, double framesPerSecond) const;
    ClockRange range() const { return _range; }

private:
    ClockRange _range;
    double _startMyr = 0.0;
    double _rateMyrPerSecond = 0.0;
    ClockMode _mode = ClockMode::Loop;
};

}  // namespace nebula
