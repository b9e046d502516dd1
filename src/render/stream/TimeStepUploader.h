#pragma once
// Uploads streamed time steps into their textures a few z slices at a time (glTexSubImage3D),
// so that a new step costs each frame a bounded number of bytes instead of one stall of a whole
// volume (32 MiB for 128^3 RGBA float). A drawable that draws nothing, in a bin before the
// sky and the nebulae, with culling off: every frame of the camera that draws it moves on every
// queued upload, whether or not its nebula is in view, and the nebulae drawn after it in that
// frame already see the slices it wrote. Single-threaded viewer (OffscreenRenderer) assumed:
// tasks are queued and read between frames, uploaded during the draw of the same thread.

#include <algorithm>
#include <deque>
#include <memory>
#include <osg/Drawable>
#include <osg/Texture3D>
#include <vector>

#include "render/stream/TimeStepPrefetcher.h"
#include "render/volume/NebulaDrawable.h"

namespace nebula {

// One texture being filled: n^3 texels of `texels` (format and type: the texture's source
// format and type, makeEmptyTexture3D).
struct TextureUploadTask {
    osg::ref_ptr<osg::Texture3D> texture;
    std::shared_ptr<const TexelUpload> texels;
    int n = 0;
    int slicesDone = 0;      // z slices uploaded so far
    bool cancelled = false;  // the slot was given another step: stop writing into it
    bool finished() const { return slicesDone >= n; }
};

using UploadTasks = std::vector<std::shared_ptr<TextureUploadTask>>;

// Whether every task has written all its slices.
bool allFinished(const UploadTasks& tasks);
// Stops every task (their textures are being given other data or released) and forgets them.
void cancelAll(UploadTasks& tasks);

// Drawn before everything (MilkyWayBackground's bin is -10).
constexpr int kTimeStepUploadRenderBin = -20;

class TimeStepUploader : public osg::Drawable {
public:
    // bytesPerFrame: upload budget of one frame, oldest task first, at least one slice a frame so
    // that every upload finishes; 0 = no limit (each task completes in one frame).
    explicit TimeStepUploader(size_t bytesPerFrame);

    void setBytesPerFrame(size_t bytes) { _bytesPerFrame = bytes; }
    // Raises the next frame's budget to at least `bytes` (a playback whose clock needs more);
    // the largest request of the frame wins, then the budget falls back.
    void requestBytesThisFrame(size_t bytes) { _requested = std::max(_requested, bytes); }
    size_t bytesPerFrame() const { return _bytesPerFrame; }
    // The next frame uploads every queued task completely, whatever the budget (offline
    // rendering, which must show exactly the asked time).
    void finishAllNextFrame() { _finishAll = true; }

    void enqueue(std::shared_ptr<TextureUploadTask> task);
    // Queues the texels of `prepared` (n^3) into `into`: its volume, and its star depths when it
    // has them; throws std::logic_error when `prepared` lacks what `into` holds.
    UploadTasks enqueueStep(const TimeStepTextures& into, const PreparedTimeStep& prepared, int n);
    // Allocates the texture's storage in the next frame, whatever the budget.
    void allocate(osg::ref_ptr<osg::Texture3D> texture)
    {
        _toAllocate.push_back(std::move(texture));
    }
    size_t pendingTasks() const { return _tasks.size(); }
    size_t bytesLastFrame() const { return _bytesLastFrame; }

    void drawImplementation(osg::RenderInfo& renderInfo) const override;
    osg::BoundingBox computeBoundingBox() const override { return osg::BoundingBox(); }

private:
    size_t _bytesPerFrame;
    mutable size_t _requested = 0;
    mutable bool _finishAll = false;
    mutable size_t _bytesLastFrame = 0;
    mutable std::deque<std::shared_ptr<TextureUploadTask>> _tasks;
    mutable std::vector<osg::ref_ptr<osg::Texture3D>> _toAllocate;
    mutable unsigned _lastFrameNumber = ~0u;
};

}  // namespace nebula
