#pragma once
// Background preparation of a time-evolving nebula's steps (NebulaPlayback): one worker thread
// reads a step from its nebula file, sweeps the star light through it and packs the texels,
// ahead of the frame that needs it. The worker runs at the lowest priority but one (nice 19,
// inherited by the sweep's threads) so that on a machine whose cores the renderer also uses
// (llvmpipe) the frames keep them; on a GPU machine the cores are free and it runs at full speed.
// Memory stays bounded: only steps still wanted are kept once prepared.

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/volume/NebulaDrawable.h"

namespace nebula {

// One step, ready to upload into the slot textures of NebulaPlayback.
struct PreparedTimeStep {
    int step = -1;
    // Shared, not copied, into the upload tasks: a copy of 32 MiB on the frame's thread would be
    // the hitch streaming is there to avoid.
    std::shared_ptr<const TexelUpload> volume;      // the drawable's volume texture layout
    std::shared_ptr<const TexelUpload> starDepths;  // reflection with two or more stars; else null
    double occupiedRadius = 0.0;
};

// Puts the calling thread (and the threads it starts) at nice 19: background preparation that
// must leave the cores to the frames.
void runAtBackgroundPriority();

// Makes one step; throws std::runtime_error (naming the file) for a bad one.
using PrepareTimeStep = std::function<PreparedTimeStep(int step)>;

class TimeStepPrefetcher {
public:
    explicit TimeStepPrefetcher(PrepareTimeStep prepare);
    ~TimeStepPrefetcher();  // stops the worker after the step in progress
    TimeStepPrefetcher(const TimeStepPrefetcher&) = delete;
    TimeStepPrefetcher& operator=(const TimeStepPrefetcher&) = delete;

    // The steps wanted now, most urgent first; replaces the previous list. Prepared steps not in
    // it are dropped but for the latest finished, so at most steps.size() + 1 are held.
    void want(const std::vector<int>& steps);
    // A prepared step, taken out; null while it is not ready (or was not wanted).
    std::shared_ptr<PreparedTimeStep> take(int step);
    // Blocks until `step` (which must be wanted) is prepared, then takes it; throws
    // std::runtime_error with the failure when it could not be prepared.
    std::shared_ptr<PreparedTimeStep> wait(int step);

    // Steps prepared and not taken yet (wanted ones, and perhaps the latest finished).
    std::vector<int> readySteps() const;
    // The first failure ("" when none): a step the worker could not prepare is not retried.
    std::string error() const;
    int preparedCount() const;  // steps prepared since construction (statistics)
    // Wall time the last step took to prepare (0 before the first): how far ahead to aim.
    double lastPrepareSeconds() const;

private:
    void run();

    PrepareTimeStep _prepare;
    mutable std::mutex _mutex;
    std::condition_variable _changed;
    std::vector<int> _wanted;
    std::map<int, std::shared_ptr<PreparedTimeStep>> _ready;
    std::map<int, std::string> _failed;
    int _latest = -1;  // the step finished last
    int _preparedCount = 0;
    double _lastPrepareSeconds = 0.0;
    bool _stop = false;
    std::thread _worker;  // last: started once everything above exists
};

}  // namespace nebula
