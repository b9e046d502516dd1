#pragma once
// Multiple scattering (MultipleScattering.h) of a time-evolving nebula follows its time: the
// transport solve of the step nearest the time shown, its source level read from the nebula
// file and solved on a background thread at nice 19, swapped in when ready; offline frames
// (exact) wait for it. One step, not a blend of two: the term is a smooth, low-resolution
// addition to the light, and blending it would double its fetches; on a step the image is
// exactly that step's.

#include <future>
#include <memory>
#include <string>
#include <vector>

#include "data/TimeSteps.h"
#include "render/volume/MultipleScattering.h"
#include "scene/Scene.h"

namespace nebula {

class MultipleScatteringPlayback {
public:
    // solve: the nebula's, made from step 0; path: its nebula file.
    MultipleScatteringPlayback(std::shared_ptr<MultipleScattering> solve, std::string path,
                               const NebulaSettings& settings);
    ~MultipleScatteringPlayback();
    MultipleScatteringPlayback(const MultipleScatteringPlayback&) = delete;
    MultipleScatteringPlayback& operator=(const MultipleScatteringPlayback&) = delete;

    // The frame about to be drawn shows `shown`. exact: the passes show its nearest step before
    // the frame (throws std::runtime_error naming the file for a step that cannot be read); else
    // a background preparation is started or taken in, never waited for.
    void follow(const TimeBracket& shown, bool exact);

    int step() const { return _step; }            // the step whose solve is drawn
    std::string error() const { return _error; }  // a step that could not be read while streaming

private:
    struct Prepared {
        int step = -1;
        VolumeLevel source;
        DiffuseLightFields fields;
    };
    Prepared prepare(int step, int sweepThreads) const;
    void apply(Prepared prepared);

    std::shared_ptr<MultipleScattering> _solve;
    std::string _path;
    ReflectionEmissionOptics _optics;
    std::vector<IlluminatingStar> _stars;
    double _sizePc;
    int _step = 0;
    std::future<Prepared> _running;
    std::string _error;
};

}  // namespace nebula
