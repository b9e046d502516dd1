#pragma once
// The multiple-scattering passes (MultipleScatteringPasses.h) of a time-evolving nebula follow
// its time: they draw the levels of the step nearest the time shown, read from the nebula file
// (its own coarse levels, halved on below 16^3) and swept on a background thread at nice 19,
// swapped in when ready; offline frames (exact) wait for them. The passes draw one step, not a
// blend of two: their term is a smooth, low-resolution addition to the light, and blending it
// would double the passes' fetches; on a step the image is exactly that step's.

#include <future>
#include <memory>
#include <string>
#include <vector>

#include "data/TimeSteps.h"
#include "render/MultipleScatteringPasses.h"
#include "scene/Scene.h"

namespace nebula {

class MultipleScatteringPlayback {
public:
    // levels: the nebula's passes, made from step 0; path: its nebula file.
    MultipleScatteringPlayback(std::shared_ptr<MultipleScatteringLevels> levels, std::string path,
                               const NebulaSettings& settings, VolumeTextureFormat format);
    ~MultipleScatteringPlayback();
    MultipleScatteringPlayback(const MultipleScatteringPlayback&) = delete;
    MultipleScatteringPlayback& operator=(const MultipleScatteringPlayback&) = delete;

    // The frame about to be drawn shows `shown`. exact: the passes show its nearest step before
    // the frame (throws std::runtime_error naming the file for a step that cannot be read); else
    // a background preparation is started or taken in, never waited for.
    void follow(const TimeBracket& shown, bool exact);

    int step() const { return _step; }    // the step the passes draw
    std::string error() const { return _error; }  // a step that could not be read while streaming

private:
    struct Prepared {
        int step = -1;
        std::vector<VolumeLevel> levels;
        std::vector<std::vector<StarTransmittanceField>> light;
    };
    Prepared prepare(int step, int sweepThreads) const;
    void apply(Prepared prepared);

    std::shared_ptr<MultipleScatteringLevels> _levels;
    std::string _path;
    ReflectionEmissionOptics _optics;
    std::vector<IlluminatingStar> _stars;
    std::vector<int> _fileResolutions;  // finest first
    VolumeTextureFormat _format;
    int _step = 0;
    std::future<Prepared> _running;
    std::string _error;
};

}  // namespace nebula
