#include "render/stream/StarOctreeStreamer.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "data/StarOctreeCatalog.h"
#include "physics/photometry_stars.h"

namespace nebula {

std::vector<StarSprite> starOctreeSprites(const StarOctreeNode& node,
                                          const std::vector<StarOctreeStar>& stars,
                                          const StarOctreeSpriteOptions& options)
{
    std::vector<StarSprite> sprites;
    sprites.reserve(stars.size());
    const std::vector<uint64_t>& hidden = options.hiddenRecords;
    auto nextHidden = std::lower_bound(hidden.begin(), hidden.end(), node.firstStar);
    for (size_t k = 0; k < stars.size(); ++k) {
        if (nextHidden != hidden.end() && *nextHidden == node.firstStar + k) {
            ++nextHidden;
            continue;
        }
        const StarOctreeStar& s = stars[k];
        sprites.push_back({starOctreePositionAtEpoch(node, s, options.epochJulianYear),
                           double(s.absMag), tabulatedStarColourFromBv(double(s.bv))});
    }
    return sprites;
}

StarOctreeStreamer::StarOctreeStreamer(std::shared_ptr<const StarOctreeFile> file,
                                       uint64_t budgetBytes, bool background,
                                       StarOctreeSpriteOptions sprites)
    : _file(std::move(file)), _spriteOptions(std::move(sprites)), _budget(budgetBytes)
{
    _entries.resize(_file->nodes().size());
    _stats.budgetBytes = budgetBytes;
    if (background) _thread = std::thread([this] { worker(); });
}

StarOctreeStreamer::~StarOctreeStreamer()
{
    {
        std::lock_guard<std::mutex> lock(_mutex);
        _stop = true;
    }
    _wake.notify_all();
    if (_thread.joinable()) _thread.join();
}

void StarOctreeStreamer::release(uint32_t node)
{
    Entry& e = _entries[node];
    if (e.state == State::Resident) {
        _evicted.push_back(node);
        _stats.residentStars -= _file->nodes()[node].starCount;
    }
    if (e.state == State::Ready)
        _ready.erase(std::remove(_ready.begin(), _ready.end(), node), _ready.end());
    if (e.state == State::Queued)
        _queue.erase(std::remove(_queue.begin(), _queue.end(), node), _queue.end());
    std::vector<StarSprite>().swap(e.sprites);
    e.state = State::Absent;
    _stats.admittedBytes -= bytesOf(node);
    ++_stats.evictions;
}

void StarOctreeStreamer::update(const std::vector<SelectedStarNode>& wanted, bool wait)
{
    std::unique_lock<std::mutex> lock(_mutex);
    ++_frame;
    for (const SelectedStarNode& w : wanted) _entries[w.node].lastWanted = _frame;
    // Queued nodes no longer wanted give their room back first (nothing was spent on them).
    for (size_t k = 0; k < _queue.size();) {
        const uint32_t node = _queue[k];
        if (_entries[node].lastWanted < _frame) {
            release(node);  // erases it from the queue
            --_stats.evictions;
        } else {
            ++k;
        }
    }
    // Eviction candidates, least recently wanted first, computed once when first needed.
    std::vector<uint32_t> candidates;
    bool candidatesMade = false;
    size_t nextCandidate = 0;
    _stats.wantedNodes = uint32_t(wanted.size());
    _stats.overBudgetNodes = 0;
    for (size_t k = 0; k < wanted.size(); ++k) {
        const uint32_t node = wanted[k].node;
        Entry& e = _entries[node];
        if (e.state != State::Absent) continue;
        const uint64_t need = bytesOf(node);
        while (_stats.admittedBytes + need > _budget) {
            if (!candidatesMade) {
                for (uint32_t i = 0; i < _entries.size(); ++i) {
                    const State s = _entries[i].state;
                    if ((s == State::Ready || s == State::Resident) &&
                        _entries[i].lastWanted < _frame)
                        candidates.push_back(i);
                }
                std::stable_sort(candidates.begin(), candidates.end(), [&](uint32_t a, uint32_t b) {
                    return _entries[a].lastWanted < _entries[b].lastWanted;
                });
                candidatesMade = true;
            }
            if (nextCandidate >= candidates.size()) break;
            release(candidates[nextCandidate++]);
        }
        if (_stats.admittedBytes + need > _budget) {
            // The brightest first: what does not fit now waits with every fainter node.
            _stats.overBudgetNodes = uint32_t(wanted.size() - k);
            break;
        }
        e.state = State::Queued;
        _stats.admittedBytes += need;
        _stats.peakAdmittedBytes = std::max(_stats.peakAdmittedBytes, _stats.admittedBytes);
        _queue.push_back(node);
    }
    if (wait || !_thread.joinable()) {
        while (!_queue.empty()) {
            const uint32_t node = _queue.front();
            _queue.pop_front();
            load(node, lock);
        }
        // A node the worker is reading now.
        _done.wait(lock, [&] { return _loading == 0; });
    } else if (!_queue.empty()) {
        _wake.notify_one();
    }
}

void StarOctreeStreamer::load(uint32_t node, std::unique_lock<std::mutex>& lock)
{
    _entries[node].state = State::Loading;
    ++_loading;
    lock.unlock();
    std::string error;
    std::vector<StarSprite> sprites;
    bool ok = false;
    // Nothing may escape the worker thread (std::terminate): out of memory is a failed node.
    try {
        std::vector<StarOctreeStar> stars;
        ok = _file->readStars(node, stars, error);
        if (ok) sprites = starOctreeSprites(_file->nodes()[node], stars, _spriteOptions);
    } catch (const std::exception& e) {
        ok = false;
        error = _file->path() + ": node " + std::to_string(node) + ": " + e.what();
    }
    lock.lock();
    --_loading;
    Entry& e = _entries[node];
    if (!ok) {
        e.state = State::Failed;
        _stats.admittedBytes -= bytesOf(node);
        ++_stats.failures;
        _errors.push_back(error);
    } else {
        e.state = State::Ready;
        e.sprites = std::move(sprites);
        _ready.push_back(node);
        ++_stats.loads;
    }
    _done.notify_all();
}

void StarOctreeStreamer::worker()
{
    // As TimeStepPrefetcher: a nice-19 thread costs the frames little on a busy CPU.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
    std::unique_lock<std::mutex> lock(_mutex);
    for (;;) {
        _wake.wait(lock, [&] { return _stop || !_queue.empty(); });
        if (_stop) return;
        const uint32_t node = _queue.front();
        _queue.pop_front();
        load(node, lock);
    }
}

std::vector<StarOctreeStreamer::Loaded> StarOctreeStreamer::takeLoaded(uint64_t maxStars)
{
    std::lock_guard<std::mutex> lock(_mutex);
    std::vector<Loaded> out;
    uint64_t stars = 0;
    size_t k = 0;
    for (; k < _ready.size(); ++k) {
        const uint32_t node = _ready[k];
        const uint64_t n = _file->nodes()[node].starCount;
        if (!out.empty() && stars + n > maxStars) break;
        Entry& e = _entries[node];
        out.push_back({node, std::move(e.sprites)});
        std::vector<StarSprite>().swap(e.sprites);
        e.state = State::Resident;
        _stats.residentStars += n;
        stars += n;
    }
    _ready.erase(_ready.begin(), _ready.begin() + std::ptrdiff_t(k));
    return out;
}

std::vector<uint32_t> StarOctreeStreamer::takeEvicted()
{
    std::lock_guard<std::mutex> lock(_mutex);
    std::vector<uint32_t> out;
    out.swap(_evicted);
    return out;
}

std::vector<std::string> StarOctreeStreamer::takeErrors()
{
    std::lock_guard<std::mutex> lock(_mutex);
    std::vector<std::string> out;
    out.swap(_errors);
    return out;
}

StarOctreeStreamStats StarOctreeStreamer::stats() const
{
    std::lock_guard<std::mutex> lock(_mutex);
    return _stats;
}

}  // namespace nebula
