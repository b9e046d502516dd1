#pragma once
// Streaming playback of one time-evolving nebula (a nebula file with many time steps) with
// bounded GPU memory. Three slots of textures, whatever the number of steps: the two steps
// around the current time, which the drawable blends (thesis eq. 3.2), and the next one in the
// direction of play, prefetched. Steps are prepared by a background thread (TimeStepPrefetcher:
// read from the file, star light swept, texels packed) and uploaded a few slices a frame
// (TimeStepUploader), so no frame waits for the disk or a whole-volume upload.
//
// update() never blocks: when the steps around the asked time are not resident yet (playing
// faster than the disk and the star sweep keep up, or just after a scrub), the frame shows the
// nearest resident step of the two, or keeps the last shown pair, and counts a held frame.
// updateExact() is for offline rendering: it waits until both steps are prepared and has them
// uploaded before the next frame is drawn, so every frame shows exactly its time.

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "data/TimeSteps.h"
#include "render/sky/StarField.h"
#include "render/stream/TimeStepPrefetcher.h"
#include "render/stream/TimeStepUploader.h"
#include "render/volume/NebulaDrawable.h"

namespace nebula {

struct PlaybackSource {
    std::string name;              // for messages: the nebula
    std::vector<double> timesMyr;  // time of each step, strictly increasing
    int resolution = 0;            // of the level streamed (the drawable's)
    int volumeChannels = 4;        // 2 emission-absorption, 4 reflection/emission
    bool starDepths = false;       // reflection/emission with two or more stars
    VolumeTextureFormat format = VolumeTextureFormat::Float;
    PrepareTimeStep prepare;  // makes step k (runs on the prefetch thread)
    int initialStep = 0;      // the step the drawable's own textures hold
};

struct PlaybackStats {
    int framesShown = 0;
    int framesHeld = 0;  // frames that showed another time than asked (not resident yet)
    int stepsUploaded = 0;
    size_t residentBytes = 0;  // GPU bytes of the slots' textures, fixed for the nebula
};

class NebulaPlayback {
public:
    static constexpr int kSlots = 3;

    // The drawable must have been made with timeBlend; its own textures become slot 0.
    NebulaPlayback(PlaybackSource source, osg::ref_ptr<NebulaDrawable> drawable,
                   osg::ref_ptr<TimeStepUploader> uploader);

    // Stars behind the nebula are dimmed by the density of the earlier step shown (StarField
    // index `index` of each field).
    void addStarField(osg::ref_ptr<StarField> field, size_t index);

    void update(double timeMyr);
    // Throws std::runtime_error naming the file when a needed step cannot be read.
    void updateExact(double timeMyr);

    // What the next frame draws: step `lower` blended toward `upper` by `blend`.
    const TimeBracket& shown() const { return _shown; }
    // The textures of the pair shown (the earlier and the later step).
    const TimeStepTextures& shownTextures(int which) const
    {
        return _slots[_shownSlots[which & 1]].textures;
    }

    // Streaming under [lod], for a nebula seen only as an impostor: the slots' textures are
    // released (GPU memory of the nebula: none but its impostor's) and the drawable and star
    // fields draw `earlier` blended toward `later` instead (the impostor's streamed steps);
    // called every frame while it lasts. resume() allocates the slots again; update() refills
    // them, showing the fallback until a step is resident.
    void suspend(const TimeStepTextures& earlier, const TimeStepTextures& later, float blend);
    void resume();
    bool suspended() const { return _suspended; }
    const PlaybackStats& stats() const { return _stats; }
    // The first failure of the background reader ("" when none).
    std::string error() const { return _prefetcher.error(); }
    int stepsPrepared() const { return _prefetcher.preparedCount(); }
    const PlaybackSource& source() const { return _source; }

private:
    struct Slot {
        TimeStepTextures textures;
        int step = -1;     // resident step, -1 none
        int loading = -1;  // step being uploaded, -1 none
        UploadTasks tasks;
    };

    // What every frame does first: the bracket of timeMyr, the steps wanted (the bracket, then
    // ahead in the direction of play), those neither resident nor loading, asked of the prefetcher.
    struct FrameRequest {
        TimeBracket bracket;
        std::vector<int> wanted, missing;
    };
    FrameRequest beginFrame(double timeMyr);
    std::vector<int> wantedSteps(const TimeBracket& bracket, int direction) const;
    int slotHolding(int step) const;  // resident
    int slotLoading(int step) const;
    int freeSlot(const std::vector<int>& keep, bool interruptUploads = false) const;
    void finishUploads();
    void startUpload(int slot, const PreparedTimeStep& prepared);
    void show(int earlierSlot, int laterSlot, float blend);

    PlaybackSource _source;
    osg::ref_ptr<NebulaDrawable> _drawable;
    osg::ref_ptr<TimeStepUploader> _uploader;
    std::vector<std::pair<osg::ref_ptr<StarField>, size_t>> _starFields;
    std::array<Slot, kSlots> _slots;
    int _shownSlots[2] = {0, 0};
    TimeBracket _shown;
    void trackClockRate(double timeMyr);
    void requestUploadBudget();
    int nearestResidentSlot(double timeMyr) const;
    double distanceTo(int step, double timeMyr) const;

    double _lastTime = 0.0;
    bool _hasLastTime = false;
    std::chrono::steady_clock::time_point _lastWall;
    double _clockRateMyrPerSecond = 0.0;
    double _frameSeconds = 0.0;  // wall time between updates, smoothed
    bool _heldLastFrame = false;
    bool _suspended = false;
    bool _showingFallback = false;  // what the drawable draws is suspend()'s, not a slot's
    void allocateSlots(int first);
    PlaybackStats _stats;
    TimeStepPrefetcher _prefetcher;  // last: its thread stops before the rest goes
};

}  // namespace nebula
