#pragma once
// Automatic exposure along an animation ([render] auto_exposure; issue 16): a smoothed,
// temporally stable eye adaptation that is a function of the camera path alone, never of the
// frames a process happened to render before (frame N is the same image whichever range, order
// or machine renders it).
//
// How: the frame's brightness is measured on "probe" frames at a fixed grid of frame numbers,
// every stepFrames() frames (a quarter of the adaptation time). A probe frame is rendered like
// any other frame of the sequence, so its measurement is a function of its frame number. The
// adapted brightness at grid point k is an exponential moving average of the probes at and
// before it (weights e^(-age / adaptation time), ages up to three adaptation times; before frame
// 0 the first probe stands in), which is what a first-order eye-adaptation filter computes,
// sampled on the grid. Frame N between grid points k G <= N < (k+1) G takes the adapted value
// interpolated linearly between grid points k-1 and k: continuous in N, and causal (it reads no
// probe after N), at the price of lagging a quarter of the adaptation time.
//
// Brightness: the mean of log2 luminance over the frame's lit pixels (Rec.709 luminance of the
// linear RGB, the pixels within 10 stops of the 99th-percentile luminance: the black sky and the
// faint halo tails do not drag it down). The exposure maps that brightness to `key` (0.18:
// middle grey, Reinhard et al. 2002's key value) and clamps to the +-20 stops of [render]
// exposure; the scene's (or a flight key's) exposure is added on top as a compensation.

#include <functional>
#include <optional>
#include <vector>

#include "physics/reference_integrator.h"  // HdrImage

namespace nebula {

// The brightness measure above; nullopt for a frame with no lit pixel.
std::optional<double> frameLog2Luminance(const HdrImage& image);

class AutoExposure {
public:
    AutoExposure(double key, double adaptationSeconds, double framesPerSecond);

    int stepFrames() const { return _step; }
    // The probe frames (ascending, >= 0) exposureStops(frame) reads.
    std::vector<int> probeFrames(int frame) const;
    // The adapted exposure of `frame` in stops (before compensation); probeLog2Luminance(p)
    // gives the measure of probe frame p (nullopt: nothing lit, counted as exactly at the key).
    double exposureStops(int frame,
                         const std::function<std::optional<double>(int)>& probeLog2Luminance) const;

private:
    double adaptedAtGridPoint(int k, const std::function<std::optional<double>(int)>& probe) const;

    double _log2Key;
    int _step;      // G: frames between probes
    int _window;    // grid points averaged (ages 0 .. _window - 1)
    double _decay;  // weight ratio between neighbouring grid points
};

}  // namespace nebula
