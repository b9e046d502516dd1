#pragma once
// Which nodes of a star octree (data/StarOctreeFile.h) are in memory, under a budget: the
// renderer (render/sky/StarOctreeField) says each frame which nodes it wants, brightest first
// (selectStarOctreeNodes); this class
//   - admits them in that order while they fit in the budget, evicting nodes not wanted this
//     frame, least recently wanted first, only when an admitted one needs the room (otherwise
//     they stay, in case the camera comes back); a wanted node that does not fit, and every
//     fainter one after it, waits (counted in overBudgetNodes);
//   - reads admitted nodes on one background thread, in admission order, into sprites (world
//     positions in double, colours from B-V as the flat catalogue's), or on the calling thread
//     with wait (offline rendering, where an image must not depend on timing);
//   - hands finished nodes to the renderer (takeLoaded) and tells it which of its nodes it must
//     drop (takeEvicted).
// No GL: testable without a context (tests/unit/render).
//
// The budget counts kBytesPerStar for every star of every admitted node (queued, loading,
// loaded or drawn): 40 bytes of vertex arrays in memory (StarField: position high, colour,
// magnitude + position low) and the same 40 in the GPU's buffer. A loaded node's sprites
// (56 bytes a star) live only until the renderer builds its field, replacing the arrays.
// The node table (64 bytes a node, ~2 MiB for 10^8 stars) is outside the budget.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "data/StarOctreeFile.h"
#include "render/sky/StarField.h"

namespace nebula {

// How a node's records become sprites, as the flat catalogue's stars do (catalogStarSprites):
// moved to the scene's epoch (data/StarOctreeCatalog.h: the same propagation), and without the
// records a scene draws elsewhere (the named stars Scene::catalogStars places: the star lighting a
// nebula is drawn where it lights it, by the flat field).
struct StarOctreeSpriteOptions {
    double epochJulianYear = 2000.0;
    std::vector<uint64_t> hiddenRecords;  // sorted
};

struct StarOctreeStreamStats {
    uint64_t budgetBytes = 0;
    uint64_t admittedBytes = 0;  // what the budget counts now
    uint64_t peakAdmittedBytes = 0;
    uint64_t residentStars = 0;    // handed to the renderer and not evicted
    uint32_t wantedNodes = 0;      // last update
    uint32_t overBudgetNodes = 0;  // last update: wanted, not admitted
    uint64_t loads = 0, evictions = 0, failures = 0;
};

class StarOctreeStreamer {
public:
    static constexpr uint64_t kBytesPerStar = 80;

    struct Loaded {
        uint32_t node = 0;
        std::vector<StarSprite> sprites;
    };

    // background false: every load happens in update() (as with wait).
    StarOctreeStreamer(std::shared_ptr<const StarOctreeFile> file, uint64_t budgetBytes,
                       bool background = true, StarOctreeSpriteOptions sprites = {});
    ~StarOctreeStreamer();
    StarOctreeStreamer(const StarOctreeStreamer&) = delete;
    StarOctreeStreamer& operator=(const StarOctreeStreamer&) = delete;

    // This frame's wanted nodes, most needed first. With wait, returns once every admitted node
    // is loaded.
    void update(const std::vector<SelectedStarNode>& wanted, bool wait);
    // Nodes loaded since the last call (now the renderer's), at most maxStars stars in all
    // (at least one node); the rest stay for the next call.
    std::vector<Loaded> takeLoaded(uint64_t maxStars = UINT64_MAX);
    // Nodes the renderer holds that it must drop now.
    std::vector<uint32_t> takeEvicted();
    // Messages (file, node, field) of nodes that failed to load since the last call; a failed
    // node is never tried again.
    std::vector<std::string> takeErrors();

    StarOctreeStreamStats stats() const;
    const StarOctreeFile& file() const { return *_file; }
    uint64_t bytesOf(uint32_t node) const { return _file->nodes()[node].starCount * kBytesPerStar; }

private:
    enum class State { Absent, Queued, Loading, Ready, Resident, Failed };
    struct Entry {
        State state = State::Absent;
        int64_t lastWanted = -1;
        std::vector<StarSprite> sprites;  // Ready
    };

    void load(uint32_t node, std::unique_lock<std::mutex>& lock);
    void worker();
    void release(uint32_t node);  // under the lock: Absent, bytes returned

    std::shared_ptr<const StarOctreeFile> _file;
    const StarOctreeSpriteOptions _spriteOptions;  // read by the worker: never changed
    uint64_t _budget;
    mutable std::mutex _mutex;
    std::condition_variable _wake;  // the worker: work queued or stopping
    std::condition_variable _done;  // update(wait): a load finished
    std::vector<Entry> _entries;
    std::deque<uint32_t> _queue;
    std::vector<uint32_t> _evicted;
    std::vector<uint32_t> _ready;  // in completion order
    std::vector<std::string> _errors;
    int64_t _frame = 0;
    int _loading = 0;
    bool _stop = false;
    StarOctreeStreamStats _stats;
    std::thread _thread;  // last: starts after everything above exists
};

// A node's stars as sprites: position centre + offset (double) moved to the epoch, colour from
// B-V; hidden records left out.
std::vector<StarSprite> starOctreeSprites(const StarOctreeNode& node,
                                          const std::vector<StarOctreeStar>& stars,
                                          const StarOctreeSpriteOptions& options = {});

}  // namespace nebula
