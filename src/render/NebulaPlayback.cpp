#include "render/NebulaPlayback.h"

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include <osg/StateSet>

#include "render/ReflectionNebulaDrawable.h"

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
    const int n = _source.resolution;
    // Slot 0 is what the drawable was built with; 1 and 2 are allocated on their first upload.
    osg::StateSet* state = _drawable->getOrCreateStateSet();
    _slots[0].textures.volume = _drawable->volumeTexture();
    if (_source.starDepths)
        _slots[0].textures.starDepths = dynamic_cast<osg::Texture3D*>(
            state->getTextureAttribute(kUnitStarDepths, osg::StateAttribute::TEXTURE));
    if (_source.starDepths && !_slots[0].textures.starDepths)
        throw std::logic_error("NebulaPlayback: the drawable has no star-depth texture");
    const osg::Uniform* radius = state->getUniform("u_occupiedRadius");
    float r = 0.0f;
    if (radius) radius->get(r);
    _slots[0].textures.occupiedRadius = r;
    _slots[0].step = _source.initialStep;
    for (int s = 1; s < kSlots; ++s) {
        _slots[s].textures.volume = makeEmptyTexture3D(n, _source.volumeChannels, _source.format);
        if (_source.starDepths)
            _slots[s].textures.starDepths = makeEmptyTexture3D(n, 3, _source.format);
    }
    _stats.residentBytes =
        kSlots * (texture3DBytes(n, _source.volumeChannels, _source.format) +
                  (_source.starDepths ? texture3DBytes(n, 3, _source.format) : 0));
    _shown = {_source.initialStep, _source.initialStep, 0.0};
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

// A slot whose step is not in `keep`, neither resident nor loading; empty ones first.
int NebulaPlayback::freeSlot(const std::vector<int>& keep) const
{
    auto kept = [&](int step) { return step >= 0 && std::count(keep.begin(), keep.end(), step); };
    int candidate = -1;
    for (int s = 0; s < kSlots; ++s) {
        const Slot& slot = _slots[s];
        if (kept(slot.step) || kept(slot.loading)) continue;
        if (slot.step < 0 && slot.loading < 0) return s;
        if (candidate < 0) candidate = s;
    }
    return candidate;
}

void NebulaPlayback::finishUploads()
{
    for (Slot& slot : _slots) {
        if (slot.loading < 0) continue;
        if (std::all_of(slot.tasks.begin(), slot.tasks.end(),
                        [](const auto& task) { return task->finished(); })) {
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
    for (const auto& task : slot.tasks) task->cancelled = true;
    slot.tasks.clear();
    auto queue = [&](const osg::ref_ptr<osg::Texture3D>& texture,
                     const std::shared_ptr<const TexelUpload>& texels) {
        if (!texels) throw std::logic_error("NebulaPlayback: a prepared step lacks texels");
        auto task = std::make_shared<TextureUploadTask>();
        task->texture = texture;
        task->texels = texels;
        task->n = _source.resolution;
        _uploader->enqueue(task);
        slot.tasks.push_back(task);
    };
    queue(slot.textures.volume, prepared.volume);
    if (_source.starDepths) queue(slot.textures.starDepths, prepared.starDepths);
}

void NebulaPlayback::show(int earlierSlot, int laterSlot, float blend)
{
    _shownSlots[0] = earlierSlot;
    _shownSlots[1] = laterSlot;
    _drawable->setTimeSteps(_slots[earlierSlot].textures, _slots[laterSlot].textures, blend);
    for (auto& [field, index] : _starFields)
        field->setNebulaVolume(index, _slots[earlierSlot].textures.volume);
    _shown = {_slots[earlierSlot].step >= 0 ? _slots[earlierSlot].step : _slots[earlierSlot].loading,
              _slots[laterSlot].step >= 0 ? _slots[laterSlot].step : _slots[laterSlot].loading,
              double(blend)};
    ++_stats.framesShown;
}

NebulaPlayback::FrameRequest NebulaPlayback::beginFrame(double timeMyr)
{
    FrameRequest request;
    request.bracket = bracketTime(_source.timesMyr, timeMyr);
    const int direction = _hasLastTime && timeMyr < _lastTime ? -1 : 1;
    _lastTime = timeMyr;
    _hasLastTime = true;
    finishUploads();
    request.wanted = wantedSteps(request.bracket, direction);
    for (int step : request.wanted)
        if (slotHolding(step) < 0 && slotLoading(step) < 0) request.missing.push_back(step);
    _prefetcher.want(request.missing);
    return request;
}

void NebulaPlayback::update(double timeMyr)
{
    const FrameRequest request = beginFrame(timeMyr);
    const TimeBracket& bracket = request.bracket;
    const std::vector<int>& wanted = request.wanted;
    const std::vector<int>& missing = request.missing;
    // The pair on screen stays until the new one is resident: never show a half-written slot.
    std::vector<int> keep = wanted;
    for (int shown : _shownSlots) keep.push_back(_slots[shown].step);
    for (int step : missing) {
        const int slot = freeSlot(keep);
        if (slot < 0) break;
        std::shared_ptr<PreparedTimeStep> prepared = _prefetcher.take(step);
        if (!prepared) continue;
        startUpload(slot, *prepared);
    }

    const int lower = slotHolding(bracket.lower);
    const int upper = slotHolding(bracket.upper);
    if (lower >= 0 && upper >= 0) {
        show(lower, upper, float(bracket.blend));
        return;
    }
    ++_stats.framesHeld;
    if (lower >= 0 || upper >= 0) {
        const int nearest = lower >= 0 ? lower : upper;
        show(nearest, nearest, 0.0f);
    } else {
        show(_shownSlots[0], _shownSlots[1], float(_shown.blend));
    }
}

void NebulaPlayback::updateExact(double timeMyr)
{
    const TimeBracket bracket = beginFrame(timeMyr).bracket;
    const std::vector<int> needed{bracket.lower, bracket.upper};
    for (int step : needed) {
        if (slotHolding(step) >= 0 || slotLoading(step) >= 0) continue;
        const int slot = freeSlot(needed);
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
}

}  // namespace nebula
