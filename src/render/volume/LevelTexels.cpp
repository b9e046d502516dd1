#include "render/volume/LevelTexels.h"

#include <algorithm>
#include <thread>

#include "data/VolumeBounds.h"
#include "render/volume/ReflectionMedium.h"
#include "render/volume/ReflectionNebulaDrawable.h"
#include "scene/NebulaOptics.h"

namespace nebula {

PreparedTimeStep levelTexels(const VolumeLevel& level, const NebulaSettings& settings,
                             VolumeTextureFormat format, int sweepThreads)
{
    const size_t count = level.density.values().size();
    PreparedTimeStep prepared;
    prepared.occupiedRadius = occupiedRadius(level);
    if (settings.opticsModel != OpticsModel::ReflectionEmission) {
        prepared.volume = std::make_shared<const TexelUpload>(
            interleavedTexelUpload(densityEmissionChannels(level), count, format));
        return prepared;
    }
    return levelTexels(level, reflectionOptics(settings), illuminatingStars(settings), format,
                       sweepThreads);
}

PreparedTimeStep levelTexels(const VolumeLevel& level, const ReflectionEmissionOptics& optics,
                             const std::vector<IlluminatingStar>& stars, VolumeTextureFormat format,
                             int sweepThreads)
{
    const size_t count = level.density.values().size();
    PreparedTimeStep prepared;
    prepared.occupiedRadius = occupiedRadius(level);
    const std::vector<StarTransmittanceField> tau = sweepStars(level, stars, optics, sweepThreads);
    prepared.volume = std::make_shared<const TexelUpload>(
        interleavedTexelUpload(reflectionVolumeChannels(level, tau), count, format));
    if (tau.size() >= 2)
        prepared.starDepths = std::make_shared<const TexelUpload>(
            interleavedTexelUpload(starDepthChannels(tau), count, format));
    return prepared;
}

// On this 2-core machine that is one thread: a sweep on both cores, even at nice 19, made the
// worst streamed frame 1.8x slower instead of 1.4x.
int backgroundSweepThreads()
{
    const int cores = int(std::thread::hardware_concurrency());
    return std::max(1, cores - 2);
}

TimeStepTextures texturesOf(const PreparedTimeStep& texels, int n, int volumeChannels,
                            VolumeTextureFormat format)
{
    TimeStepTextures textures;
    textures.occupiedRadius = texels.occupiedRadius;
    textures.volume = makeTexture3D(n, n, n, volumeChannels, *texels.volume, format);
    if (texels.starDepths)
        textures.starDepths = makeTexture3D(n, n, n, 3, *texels.starDepths, format);
    return textures;
}

int volumeChannelsOf(const NebulaSettings& settings)
{
    return settings.opticsModel == OpticsModel::ReflectionEmission ? 4 : 2;
}

}  // namespace nebula
