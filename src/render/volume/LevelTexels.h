#pragma once
// One level of a nebula's volume as the texels its drawable samples: the star light swept
// through it (reflection/emission) and every channel packed and rounded exactly as the still
// textures are (interleavedTexelUpload). What a streamed time step (ScenePlayback) and a
// nebula's full resolution loaded in the background (FullResolutionResidency) both prepare off
// the frame's thread, and what the impostor level's textures are made from.

#include "physics/reflection_optics.h"
#include "render/stream/TimeStepPrefetcher.h"
#include "render/volume/NebulaDrawable.h"
#include "scene/Scene.h"

namespace nebula {

// Texels of `level` for `settings`'s drawable; the sweep runs on sweepThreads (0: every core).
// Safe on any thread: reads `level` and `settings` only.
PreparedTimeStep levelTexels(const VolumeLevel& level, const NebulaSettings& settings,
                             VolumeTextureFormat format, int sweepThreads);

// The same for a reflection/emission level lit by `stars` through `optics`.
PreparedTimeStep levelTexels(const VolumeLevel& level, const ReflectionEmissionOptics& optics,
                             const std::vector<IlluminatingStar>& stars, VolumeTextureFormat format,
                             int sweepThreads);

// Threads for a sweep made in the background: all cores but the two the renderer uses (its
// thread and the driver's; a software rasteriser draws with every core), at least one.
int backgroundSweepThreads();

// Textures holding `texels` (n^3 voxels): the volume (2 channels for emission-absorption, 4
// for reflection/emission) and, when prepared, the star depths of stars 1..3.
TimeStepTextures texturesOf(const PreparedTimeStep& texels, int n, int volumeChannels,
                            VolumeTextureFormat format);

// Channels of the volume texture of `settings`'s drawable: 4 reflection/emission, 2 otherwise.
int volumeChannelsOf(const NebulaSettings& settings);

}  // namespace nebula
