#include "render/MultipleScatteringPlayback.h"

#include <algorithm>
#include <stdexcept>

#include "data/NebulaFile.h"
#include "render/LevelTexels.h"
#include "render/TimeStepPrefetcher.h"
#include "scene/NebulaOptics.h"

namespace nebula {

MultipleScatteringPlayback::MultipleScatteringPlayback(
    std::shared_ptr<MultipleScatteringLevels> levels, std::string path,
    const NebulaSettings& settings, VolumeTextureFormat format)
    : _levels(std::move(levels)),
      _path(std::move(path)),
      _optics(reflectionOptics(settings)),
      _stars(illuminatingStars(settings)),
      _format(format)
{
    const NebulaFileReadResult info = readNebulaFileInfo(_path);
    if (!info.ok()) throw std::runtime_error(info.error);
    _fileResolutions = info.info.resolutions;
}

MultipleScatteringPlayback::~MultipleScatteringPlayback()
{
    if (_running.valid()) _running.wait();
}

MultipleScatteringPlayback::Prepared MultipleScatteringPlayback::prepare(int step,
                                                                         int sweepThreads) const
{
    Prepared prepared;
    prepared.step = step;
    for (int k = 1; k <= _levels->levels(); ++k) {
        const int resolution = _levels->level(k).resolution();
        if (std::find(_fileResolutions.begin(), _fileResolutions.end(), resolution) !=
            _fileResolutions.end()) {
            NebulaFileReadResult read = readNebulaFileLevel(_path, step, resolution);
            if (!read.ok()) throw std::runtime_error(read.error);
            prepared.levels.push_back(std::move(read.volume.levels.front()));
        } else {
            // Below the file's coarsest level: halved on, as the passes' own levels were.
            std::vector<VolumeLevel> finer{prepared.levels.back()};
            prepared.levels.push_back(passLevels(finer, 1).front());
        }
    }
    prepared.light = sweepLevels(prepared.levels, _optics, _stars, sweepThreads);
    return prepared;
}

void MultipleScatteringPlayback::apply(Prepared prepared)
{
    _levels->setLevels(std::move(prepared.levels), prepared.light, _format);
    _step = prepared.step;
}

void MultipleScatteringPlayback::follow(const TimeBracket& shown, bool exact)
{
    const int wanted = shown.blend < 0.5 ? shown.lower : shown.upper;
    if (_running.valid() &&
        (exact || _running.wait_for(std::chrono::seconds(0)) == std::future_status::ready)) {
        try {
            Prepared prepared = _running.get();
            apply(std::move(prepared));
        } catch (const std::runtime_error& e) {
            if (exact) throw;
            if (_error.empty()) _error = e.what();  // streaming: keep the last good step
        }
    }
    if (wanted == _step || _running.valid() || !_error.empty()) return;
    if (exact) {
        apply(prepare(wanted, 0));
        return;
    }
    _running = std::async(std::launch::async, [this, wanted] {
        runAtBackgroundPriority();
        return prepare(wanted, backgroundSweepThreads());
    });
}

}  // namespace nebula
