#pragma once
// Dynamic resolution for the interactive viewer: while the camera moves, lower the work of a
// frame (resolution scale and ray-cast steps) to hold a target frame time; once it has been still
// for stillSeconds, go straight back to full quality. Pure logic (no GL), unit-tested.
//
// The work of a frame is taken as proportional to pixels x steps, i.e. to c = s^2 * (steps /
// full steps) with s the resolution scale, and c is split evenly: s = c^(1/3) and steps = full *
// c^(1/3) (so a quarter of the resolution goes with a quarter of the steps at c = 1/64). Each
// moving frame multiplies c by (target / measured)^gain (gain < 1 damps the loop against the
// frame-to-frame noise of a shared machine), clamped to [cMin, 1]. The scale is quantised to
// kScaleQuantum so that render targets are not re-made every frame.

namespace nebula {

struct FrameQuality {
    double resolutionScale = 1.0;  // of the scene's [render] resolution_scale
    int steps = 128;
    bool full = true;  // the scene's own quality
};

class DynamicQuality {
public:
    static constexpr double kScaleQuantum = 0.05;

    // targetMs > 0: the frame time to hold while moving; fullSteps: the scene's [render] steps.
    DynamicQuality(double targetMs, int fullSteps, double minFraction = 1.0 / 64.0,
                   double stillSeconds = 0.3, double gain = 0.6);

    // After a frame that took frameMs, drawn at quality(): the quality of the next frame.
    // moving: whether the camera moved (or turned) this frame; now: a clock in seconds.
    FrameQuality update(double frameMs, bool moving, double nowSeconds);
    const FrameQuality& quality() const { return _quality; }
    double costFraction() const { return _cost; }

private:
    FrameQuality qualityOf(double cost) const;

    double _targetMs;
    int _fullSteps;
    double _minFraction, _stillSeconds, _gain;
    double _cost = 1.0;
    double _lastMoved = -1e300;
    FrameQuality _quality;
};

}  // namespace nebula
