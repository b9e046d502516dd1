#pragma once
// The render-to-texture half of an impostor: two pre-render cameras that ray-cast one nebula
// (a drawable of its coarse level) from the main camera's eye into a square frustum around it,
// one pass for the premultiplied radiance and one for the per-band transmittance. Dual-source
// blending has a single colour output, so the two cannot share a pass (no MRT): the radiance
// pass clears to 0 and blends C + T 0 = C; the transmittance pass clears to 1 and blends
// 0 C + T 1 = T. Each image is the nebula alone.
//
// The cameras are traversed only from ImpostorManager's cull callback and only in the frames
// that (re-)make the impostor; in the others the textures keep what they hold.

#include <osg/Camera>
#include <osg/Texture2D>
#include <osgUtil/CullVisitor>

namespace nebula {

class ImpostorCapture : public osg::Referenced {
public:
    // `nebula`: the coarse drawable under its texture -> world transform (shared by the cameras
    // of every capture of that nebula). `size`: texels per edge.
    ImpostorCapture(osg::Node* nebula, int size);
    // The cameras' render stages hold their framebuffer objects, which nothing else releases
    // before the context goes (the viewer's quit check counted them). Only with the context's
    // state: OSG's render-stage cache releases nothing for a null one.
    void releaseGLObjects(osg::State* state) const;

    // Points both cameras from `eye` at the sphere (centre, radius) that holds the nebula's
    // non-zero voxels, in the frame of the node that holds the nebulae (the cameras are
    // absolute: that node must sit at the world's origin, as BuiltScene's root does); the far
    // plane also holds the cube's back faces (cubeRadius: its circumsphere). Returns the half
    // edge, at the centre's distance, of the square the images span (what the quad needs).
    // `up`: the main camera's up.
    double aim(const osg::Vec3d& eye, const osg::Vec3d& centre, double radius, double cubeRadius,
               const osg::Vec3d& up);

    // Adds both passes to this frame as pre-render stages of the camera being culled.
    void cull(osgUtil::CullVisitor& cv);

    osg::Texture2D* radiance() const { return _radiance.get(); }
    osg::Texture2D* transmittance() const { return _transmittance.get(); }
    // The up the last aim() used (unit, orthogonal to the view direction).
    const osg::Vec3d& up() const { return _up; }

private:
    osg::ref_ptr<osg::Texture2D> _radiance;
    osg::ref_ptr<osg::Texture2D> _transmittance;
    osg::ref_ptr<osg::Camera> _radianceCamera;
    osg::ref_ptr<osg::Camera> _transmittanceCamera;
    osg::Vec3d _up{0, 0, 1};
};

}  // namespace nebula
