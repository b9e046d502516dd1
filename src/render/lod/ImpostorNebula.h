#pragma once
// The drawable an impostor ray-casts: a second drawable of the nebula's own kind (emission-
// absorption or reflection/emission) on a coarse level of its volume, with its own small
// textures (the level, and for reflection/emission the star transmittance swept through that
// level), so that an impostor never needs the full-resolution data on the GPU. Those textures
// are NebulaNode::coarse where the builder deferred the full resolution (shared with the full
// drawable until that is resident), else made here.

#include <osg/MatrixTransform>

#include "render/core/SceneGraphBuilder.h"
#include "render/volume/NebulaDrawable.h"
#include "scene/LodSettings.h"
#include "scene/Scene.h"

namespace nebula {

class ShaderLibrary;

// The level an impostor uses: the finest of at most lod.impostorLevel voxels per edge.
const VolumeLevel& impostorLevel(const NebulaNode& node, const LodSettings& lod);

// The coarse drawable under its own copy of the nebula's texture -> world transform. For an
// evolving nebula it blends time steps too (ScenePlayback streams its coarse level).
osg::ref_ptr<osg::MatrixTransform> makeImpostorNebula(const NebulaNode& node,
                                                      const NebulaSettings& settings,
                                                      const Scene& scene,
                                                      VolumeTextureFormat format,
                                                      const ShaderLibrary& shaders);

}  // namespace nebula
