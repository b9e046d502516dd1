#pragma once
// The square an impostor is drawn on: faces the camera at the nebula's centre and composites the
// impostor's radiance and per-band transmittance like the ray cast (shaders/impostor_quad.*).
// One per nebula per camera; ImpostorManager places it in the cull traversal.

#include <osg/Geometry>
#include <osg/Texture2D>

namespace nebula {

class ShaderLibrary;

class ImpostorQuad : public osg::Geometry {
public:
    ImpostorQuad(osg::Texture2D* radiance, osg::Texture2D* transmittance,
                 osg::ref_ptr<osg::Program> program);

    // How the images were taken: the capturing camera's up (local frame) and the half edge of
    // the square the images span at the centre's distance (ImpostorCapture::aim).
    void setCapture(const osg::Vec3d& up, double halfSize);
    // w in (0, 1]: 1 draws the impostor alone, less its radiance share in a cross-fade.
    void setWeight(double weight);

    // Under a non-planar projection (render/core/CameraProjection.h) the corners are placed by
    // it, per vertex: the square is small (an impostor is a nebula of a few pixels), so its
    // straight edges are where the projection's curvature is least seen.
    void drawImplementation(osg::RenderInfo& renderInfo) const override;
};

osg::ref_ptr<osg::Program> makeImpostorQuadProgram(const ShaderLibrary& shaders);

}  // namespace nebula
