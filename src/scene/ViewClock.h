#pragma once
// The interactive viewer's animation time (`nebula view`, issue 18): play and pause, a rate
// that doubles, halves and reverses, and single-frame steps. The frame it shows is the scene's
// animation frame at that time, so a time-evolving nebula shows what `nebula render` writes for
// that frame (the scene clock is a function of the frame, scene/SceneClock.h).

namespace nebula {

class ViewClock {
public:
    static constexpr double kMaxRate = 64.0;  // x animation time; and 1 / kMaxRate at the least

    explicit ViewClock(double framesPerSecond);

    // Moves the time by dt (s of wall clock) times the rate while playing; never before 0.
    void advance(double dtSeconds);
    void togglePlay() { _playing = !_playing; }
    void faster();  // |rate| x 2, up to kMaxRate
    void slower();  // |rate| / 2, down to 1 / kMaxRate
    void reverse() { _rate = -_rate; }
    // Pauses and moves by whole frames (negative: back), not before frame 0.
    void step(int frames);

    // The animation frame shown: the time in frames, rounded; >= 0.
    int frame() const;
    double seconds() const { return _seconds; }
    double rate() const { return _rate; }
    bool playing() const { return _playing; }

private:
    double _framesPerSecond;
    double _seconds = 0.0;
    double _rate = 1.0;
    bool _playing = true;
};

}  // namespace nebula
