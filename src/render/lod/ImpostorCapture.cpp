#include "render/lod/ImpostorCapture.h"

#include <algorithm>
#include <cmath>
#include <osg/BlendFunc>

#include "render/core/GlEnums.h"

namespace nebula {

namespace {

osg::ref_ptr<osg::Texture2D> makeImage(int size)
{
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
    texture->setTextureSize(size, size);
    // Half floats: 8 bytes a texel, so 1000 impostors of 64^2 x 2 images hold 64 MiB, and
    // 11 bits of mantissa (5e-4 relative) are far below the impostor's own error.
    texture->setInternalFormat(GL_RGBA16F_ARB);
    texture->setSourceFormat(GL_RGBA);
    texture->setSourceType(GL_FLOAT);
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    // The frustum holds the whole occupied sphere, so the border texels are empty (C 0, T 1)
    // and clamping repeats emptiness.
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    return texture;
}

osg::ref_ptr<osg::Camera> makePass(osg::Texture2D* target, const osg::Vec4& clear,
                                   osg::Node* nebula)
{
    osg::ref_ptr<osg::Camera> camera = new osg::Camera;
    camera->setName("ImpostorCapture");
    camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    camera->setRenderOrder(osg::Camera::PRE_RENDER);
    camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    camera->attach(osg::Camera::COLOR_BUFFER0, target);
    camera->setViewport(0, 0, target->getTextureWidth(), target->getTextureHeight());
    camera->setClearColor(clear);
    camera->setClearMask(GL_COLOR_BUFFER_BIT);
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    camera->setCullingMode(camera->getCullingMode() & ~osg::CullSettings::SMALL_FEATURE_CULLING);
    camera->addChild(nebula);
    return camera;
}

}  // namespace

void ImpostorCapture::releaseGLObjects(osg::State* state) const
{
    _radianceCamera->releaseGLObjects(state);
    _transmittanceCamera->releaseGLObjects(state);
}

ImpostorCapture::ImpostorCapture(osg::Node* nebula, int size)
    : _radiance(makeImage(size)), _transmittance(makeImage(size))
{
    _radianceCamera = makePass(_radiance.get(), osg::Vec4(0, 0, 0, 0), nebula);
    _transmittanceCamera = makePass(_transmittance.get(), osg::Vec4(1, 1, 1, 1), nebula);
    // Overrides the drawable's own (ONE, SRC1_COLOR): dst = 0 C + T dst.
    _transmittanceCamera->getOrCreateStateSet()->setAttributeAndModes(
        new osg::BlendFunc(GL_ZERO, GL_SRC1_COLOR),
        osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
}

double ImpostorCapture::aim(const osg::Vec3d& eye, const osg::Vec3d& centre, double radius,
                            double cubeRadius, const osg::Vec3d& up)
{
    osg::Vec3d forward = centre - eye;
    const double distance = forward.length();
    forward /= distance;
    // Any up not along the view will do; the quad carries it, so the image is never rolled.
    osg::Vec3d trueUp = up - forward * (up * forward);
    if (trueUp.length2() < 1e-12) {
        const osg::Vec3d other =
            std::fabs(forward.z()) < 0.9 ? osg::Vec3d(0, 0, 1) : osg::Vec3d(1, 0, 0);
        trueUp = other - forward * (other * forward);
    }
    trueUp.normalize();
    _up = trueUp;

    // The cone that just holds the sphere; ImpostorPolicy keeps the eye well outside it.
    const double sinHalf = std::min(radius / distance, 0.999);
    const double halfAngle = std::asin(sinHalf);
    const double nearPlane = std::max(distance - radius, distance * 1e-3) * 0.5;
    // Planes only clip (no depth test): generous, but every back face must lie between them.
    const double farPlane = (distance + std::max(radius, cubeRadius)) * 2.0;
    for (osg::Camera* camera : {_radianceCamera.get(), _transmittanceCamera.get()}) {
        camera->setViewMatrixAsLookAt(eye, centre, trueUp);
        camera->setProjectionMatrixAsPerspective(2.0 * osg::RadiansToDegrees(halfAngle), 1.0,
                                                 nearPlane, farPlane);
    }
    return distance * std::tan(halfAngle);
}

void ImpostorCapture::cull(osgUtil::CullVisitor& cv)
{
    _radianceCamera->accept(cv);
    _transmittanceCamera->accept(cv);
}

}  // namespace nebula
