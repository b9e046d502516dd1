#include "render/lod/ImpostorNebula.h"

#include <algorithm>

#include "physics/extinction.h"
#include "physics/reflection_optics.h"
#include "render/volume/ReflectionMedium.h"
#include "render/volume/ReflectionNebulaDrawable.h"
#include "scene/NebulaOptics.h"

namespace nebula {

namespace {

osg::ref_ptr<NebulaDrawable> makeReflectionImpostor(const NebulaNode& node,
                                                    const NebulaSettings& settings,
                                                    const VolumeLevel& level,
                                                    VolumeTextureFormat format,
                                                    const ShaderLibrary& shaders)
{
    // As SceneGraphBuilder's full drawable, on the coarse level; the tables are the node's.
    osg::ref_ptr<ReflectionNebulaDrawable> drawable = new ReflectionNebulaDrawable(
        level, sweepStars(level, illuminatingStars(settings), reflectionOptics(settings)), format,
        shaders, node.tables[0]->params.tauSpacing, node.evolves());
    setMediumOf(*drawable, node, settings);
    return drawable;
}

}  // namespace

const VolumeLevel& impostorLevel(const NebulaNode& node, const LodSettings& lod)
{
    return node.volume->levelAtMost(lod.impostorLevel);
}

osg::ref_ptr<osg::MatrixTransform> makeImpostorNebula(const NebulaNode& node,
                                                      const NebulaSettings& settings,
                                                      const Scene& scene,
                                                      VolumeTextureFormat format,
                                                      const ShaderLibrary& shaders)
{
    const VolumeLevel& level = impostorLevel(node, scene.lod);
    osg::ref_ptr<NebulaDrawable> drawable;
    if (node.defersFullResolution()) {
        drawable = makeCoarseDrawable(node, settings, shaders);  // the level's shared textures
    } else if (settings.opticsModel == OpticsModel::ReflectionEmission) {
        drawable = makeReflectionImpostor(node, settings, level, format, shaders);
    } else {
        drawable = new NebulaDrawable(level, format, shaders, node.evolves());
        drawable->setOptics(settings.optics);
    }
    RayCastQuality quality;
    // Two segments per voxel of the coarse level sample it fully; more only costs time.
    quality.steps = std::min(scene.render.steps, 2 * level.resolution());
    quality.jitter = scene.render.jitter;
    quality.jitterSeed = scene.render.jitterSeed;
    drawable->setQuality(quality);
    drawable->setName(settings.name + " (impostor)");
    osg::ref_ptr<osg::MatrixTransform> transform =
        new osg::MatrixTransform(node.transform->getMatrix());
    transform->addChild(drawable.get());
    return transform;
}

}  // namespace nebula
