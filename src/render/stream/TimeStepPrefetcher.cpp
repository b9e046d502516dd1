#include "render/stream/TimeStepPrefetcher.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace nebula {

// The lowest priority but one: measured on llvmpipe (2 cores, both rasterising), a busy nice-19
// thread costs the frames ~8 %, a nice-0 one ~70 %. The rest of the CPU time goes to the steps.
void runAtBackgroundPriority()
{
    // Linux nice values are per thread; threads started from here inherit it.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
}

TimeStepPrefetcher::TimeStepPrefetcher(PrepareTimeStep prepare)
    : _prepare(std::move(prepare)), _worker([this] { run(); })
{
}

TimeStepPrefetcher::~TimeStepPrefetcher()
{
    {
        std::lock_guard<std::mutex> lock(_mutex);
        _stop = true;
    }
    _changed.notify_all();
    _worker.join();
}

void TimeStepPrefetcher::want(const std::vector<int>& steps)
{
    {
        std::lock_guard<std::mutex> lock(_mutex);
        _wanted = steps;
        // Unwanted steps go, except the latest one finished: a player that has fallen behind
        // (steps take longer to make than to play) still has it to show instead of nothing.
        for (auto it = _ready.begin(); it != _ready.end();) {
            const bool wanted = std::find(steps.begin(), steps.end(), it->first) != steps.end();
            it = wanted || it->first == _latest ? std::next(it) : _ready.erase(it);
        }
    }
    _changed.notify_all();
}

std::shared_ptr<PreparedTimeStep> TimeStepPrefetcher::take(int step)
{
    std::lock_guard<std::mutex> lock(_mutex);
    auto it = _ready.find(step);
    if (it == _ready.end()) return nullptr;
    std::shared_ptr<PreparedTimeStep> prepared = it->second;
    _ready.erase(it);
    // Taken means done: the worker must not make it again while the list still names it.
    _wanted.erase(std::remove(_wanted.begin(), _wanted.end(), step), _wanted.end());
    return prepared;
}

std::shared_ptr<PreparedTimeStep> TimeStepPrefetcher::wait(int step)
{
    std::unique_lock<std::mutex> lock(_mutex);
    if (std::find(_wanted.begin(), _wanted.end(), step) == _wanted.end())
        throw std::logic_error("TimeStepPrefetcher::wait: step " + std::to_string(step) +
                               " is not wanted");
    _changed.wait(lock, [&] { return _ready.count(step) || _failed.count(step); });
    auto failed = _failed.find(step);
    if (failed != _failed.end()) throw std::runtime_error(failed->second);
    std::shared_ptr<PreparedTimeStep> prepared = _ready[step];
    _ready.erase(step);
    _wanted.erase(std::remove(_wanted.begin(), _wanted.end(), step), _wanted.end());
    return prepared;
}

std::vector<int> TimeStepPrefetcher::readySteps() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    std::vector<int> steps;
    for (const auto& entry : _ready) steps.push_back(entry.first);
    return steps;
}

std::string TimeStepPrefetcher::error() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    return _failed.empty() ? std::string() : _failed.begin()->second;
}

double TimeStepPrefetcher::lastPrepareSeconds() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    return _lastPrepareSeconds;
}

int TimeStepPrefetcher::preparedCount() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    return _preparedCount;
}

void TimeStepPrefetcher::run()
{
    runAtBackgroundPriority();
    std::unique_lock<std::mutex> lock(_mutex);
    for (;;) {
        int next = -1;
        _changed.wait(lock, [&] {
            if (_stop) return true;
            for (int step : _wanted)
                if (!_ready.count(step) && !_failed.count(step)) {
                    next = step;
                    return true;
                }
            return false;
        });
        if (_stop) return;
        lock.unlock();
        std::shared_ptr<PreparedTimeStep> prepared;
        std::string failure;
        const auto start = std::chrono::steady_clock::now();
        try {
            prepared = std::make_shared<PreparedTimeStep>(_prepare(next));
            prepared->step = next;
        } catch (const std::exception& e) {
            failure = e.what();
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        lock.lock();
        _lastPrepareSeconds = seconds;
        if (!failure.empty()) {
            _failed[next] = failure;
        } else {
            ++_preparedCount;
            // Kept even when no longer wanted (the clock moved on meanwhile): as the latest, until
            // the next one is finished or the player takes it.
            if (_latest >= 0 && _latest != next &&
                std::find(_wanted.begin(), _wanted.end(), _latest) == _wanted.end())
                _ready.erase(_latest);
            _ready[next] = prepared;
            _latest = next;
        }
        _changed.notify_all();
    }
}

}  // namespace nebula
