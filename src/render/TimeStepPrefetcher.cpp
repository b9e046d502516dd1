#include "render/TimeStepPrefetcher.h"

#include <algorithm>
#include <stdexcept>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace nebula {

namespace {

// The lowest priority but one: measured on llvmpipe (2 cores, both rasterising), a busy nice-19
// thread costs the frames ~8 %, a nice-0 one ~70 %. The rest of the CPU time goes to the steps.
constexpr int kPrefetchNice = 19;

}  // namespace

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
        for (auto it = _ready.begin(); it != _ready.end();)
            it = std::find(steps.begin(), steps.end(), it->first) == steps.end() ? _ready.erase(it)
                                                                                 : std::next(it);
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

std::string TimeStepPrefetcher::error() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    return _failed.empty() ? std::string() : _failed.begin()->second;
}

int TimeStepPrefetcher::preparedCount() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    return _preparedCount;
}

void TimeStepPrefetcher::run()
{
    // Linux nice values are per thread; threads started from here inherit it.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kPrefetchNice);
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
        _inProgress = next;
        lock.unlock();
        std::shared_ptr<PreparedTimeStep> prepared;
        std::string failure;
        try {
            prepared = std::make_shared<PreparedTimeStep>(_prepare(next));
            prepared->step = next;
        } catch (const std::exception& e) {
            failure = e.what();
        }
        lock.lock();
        _inProgress = -1;
        if (!failure.empty()) {
            _failed[next] = failure;
        } else {
            ++_preparedCount;
            // Kept only while still wanted: a scrub may have moved on meanwhile.
            if (std::find(_wanted.begin(), _wanted.end(), next) != _wanted.end())
                _ready[next] = prepared;
        }
        _changed.notify_all();
    }
}

}  // namespace nebula
