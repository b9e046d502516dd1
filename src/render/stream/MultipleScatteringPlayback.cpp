#include "render/stream/MultipleScatteringPlayback.h"

#include <algorithm>
#include <stdexcept>

#include "data/NebulaFile.h"
#include "render/stream/TimeStepPrefetcher.h"
#include "render/volume/LevelTexels.h"
#include "scene/NebulaOptics.h"

namespace nebula {

MultipleScatteringPlayback::MultipleScatteringPlayback(std::shared_ptr<MultipleScattering> solve,
                                                       std::string path,
                                                       const NebulaSettings& settings)
    : _solve(std::move(solve)),
      _path(std::move(path)),
      _optics(reflectionOptics(settings)),
      _stars(illuminatingStars(settings)),
      _sizePc(settings.sizePc)
{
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
    // The file holds every level of the pyramid, so the step's source level is read as it is.
    NebulaFileReadResult read = readNebulaFileLevel(_path, step, _solve->source().resolution());
    if (!read.ok()) throw std::runtime_error(read.error);
    prepared.source = std::move(read.volume.levels.front());
    prepared.fields =
        solveNebulaDiffuseLight(prepared.source, _optics, _stars, _sizePc, sweepThreads);
    return prepared;
}

void MultipleScatteringPlayback::apply(Prepared prepared)
{
    _solve->setSource(std::move(prepared.source), std::move(prepared.fields), _stars);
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
        } catch (const std::exception& e) {  // a step that cannot be read, or no memory for it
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
