#pragma once
// A camera's non-planar projection (scene/Projection.h) as the drawables that honour it see it.
// The tag rides on the camera itself, so every camera that draws a shared drawable (the main
// view, an impostor's capture, a cube face) gets its own: a camera without one is planar (its
// projection matrix). Drawables read it per draw and set the uniforms of
// shaders/common/projection.glsl on their own program with glUniform, as they set u_cameraTex,
// so no value set for one camera is seen by another.

#include <osg/Camera>
#include <osg/Program>
#include <osg/RenderInfo>

#include "scene/Projection.h"

namespace nebula {

class CameraProjectionTag : public osg::Referenced {
public:
    explicit CameraProjectionTag(const ImmersiveProjection& p) : projection(p) {}
    ImmersiveProjection projection;
};

// Planar removes the tag.
void setCameraProjection(osg::Camera& camera, const ImmersiveProjection& projection);
// The projection of the camera drawing now (Planar without a tag).
ImmersiveProjection currentProjection(osg::RenderInfo& renderInfo);
// Sets u_projection, u_projViewport, u_projHalfFov, u_projTilt on `program` (those it has) for
// the camera drawing now; returns its projection.
ImmersiveProjection applyProjectionUniforms(osg::RenderInfo& renderInfo,
                                            const osg::Program::PerContextProgram* program);

}  // namespace nebula
