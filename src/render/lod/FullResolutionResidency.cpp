#include "render/lod/FullResolutionResidency.h"

#include <algorithm>
#include <stdexcept>

#include "render/lod/ImpostorManager.h"
#include "render/stream/ScenePlayback.h"
#include "render/volume/LevelTexels.h"

namespace nebula {

size_t FullResolutionResidency::fullBytes(int resolution, int volumeChannels, bool starDepths,
                                          VolumeTextureFormat format)
{
    return texture3DBytes(resolution, volumeChannels, format) +
           (starDepths ? texture3DBytes(resolution, 3, format) : 0);
}

FullResolutionResidency::FullResolutionResidency(std::vector<DeferredNebula> nebulae,
                                                 size_t budgetBytes, VolumeTextureFormat format,
                                                 size_t uploadBytesPerFrame)
    : _budgetBytes(budgetBytes),
      _format(format),
      _uploader(new TimeStepUploader(uploadBytesPerFrame)),
      // The prefetcher's "step" is an entry's key (prefetchKey). Preparing reads an entry's
      // prepare function, which replaceLight may change: under the lock.
      _prefetcher([this](int key) {
          std::function<PreparedTimeStep(int)> prepare;
          {
              std::lock_guard<std::mutex> lock(_prepareMutex);
              prepare = _entries.at(size_t(key) % _entries.size()).nebula.prepare;
          }
          PreparedTimeStep prepared = prepare(backgroundSweepThreads());
          prepared.step = key;
          return prepared;
      })
{
    for (DeferredNebula& nebula : nebulae) {
        if (!nebula.drawable || !nebula.coarse.volume || !nebula.prepare)
            throw std::invalid_argument("FullResolutionResidency: incomplete nebula");
        Entry entry;
        entry.bytes =
            fullBytes(nebula.resolution, nebula.volumeChannels, nebula.starDepths, format);
        entry.nebula = std::move(nebula);
        _entryOfScene[entry.nebula.sceneIndex] = int(_entries.size());
        _entries.push_back(std::move(entry));
    }
}

int FullResolutionResidency::entryOf(size_t sceneIndex) const
{
    const auto found = _entryOfScene.find(sceneIndex);
    return found == _entryOfScene.end() ? -1 : found->second;
}

bool FullResolutionResidency::resident(size_t sceneIndex) const
{
    const int e = entryOf(sceneIndex);
    return e >= 0 && _entries[size_t(e)].state == State::Resident;
}

void FullResolutionResidency::account(long long deltaBytes)
{
    _stats.residentBytes = size_t((long long)_stats.residentBytes + deltaBytes);
    _stats.peakResidentBytes = std::max(_stats.peakResidentBytes, _stats.residentBytes);
}

void FullResolutionResidency::show(Entry& entry, const TimeStepTextures& textures, int resolution)
{
    entry.nebula.drawable->setResidentTextures(textures, resolution);
    for (const osg::ref_ptr<StarField>& field : _starFields)
        field->setNebulaVolume(entry.nebula.sceneIndex, textures.volume);
}

void FullResolutionResidency::swapIn(Entry& entry)
{
    show(entry, entry.full, entry.nebula.resolution);
    entry.state = State::Resident;
    entry.tasks.clear();
    ++_stats.resident;
    ++_stats.loads;
}

void FullResolutionResidency::drop(Entry& entry)
{
    if (entry.state == State::Absent) return;
    cancelAll(entry.tasks);
    if (entry.state == State::Resident) {
        show(entry, entry.nebula.coarse, entry.nebula.coarseResolution);
        --_stats.resident;
    }
    // The last references: OSG deletes the GL textures at its next flush of deleted objects.
    entry.full = TimeStepTextures{};
    entry.state = State::Absent;
    account(-(long long)entry.bytes);
    ++_stats.drops;
}

bool FullResolutionResidency::makeRoom(size_t bytes, const std::function<bool(const Entry&)>& keep)
{
    while (_stats.residentBytes + bytes > _budgetBytes) {
        Entry* victim = nullptr;
        for (Entry& entry : _entries) {
            if (entry.state == State::Absent || keep(entry)) continue;
            if (!victim || entry.lastRequested < victim->lastRequested) victim = &entry;
        }
        if (!victim) return false;
        drop(*victim);
    }
    return true;
}

void FullResolutionResidency::startUpload(Entry& entry, const PreparedTimeStep& prepared)
{
    const int n = entry.nebula.resolution;
    entry.full.occupiedRadius = prepared.occupiedRadius;
    entry.full.volume = makeEmptyTexture3D(n, entry.nebula.volumeChannels, _format);
    _uploader->allocate(entry.full.volume);
    if (entry.nebula.starDepths) {
        entry.full.starDepths = makeEmptyTexture3D(n, 3, _format);
        _uploader->allocate(entry.full.starDepths);
    }
    entry.tasks = _uploader->enqueueStep(entry.full, prepared, n);
    entry.state = State::Loading;
    account((long long)entry.bytes);
}

void FullResolutionResidency::loadNow(Entry& entry)
{
    const int64_t frame = _frame;
    if (!makeRoom(entry.state == State::Absent ? entry.bytes : 0,
                  [frame](const Entry& e) { return e.lastDrawnFull == frame; })) {
        ++_stats.coarseFrames;
        return;
    }
    if (entry.state == State::Absent) {
        const PreparedTimeStep prepared = entry.nebula.prepare(0);  // the frame waits: every core
        entry.full =
            texturesOf(prepared, entry.nebula.resolution, entry.nebula.volumeChannels, _format);
        account((long long)entry.bytes);
    } else {
        // Loading: this frame's uploads complete before the nebulae draw (the uploader's bin
        // comes first), so it may show the textures already.
        _uploader->finishAllNextFrame();
    }
    swapIn(entry);
}

void FullResolutionResidency::request(size_t sceneIndex, double sizePx, bool drawnFull)
{
    const int e = entryOf(sceneIndex);
    if (e < 0) return;
    Entry& entry = _entries[size_t(e)];
    entry.lastRequested = _frame;
    if (drawnFull) entry.lastDrawnFull = _frame;
    Request& request = _requests[e];
    request.sizePx = std::max(request.sizePx, sizePx);
    request.drawnFull = request.drawnFull || drawnFull;
    if (!drawnFull || entry.state == State::Resident) return;
    if (_waitForData)
        loadNow(entry);
    else
        ++_stats.coarseFrames;
}

void FullResolutionResidency::beginFrame(unsigned frameNumber)
{
    if (frameNumber == _lastFrameNumber) return;
    _lastFrameNumber = frameNumber;
    ++_frame;
    for (Entry& entry : _entries)
        if (entry.state == State::Loading && allFinished(entry.tasks)) swapIn(entry);

    std::vector<std::pair<int, Request>> requests(_requests.begin(), _requests.end());
    _requests.clear();
    if (_waitForData) {
        _prefetcher.want({});
        return;
    }
    std::stable_sort(requests.begin(), requests.end(), [](const auto& a, const auto& b) {
        if (a.second.drawnFull != b.second.drawnFull) return a.second.drawnFull;
        return a.second.sizePx > b.second.sizePx;
    });
    std::vector<bool> admitted(_entries.size(), false);
    std::vector<int> toLoad;
    size_t admittedBytes = 0;
    for (const auto& [e, request] : requests) {
        const Entry& entry = _entries[size_t(e)];
        if (admittedBytes + entry.bytes > _budgetBytes) continue;
        admittedBytes += entry.bytes;
        admitted[size_t(e)] = true;
        if (entry.state == State::Absent) toLoad.push_back(e);
    }
    std::vector<int> keys;
    for (int e : toLoad) keys.push_back(prefetchKey(e));
    _prefetcher.want(keys);
    const auto keepAdmitted = [&](const Entry& entry) {
        return admitted[size_t(&entry - _entries.data())];
    };
    for (int e : toLoad) {
        const std::shared_ptr<PreparedTimeStep> prepared = _prefetcher.take(prefetchKey(e));
        if (!prepared) continue;
        Entry& entry = _entries[size_t(e)];
        // The admitted fit the budget together, so dropping the others always makes room.
        if (makeRoom(entry.bytes, keepAdmitted)) startUpload(entry, *prepared);
    }
}

void FullResolutionResidency::replaceLight(size_t sceneIndex, const TimeStepTextures& coarse,
                                           std::function<PreparedTimeStep(int)> prepare,
                                           const PreparedTimeStep& full)
{
    const int e = entryOf(sceneIndex);
    if (e < 0) throw std::invalid_argument("FullResolutionResidency: not a deferred nebula");
    Entry& entry = _entries[size_t(e)];
    {
        std::lock_guard<std::mutex> lock(_prepareMutex);
        entry.nebula.prepare = std::move(prepare);
    }
    entry.nebula.coarse = coarse;
    ++entry.generation;
    if (entry.state == State::Absent) {
        show(entry, coarse, entry.nebula.coarseResolution);
        return;
    }
    cancelAll(entry.tasks);
    entry.full = texturesOf(full, entry.nebula.resolution, entry.nebula.volumeChannels, _format);
    if (entry.state == State::Loading) {
        ++_stats.resident;
        ++_stats.loads;
    }
    entry.state = State::Resident;
    show(entry, entry.full, entry.nebula.resolution);
}

std::shared_ptr<FullResolutionResidency> attachFullResolutionResidency(BuiltScene& built,
                                                                       const Scene& scene,
                                                                       ImpostorManager& impostors,
                                                                       VolumeTextureFormat format)
{
    std::vector<DeferredNebula> deferred;
    for (size_t i = 0; i < built.nebulae.size(); ++i) {
        const NebulaNode& node = built.nebulae[i];
        if (!node.defersFullResolution()) continue;
        const int resolution = node.volume->finest().resolution();
        if (resolution <= node.coarseResolution) continue;  // the impostor level is the finest
        DeferredNebula nebula;
        nebula.sceneIndex = i;
        nebula.drawable = node.drawable;
        nebula.coarse = node.coarse;
        nebula.coarseResolution = node.coarseResolution;
        nebula.resolution = resolution;
        nebula.volumeChannels = volumeChannelsOf(scene.nebulae[i]);
        nebula.starDepths = node.coarse.starDepths.valid();
        nebula.prepare = [volume = node.volume, settings = scene.nebulae[i], format](int threads) {
            return levelTexels(volume->finest(), settings, format, threads);
        };
        deferred.push_back(std::move(nebula));
    }
    if (deferred.empty()) return nullptr;
    const double budgetMib = scene.lod.fullResolutionBudgetMib;
    auto residency = std::make_shared<FullResolutionResidency>(std::move(deferred),
                                                               size_t(budgetMib * 1024.0 * 1024.0),
                                                               format, kDefaultUploadBytesPerFrame);
    for (const osg::ref_ptr<StarField>& field : built.starFields) residency->addStarField(field);
    built.root->insertChild(0, residency->uploader());
    impostors.setResidency(residency);
    return residency;
}

}  // namespace nebula
