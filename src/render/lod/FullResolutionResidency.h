#pragma once
// Which nebulae hold their full-resolution data on the GPU (issue 5). With [lod] the scene is
// built with only each nebula's impostor level (NebulaNode::coarse), which its full drawable
// draws too. ImpostorManager, from its cull traversal, requests the full resolution of every
// nebula drawn in full or cross-fading, and of those within preload_px of the fade (to have it
// ready before it is needed). This class
//   - prepares requested levels on one background thread (TimeStepPrefetcher at nice 19: the
//     star light swept through the finest level and the texels packed, LevelTexels.h), the
//     most needed first (drawn in full, then the largest on screen);
//   - uploads them a few slices a frame (TimeStepUploader, its own budget of bytes per frame)
//     and swaps them into the drawable, and into the star fields that dim the stars behind it,
//     once complete: no frame waits for it, no frame shows a half-written texture;
//   - keeps the resident bytes of all nebulae within the budget (full_resolution_budget_mib):
//     requests are admitted most needed first while they fit, and resident nebulae not admitted
//     are dropped, least recently requested first, only when an admitted one needs the room
//     (otherwise they stay, in case the camera comes back). A dropped nebula draws its impostor
//     level again and its textures are released.
// A frame that draws a nebula in full before its data is resident draws the impostor level,
// ray-cast at the scene's quality (counted in coarseFrames). With waitForData (offline
// rendering, where an image must not depend on timing) a nebula drawn in full is loaded before
// its frame is drawn, within the budget, and nothing is prepared ahead.
//
// The budget in numbers: one 128^3 nebula holds 128^3 x 4 channels x 4 B = 32 MiB as float
// textures (software rasterisers) or 16 MiB as half (GPUs), plus 24 / 12 MiB of star depths
// with two to four stars; emission-absorption holds two channels, 16 / 8 MiB. The default
// budget of 1 GiB keeps 32 to 128 such nebulae resident. What stays in CPU memory is each
// distinct source volume (as generated or read, shared by the nebulae that use it).
// Not covered here: time-evolving nebulae (NebulaPlayback streams their three slots of steps and
// releases them while only their impostor is seen, ScenePlayback), and the multiple-scattering
// passes' own levels (at most 1/7 of the finest level's voxels).

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "render/core/SceneGraphBuilder.h"
#include "render/sky/StarField.h"
#include "render/stream/TimeStepPrefetcher.h"
#include "render/stream/TimeStepUploader.h"
#include "render/volume/NebulaDrawable.h"

namespace nebula {

class ImpostorManager;

// A nebula whose full resolution is loaded on request.
struct DeferredNebula {
    size_t sceneIndex = 0;
    osg::ref_ptr<NebulaDrawable> drawable;
    TimeStepTextures coarse;  // what the drawable draws while the full resolution is not resident
    int coarseResolution = 0;
    int resolution = 0;  // of the finest level
    int volumeChannels = 2;
    bool starDepths = false;  // reflection/emission with two or more stars
    // The finest level's texels, its star light swept on sweepThreads (0: all cores); any thread.
    std::function<PreparedTimeStep(int sweepThreads)> prepare;
};

struct ResidencyStats {
    size_t residentBytes = 0;  // GPU bytes of the full-resolution textures now (loading too)
    size_t peakResidentBytes = 0;
    int resident = 0;  // nebulae whose full resolution is drawn now
    int loads = 0, drops = 0;
    int coarseFrames = 0;  // nebula-frames drawn in full from the impostor level
};

class FullResolutionResidency {
public:
    FullResolutionResidency(std::vector<DeferredNebula> nebulae, size_t budgetBytes,
                            VolumeTextureFormat format, size_t uploadBytesPerFrame);

    // The field's nebula of scene index i is sampled from whatever nebula i draws.
    void addStarField(osg::ref_ptr<StarField> field) { _starFields.push_back(std::move(field)); }
    void setWaitForData(bool wait) { _waitForData = wait; }

    // Once per frame before its requests (later calls with the same number do nothing): swaps
    // in completed uploads, admits the last frame's requests within the budget, drops what must
    // make room, moves prepared levels into uploads.
    void beginFrame(unsigned frameNumber);
    // Nebula `sceneIndex` wants its full resolution: drawnFull this frame, or sizePx on screen
    // (the larger, the sooner). Nebulae that are not deferred are ignored.
    void request(size_t sceneIndex, double sizePx, bool drawnFull);

    bool resident(size_t sceneIndex) const;
    bool holds(size_t sceneIndex) const { return entryOf(sceneIndex) >= 0; }

    // New star light (IlluminationUpdater): `coarse` is the new impostor level, `prepare` makes
    // the finest level with the new light from now on, `full` is that level already made. A
    // resident (or loading) nebula shows `full` at once (uploaded with the next frame, as a
    // still nebula's light is); an absent one shows `coarse`. Nothing prepared with the old light
    // is shown after this.
    void replaceLight(size_t sceneIndex, const TimeStepTextures& coarse,
                      std::function<PreparedTimeStep(int sweepThreads)> prepare,
                      const PreparedTimeStep& full);
    const ResidencyStats& stats() const { return _stats; }
    size_t budgetBytes() const { return _budgetBytes; }
    // A new budget for what is admitted from the next frame (resident data is dropped to fit
    // when the next load needs the room).
    void setBudgetBytes(size_t bytes) { _budgetBytes = bytes; }
    TimeStepUploader* uploader() const { return _uploader.get(); }

    // GPU bytes of a nebula's full-resolution textures.
    static size_t fullBytes(int resolution, int volumeChannels, bool starDepths,
                            VolumeTextureFormat format);

private:
    enum class State { Absent, Loading, Resident };
    struct Entry {
        DeferredNebula nebula;
        size_t bytes = 0;
        State state = State::Absent;
        TimeStepTextures full;
        UploadTasks tasks;
        int64_t lastRequested = -1;  // frame
        int64_t lastDrawnFull = -1;  // frame
        int generation = 0;          // of its light: prefetch keys of older ones are never taken
    };
    struct Request {
        double sizePx = 0.0;
        bool drawnFull = false;
    };

    int entryOf(size_t sceneIndex) const;
    // The prefetcher's key of an entry's current light.
    int prefetchKey(int entry) const
    {
        return entry + _entries[size_t(entry)].generation * int(_entries.size());
    }
    void show(Entry& entry, const TimeStepTextures& textures, int resolution);
    void swapIn(Entry& entry);
    void drop(Entry& entry);
    // Drops resident or loading entries for which keep() is false, least recently requested
    // first, until `bytes` more fit in the budget; whether they do.
    bool makeRoom(size_t bytes, const std::function<bool(const Entry&)>& keep);
    void startUpload(Entry& entry, const PreparedTimeStep& prepared);
    void loadNow(Entry& entry);
    void account(long long deltaBytes);

    std::vector<Entry> _entries;
    std::map<size_t, int> _entryOfScene;
    size_t _budgetBytes;
    VolumeTextureFormat _format;
    bool _waitForData = false;
    std::vector<osg::ref_ptr<StarField>> _starFields;
    osg::ref_ptr<TimeStepUploader> _uploader;
    std::map<int, Request> _requests;  // this frame's, by entry
    std::mutex _prepareMutex;          // guards the entries' prepare functions
    int64_t _frame = 0;
    unsigned _lastFrameNumber = ~0u;
    ResidencyStats _stats;
    TimeStepPrefetcher _prefetcher;  // last: its thread stops before the rest goes
};

// With [lod]: a residency for the nebulae the builder deferred (NebulaNode::coarse) whose
// finest level is finer than their impostor level, its uploader added to built.root and given
// to `impostors`; null when there are none.
std::shared_ptr<FullResolutionResidency> attachFullResolutionResidency(BuiltScene& built,
                                                                       const Scene& scene,
                                                                       ImpostorManager& impostors,
                                                                       VolumeTextureFormat format);

}  // namespace nebula
