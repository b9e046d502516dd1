#include "render/stream/TimeStepUploader.h"

#include <algorithm>
#include <osg/FrameStamp>
#include <osg/GLExtensions>
#include <osg/State>
#include <stdexcept>

namespace nebula {

namespace {

// A unit no caster samples, so binding here disturbs nobody's textures.
constexpr unsigned kUploadUnit = 15;

size_t bytesPerTexel(const osg::Texture3D& texture)
{
    const GLenum format = texture.getSourceFormat();
    const int channels = format == GL_RGBA ? 4 : format == GL_RGB ? 3 : 2;
    return size_t(channels) * (texture.getSourceType() == GL_HALF_FLOAT ? 2 : 4);
}

}  // namespace

TimeStepUploader::TimeStepUploader(size_t bytesPerFrame) : _bytesPerFrame(bytesPerFrame)
{
    setName("TimeStepUploader");
    setUseDisplayList(false);
    setCullingActive(false);
    setDataVariance(osg::Object::DYNAMIC);
    getOrCreateStateSet()->setRenderBinDetails(kTimeStepUploadRenderBin, "RenderBin");
}

void TimeStepUploader::enqueue(std::shared_ptr<TextureUploadTask> task)
{
    if (!task || !task->texture || !task->texels || task->n <= 0)
        throw std::invalid_argument("TimeStepUploader: incomplete task");
    const size_t expected = size_t(task->n) * task->n * task->n * bytesPerTexel(*task->texture);
    if (task->texels->bytes() != expected)
        throw std::invalid_argument("TimeStepUploader: texels do not fill the texture");
    _tasks.push_back(std::move(task));
}

UploadTasks TimeStepUploader::enqueueStep(const TimeStepTextures& into,
                                          const PreparedTimeStep& prepared, int n)
{
    UploadTasks tasks;
    auto queue = [&](const osg::ref_ptr<osg::Texture3D>& texture,
                     const std::shared_ptr<const TexelUpload>& texels) {
        if (!texels) throw std::logic_error("TimeStepUploader: a prepared step lacks texels");
        auto task = std::make_shared<TextureUploadTask>();
        task->texture = texture;
        task->texels = texels;
        task->n = n;
        enqueue(task);
        tasks.push_back(task);
    };
    queue(into.volume, prepared.volume);
    if (into.starDepths) queue(into.starDepths, prepared.starDepths);
    return tasks;
}

bool allFinished(const UploadTasks& tasks)
{
    return std::all_of(tasks.begin(), tasks.end(),
                       [](const auto& task) { return task->finished(); });
}

void cancelAll(UploadTasks& tasks)
{
    for (const auto& task : tasks) task->cancelled = true;
    tasks.clear();
}

void TimeStepUploader::drawImplementation(osg::RenderInfo& renderInfo) const
{
    osg::State& state = *renderInfo.getState();
    // Once a frame, in the first camera that draws it.
    const unsigned frame = state.getFrameStamp() ? state.getFrameStamp()->getFrameNumber() : 0;
    if (frame == _lastFrameNumber) return;
    _lastFrameNumber = frame;
    _bytesLastFrame = 0;
    const size_t requested = _requested;
    _requested = 0;
    // Storage first: allocating a 32 MiB texture costs ~0.1 s on llvmpipe (its pages are
    // touched), a stall better taken in the first frame than in the middle of playback.
    for (const osg::ref_ptr<osg::Texture3D>& texture : _toAllocate) {
        state.setActiveTextureUnit(kUploadUnit);
        texture->apply(state);
        state.haveAppliedTextureAttribute(kUploadUnit, texture.get());
    }
    _toAllocate.clear();
    if (_tasks.empty()) return;
    osg::GLExtensions* gl = state.get<osg::GLExtensions>();
    const bool unlimited = _finishAll || _bytesPerFrame == 0;
    _finishAll = false;
    size_t budget = std::max(_bytesPerFrame, requested);
    state.setActiveTextureUnit(kUploadUnit);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (const std::shared_ptr<TextureUploadTask>& task : _tasks) {
        if (task->cancelled) continue;
        osg::Texture3D& texture = *task->texture;
        // Allocates the storage on first use (no image: glTexImage3D without data), then binds.
        texture.apply(state);
        state.haveAppliedTextureAttribute(kUploadUnit, &texture);
        const size_t sliceBytes = size_t(task->n) * task->n * bytesPerTexel(texture);
        int slices = task->n - task->slicesDone;
        if (!unlimited) slices = std::clamp(int(budget / sliceBytes), 1, slices);
        const auto* bytes = static_cast<const unsigned char*>(task->texels->data());
        gl->glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, task->slicesDone, task->n, task->n, slices,
                            texture.getSourceFormat(), texture.getSourceType(),
                            bytes + sliceBytes * size_t(task->slicesDone));
        task->slicesDone += slices;
        const size_t sent = sliceBytes * size_t(slices);
        _bytesLastFrame += sent;
        budget = budget > sent ? budget - sent : 0;
        if (!unlimited && budget == 0) break;
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    _tasks.erase(
        std::remove_if(_tasks.begin(), _tasks.end(),
                       [](const auto& task) { return task->finished() || task->cancelled; }),
        _tasks.end());
}

}  // namespace nebula
