#include "render/stream/NebulaPlayback.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <osg/StateSet>
#include <stdexcept>

#include "render/volume/ReflectionNebulaDrawable.h"

namespace nebula {

NebulaPlayback::NebulaPlayback(PlaybackSource source, osg::ref_ptr<NebulaDrawable> drawable,
                               osg::ref_ptr<TimeStepUploader> uploader)
    : _source(std::move(source)),
      _drawable(std::move(drawable)),
      _uploader(std::move(uploader)),
      _prefetcher(_source.prepare)
{
    if (!_drawable || !_drawable->blendsTimeSteps())
        throw std::logic_error("NebulaPlayback: the drawable must be compiled to blend time steps");
    if (_source.timesMyr.empty()) throw std::invalid_argument("NebulaPlayback: no time steps");
    // Slot 0 is what the drawable was built with; 1 and 2 are allocated in the first frame.
    osg::StateSet* state = _drawable->getOrCreateStateSet();
    _slots[0].textures.volume = _drawable->volumeTexture();
    if (_source.starDepths)
        _slots[0].textures.starDepths = dynamic_cast<osg::Texture3D*>(
            state->getTextureAttribute(kUnitStarDepths, osg::StateAttribute::TEXTURE));
    if (_source.starDepths && !_slots[0].textures.starDepths)
        throw std::logic_error("NebulaPlayback: the drawable has no star-depth texture");
    _slots[0].textures.occupiedRadius = _drawable->occupiedRadius();
    _slots[0].step = _source.initialStep;
    allocateSlots(1);
    _shown = {_source.initialStep, _source.initialStep, 0.0};
}

void NebulaPlayback::allocateSlots(int first)
{
    const int n = _source.resolution;
    for (int s = first; s < kSlots; ++s) {
        _slots[s].textures.volume = makeEmptyTexture3D(n, _source.volumeChannels, _source.format);
        if (_source.starDepths)
            _slots[s].textures.starDepths = makeEmptyTexture3D(n, 3, _source.format);
        _uploader->allocate(_slots[s].textures.volume);
        if (_source.starDepths) _uploader->allocate(_slots[s].textures.starDepths);
    }
    _stats.residentBytes =
        kSlots * (texture3DBytes(n, _source.volumeChannels, _source.format) +
                  (_source.starDepths ? texture3DBytes(n, 3, _source.format) : 0));
}

void NebulaPlayback::suspend(const TimeStepTextures& earlier, const TimeStepTextures& later,
                             float blend)
{
    if (!_suspended) {
        for (Slot& slot : _slots) {
            cancelAll(slot.tasks);
            slot = Slot{};  // the last references to its textures: OSG deletes them
        }
        _prefetcher.want({});
        _stats.residentBytes = 0;
        _suspended = true;
    }
    _showingFallback = true;
    _drawable->setTimeSteps(earlier, later, blend);
    for (auto& [field, index] : _starFields) field->setNebulaVolume(index, earlier.volume);
}

void NebulaPlayback::resume()
{
    if (!_suspended) return;
    allocateSlots(0);
    _suspended = false;
}

void NebulaPlayback::addStarField(osg::ref_ptr<StarField> field, size_t index)
{
    _starFields.emplace_back(std::move(field), index);
}

std::vector<int> NebulaPlayback::wantedSteps(const TimeBracket& bracket, int direction) const
{
    const int last = int(_source.timesMyr.size()) - 1;
    std::vector<int> wanted{bracket.lower};
    if (bracket.upper != bracket.lower) wanted.push_back(bracket.upper);
    // Then the steps ahead in the direction of play, until every slot has a use.
    for (int step = direction > 0 ? bracket.upper + 1 : bracket.lower - 1;
         step >= 0 && step <= last && int(wanted.size()) < kSlots; step += direction)
        wanted.push_back(step);
    return wanted;
}

int NebulaPlayback::slotHolding(int step) const
{
    for (int s = 0; s < kSlots; ++s)
        if (_slots[s].step == step) return s;
    return -1;
}

int NebulaPlayback::slotLoading(int step) const
{
    for (int s = 0; s < kSlots; ++s)
        if (_slots[s].loading == step) return s;
    return -1;
}

// A slot whose step is not in `keep`, neither resident nor loading; empty ones first. A slot
// still uploading is taken only when `interruptUploads` (exact frames): while streaming, an
// upload the clock has overtaken is finished anyway, or with a clock faster than the upload
// budget every upload would be cut short by the next and no step would ever arrive.
int NebulaPlayback::freeSlot(const std::vector<int>& keep, bool interruptUploads) const
{
    auto kept = [&](int step) { return step >= 0 && std::count(keep.begin(), keep.end(), step); };
    int candidate = -1;
    for (int s = 0; s < kSlots; ++s) {
        const Slot& slot = _slots[s];
        if (kept(slot.step) || kept(slot.loading)) continue;
        if (slot.loading >= 0 && !interruptUploads) continue;
        if (slot.step < 0 && slot.loading < 0) return s;
        if (candidate < 0) candidate = s;
    }
    return candidate;
}

void NebulaPlayback::finishUploads()
{
    for (Slot& slot : _slots) {
        if (slot.loading < 0) continue;
        if (allFinished(slot.tasks)) {
            slot.step = slot.loading;
            slot.loading = -1;
            slot.tasks.clear();
            ++_stats.stepsUploaded;
        }
    }
}

void NebulaPlayback::startUpload(int index, const PreparedTimeStep& prepared)
{
    Slot& slot = _slots[index];
    slot.step = -1;
    slot.loading = prepared.step;
    slot.textures.occupiedRadius = prepared.occupiedRadius;
    cancelAll(slot.tasks);
    slot.tasks = _uploader->enqueueStep(slot.textures, prepared, _source.resolution);
}

void NebulaPlayback::show(int earlierSlot, int laterSlot, float blend)
{
    _shownSlots[0] = earlierSlot;
    _shownSlots[1] = laterSlot;
    _drawable->setTimeSteps(_slots[earlierSlot].textures, _slots[laterSlot].textures, blend);
    for (auto& [field, index] : _starFields)
        field->setNebulaVolume(index, _slots[earlierSlot].textures.volume);
    _shown = {
        _slots[earlierSlot].step >= 0 ? _slots[earlierSlot].step : _slots[earlierSlot].loading,
        _slots[laterSlot].step >= 0 ? _slots[laterSlot].step : _slots[laterSlot].loading,
        double(blend)};
    ++_stats.framesShown;
}

NebulaPlayback::FrameRequest NebulaPlayback::beginFrame(double timeMyr)
{
    FrameRequest request;
    request.bracket = bracketTime(_source.timesMyr, timeMyr);
    const int direction = _hasLastTime && timeMyr < _lastTime ? -1 : 1;
    trackClockRate(timeMyr);
    finishUploads();
    request.wanted = wantedSteps(request.bracket, direction);
    // Behind the clock (the last frame had to hold): ask for the steps where the clock will be
    // once they are made, not where it is, or every step would be late when it arrives.
    if (_stats.framesHeld > 0 && _heldLastFrame && _clockRateMyrPerSecond != 0.0) {
        const double lead = _clockRateMyrPerSecond * 1.5 * _prefetcher.lastPrepareSeconds();
        request.wanted = wantedSteps(bracketTime(_source.timesMyr, timeMyr + lead), direction);
    }
    for (int step : request.wanted)
        if (slotHolding(step) < 0 && slotLoading(step) < 0) request.missing.push_back(step);
    _prefetcher.want(request.missing);
    return request;
}

// How fast the clock runs against the wall clock (smoothed), from frame to frame; a jump of more
// than two steps is a scrub, not a speed.
void NebulaPlayback::trackClockRate(double timeMyr)
{
    const auto now = std::chrono::steady_clock::now();
    if (_hasLastTime) {
        const double wall = std::chrono::duration<double>(now - _lastWall).count();
        const double dt = timeMyr - _lastTime;
        const std::vector<double>& times = _source.timesMyr;
        const double spacing =
            times.size() > 1 ? (times.back() - times.front()) / double(times.size() - 1) : 0.0;
        if (wall > 0.0)
            _frameSeconds = _frameSeconds > 0.0 ? 0.8 * _frameSeconds + 0.2 * wall : wall;
        if (wall > 0.0 && std::fabs(dt) <= 2.0 * spacing)
            _clockRateMyrPerSecond = 0.8 * _clockRateMyrPerSecond + 0.2 * (dt / wall);
        else
            _clockRateMyrPerSecond = 0.0;
    }
    _lastTime = timeMyr;
    _lastWall = now;
    _hasLastTime = true;
}

int NebulaPlayback::nearestResidentSlot(double timeMyr) const
{
    int nearest = -1;
    for (int s = 0; s < kSlots; ++s)
        if (_slots[s].step >= 0 && (nearest < 0 || distanceTo(_slots[s].step, timeMyr) <
                                                       distanceTo(_slots[nearest].step, timeMyr)))
            nearest = s;
    return nearest;
}

double NebulaPlayback::distanceTo(int step, double timeMyr) const
{
    return std::fabs(_source.timesMyr[size_t(step)] - timeMyr);
}

void NebulaPlayback::update(double timeMyr)
{
    resume();
    const FrameRequest request = beginFrame(timeMyr);
    const TimeBracket& bracket = request.bracket;
    requestUploadBudget();
    // Kept: the steps wanted, the pair on screen (it stays until the new one is resident: never
    // show a half-written slot) and the resident step nearest the time (what a held frame shows:
    // a step that arrived after the clock passed it is still the best there is).
    std::vector<int> keep = request.wanted;
    for (int shown : _shownSlots) keep.push_back(_slots[shown].step);
    int nearest = nearestResidentSlot(timeMyr);
    if (nearest >= 0) keep.push_back(_slots[nearest].step);
    for (int step : request.missing) {
        const int slot = freeSlot(keep);
        if (slot < 0) break;
        if (std::shared_ptr<PreparedTimeStep> prepared = _prefetcher.take(step))
            startUpload(slot, *prepared);
    }

    const int lower = slotHolding(bracket.lower);
    const int upper = slotHolding(bracket.upper);
    _heldLastFrame = lower < 0 || upper < 0;
    if (!_heldLastFrame) {
        show(lower, upper, float(bracket.blend));
        _showingFallback = false;
        return;
    }
    ++_stats.framesHeld;
    // Behind the clock: a step finished after the clock had passed it (TimeStepPrefetcher keeps
    // the latest) may still be nearer than anything resident; upload it for the frames to come,
    // so that a machine too slow for the rate plays at the rate it can instead of standing still.
    int late = -1;
    for (int step : _prefetcher.readySteps())
        if (slotHolding(step) < 0 && slotLoading(step) < 0 &&
            (late < 0 || distanceTo(step, timeMyr) < distanceTo(late, timeMyr)))
            late = step;
    if (late >= 0 &&
        (nearest < 0 || distanceTo(late, timeMyr) < distanceTo(_slots[nearest].step, timeMyr))) {
        const int slot = freeSlot(keep);
        if (slot >= 0)
            if (std::shared_ptr<PreparedTimeStep> prepared = _prefetcher.take(late))
                startUpload(slot, *prepared);
    }
    if (nearest >= 0) {
        show(nearest, nearest, 0.0f);
        _showingFallback = false;
    } else if (!_showingFallback) {
        show(_shownSlots[0], _shownSlots[1], float(_shown.blend));
    }  // else: back from suspend() with nothing resident yet, the fallback stays
}

// The uploader's budget is per frame; a clock that moves more than a step's bytes per budget
// would outrun every upload. Ask for what this nebula's rate needs (with a quarter to spare).
void NebulaPlayback::requestUploadBudget()
{
    const std::vector<double>& times = _source.timesMyr;
    if (times.size() < 2 || _clockRateMyrPerSecond == 0.0 || !(_frameSeconds > 0.0)) return;
    const double spacing = (times.back() - times.front()) / double(times.size() - 1);
    const double stepsPerFrame = std::fabs(_clockRateMyrPerSecond) * _frameSeconds / spacing;
    const size_t stepBytes = _stats.residentBytes / kSlots;
    _uploader->requestBytesThisFrame(size_t(1.25 * stepsPerFrame * double(stepBytes)));
}

void NebulaPlayback::updateExact(double timeMyr)
{
    resume();
    const FrameRequest request = beginFrame(timeMyr);
    const TimeBracket& bracket = request.bracket;
    const std::vector<int> needed{bracket.lower, bracket.upper};
    // The pair itself first, whatever beginFrame aimed at after held frames.
    std::vector<int> wanted;
    for (int step : needed)
        if (slotHolding(step) < 0 && slotLoading(step) < 0) wanted.push_back(step);
    wanted.insert(wanted.end(), request.missing.begin(), request.missing.end());
    _prefetcher.want(wanted);
    _heldLastFrame = false;
    for (int step : needed) {
        if (slotHolding(step) >= 0 || slotLoading(step) >= 0) continue;
        const int slot = freeSlot(needed, true);
        std::shared_ptr<PreparedTimeStep> prepared = _prefetcher.wait(step);
        startUpload(slot, *prepared);
    }
    // Both complete in the next frame's draw, before any nebula is drawn (TimeStepUploader).
    _uploader->finishAllNextFrame();
    for (Slot& slot : _slots)
        if (slot.loading == bracket.lower || slot.loading == bracket.upper) {
            slot.step = slot.loading;
            slot.loading = -1;
            slot.tasks.clear();
            ++_stats.stepsUploaded;
        }
    show(slotHolding(bracket.lower), slotHolding(bracket.upper), float(bracket.blend));
    _showingFallback = false;
}

}  // namespace nebula
