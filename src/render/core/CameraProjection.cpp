#include "render/core/CameraProjection.h"

#include <cmath>
#include <osg/GLExtensions>
#include <osg/Viewport>

namespace nebula {

void setCameraProjection(osg::Camera& camera, const ImmersiveProjection& projection)
{
    camera.setUserData(
        projection.kind == ProjectionKind::Planar ? nullptr : new CameraProjectionTag(projection));
}

ImmersiveProjection currentProjection(osg::RenderInfo& renderInfo)
{
    const osg::Camera* camera = renderInfo.getCurrentCamera();
    if (camera)
        if (const auto* tag = dynamic_cast<const CameraProjectionTag*>(camera->getUserData()))
            return tag->projection;
    return {};
}

ImmersiveProjection applyProjectionUniforms(osg::RenderInfo& renderInfo,
                                            const osg::Program::PerContextProgram* program)
{
    const ImmersiveProjection p = currentProjection(renderInfo);
    if (!program) return p;
    osg::State& state = *renderInfo.getState();
    osg::GLExtensions* gl = state.get<osg::GLExtensions>();
    auto location = [&](const char* name) {
        return program->getUniformLocation(osg::Uniform::getNameID(name));
    };
    if (const GLint l = location("u_projection"); l >= 0) gl->glUniform1i(l, int(p.kind));
    if (p.kind == ProjectionKind::Planar) return p;
    if (const GLint l = location("u_projViewport"); l >= 0) {
        const osg::Viewport* vp = state.getCurrentViewport();
        gl->glUniform4f(l, vp ? float(vp->x()) : 0.0f, vp ? float(vp->y()) : 0.0f,
                        vp ? float(vp->width()) : 1.0f, vp ? float(vp->height()) : 1.0f);
    }
    const double deg = 3.14159265358979323846 / 180.0;
    if (const GLint l = location("u_projHalfFov"); l >= 0)
        gl->glUniform1f(l, float(0.5 * p.fisheyeFovDeg * deg));
    if (const GLint l = location("u_projTilt"); l >= 0) gl->glUniform1f(l, float(p.tiltDeg * deg));
    if (const GLint l = location("u_projOdsOffset"); l >= 0)
        gl->glUniform1f(l, float(p.odsEyeOffsetPc));
    return p;
}

}  // namespace nebula
