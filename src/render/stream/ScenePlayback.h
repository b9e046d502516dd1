#pragma once
// Time in a scene: the scene clock ([clock], scene/SceneClock.h) drives every time-evolving
// nebula (a nebula file with several steps), each at clock time + its time_offset_myr, through
// one NebulaPlayback per nebula and one TimeStepUploader shared by all (its budget is per
// frame, for the whole scene); with multiple scattering its passes follow too
// (MultipleScatteringPlayback). Nothing here for scenes whose nebulae do not evolve: empty().

#include <memory>
#include <optional>
#include <vector>

#include "render/core/SceneGraphBuilder.h"
#include "render/lod/ImpostorManager.h"
#include "render/lod/ImpostorNebula.h"
#include "render/stream/MultipleScatteringPlayback.h"
#include "render/stream/NebulaPlayback.h"
#include "scene/SceneClock.h"

namespace nebula {

// Per frame for the whole scene: a 128^3 RGBA float step (32 MiB) in four frames, half-float
// (the GPU format) in two. A software rasteriser's glTexSubImage3D moves ~2-4 GB/s, so a frame
// spends a few ms on it.
constexpr size_t kDefaultUploadBytesPerFrame = size_t(8) << 20;

class ScenePlayback {
public:
    // Adds the uploader to built.root when a nebula evolves.
    ScenePlayback(BuiltScene& built, const Scene& scene, VolumeTextureFormat format,
                  size_t uploadBytesPerFrame = kDefaultUploadBytesPerFrame);

    bool empty() const { return _nebulae.empty(); }
    // The clock's default range: the union over evolving nebulae of their steps' times, each
    // less its offset; {0, 0} without any.
    ClockRange dataRange() const { return _dataRange; }
    const SceneClock& clock() const { return _clock; }
    double clockTimeAtFrame(int frame) const;

    // Every evolving nebula at clockMyr + its offset. exact: wait for the steps (offline
    // rendering, NebulaPlayback::updateExact; throws std::runtime_error for an unreadable step),
    // else stream (update: never blocks).
    void setClockTime(double clockMyr, bool exact);

    // With [lod]: the impostors of evolving nebulae follow their time too. Their coarse level is
    // streamed like the full one (its own three small slots), and an impostor is re-made
    // (ImpostorManager::invalidate, budgeted like any refresh) whenever the steps or the blend it
    // shows change. Call once, after attachImpostors. While streaming, a nebula seen only as its
    // impostor then holds no full-resolution slots (NebulaPlayback::suspend) until it comes near.
    void followImpostors(const BuiltScene& built, const Scene& scene, ImpostorManager& impostors,
                         VolumeTextureFormat format);

    const std::vector<std::unique_ptr<NebulaPlayback>>& nebulae() const { return _nebulae; }
    TimeStepUploader* uploader() const { return _uploader.get(); }

private:
    std::vector<std::unique_ptr<NebulaPlayback>> _nebulae;
    std::vector<double> _offsetsMyr;  // per entry of _nebulae
    std::vector<size_t> _sceneIndex;  // per entry of _nebulae: its index in the scene
    // Per entry of _nebulae: its multiple-scattering passes following its time; null without.
    std::vector<std::unique_ptr<MultipleScatteringPlayback>> _multipleScattering;
    struct FollowedImpostor {
        std::unique_ptr<NebulaPlayback> coarse;
        size_t sceneIndex = 0;
        double offsetMyr = 0.0;
        TimeBracket shown;
    };
    std::vector<FollowedImpostor> _impostorPlaybacks;
    const FollowedImpostor* impostorOf(size_t sceneIndex) const;
    ImpostorManager* _impostors = nullptr;
    osg::ref_ptr<TimeStepUploader> _uploader;
    ClockRange _dataRange;
    SceneClock _clock;
    double _framesPerSecond;
};

// How one step of a nebula file becomes texels for `settings`'s drawable: the level of
// `resolution` read, the star light swept through it (reflection/emission), packed and rounded
// as the drawable's own textures are. Runs on the prefetch thread.
PrepareTimeStep nebulaFileTimeSteps(const std::string& path, int resolution,
                                    const NebulaSettings& settings, VolumeTextureFormat format);

}  // namespace nebula
