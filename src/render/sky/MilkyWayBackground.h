#pragma once
// The Milky Way panorama ([milky_way]) drawn first, behind every nebula and star, as linear HDR
// radiance (shaders/milky_way.*.glsl). A full-screen quad whose fragment shader maps each
// pixel's view direction to the equirectangular image; it needs no depth and no far plane, so it
// is right from the Sun, from inside a nebula and from 10 kpc alike (docs/precision.md).
//
// The sky is fixed to the frame of the node's parent: put the node at the scene root, whose
// frame is ICRS. Only the view's rotation is used, never its translation.

#include <osg/Geometry>
#include <osg/Image>
#include <osg/Texture2D>
#include <string>

namespace nebula {

class ShaderLibrary;

class MilkyWayBackground : public osg::Geometry {
public:
    // `image`: equatorial equirectangular, sRGB-encoded 8-bit (catalogs/sky/README.md).
    MilkyWayBackground(osg::Image* image, const ShaderLibrary& shaders);

    void setBrightness(double stops);
    osg::Texture2D* texture() const { return _texture.get(); }

    // Sets the three vectors that give the ray direction per pixel, in double precision from
    // this draw's model-view and projection matrices, then draws.
    void drawImplementation(osg::RenderInfo& renderInfo) const override;

private:
    osg::ref_ptr<osg::Texture2D> _texture;
};

// Reads an image for the background with OSG's plugins (PNG, JPEG). Null with `error` naming the
// file when it cannot be read or is not an 8-bit RGB, RGBA or grey image.
osg::ref_ptr<osg::Image> readMilkyWayImage(const std::string& path, std::string& error);

// Drawn before OSG's opaque bin (0) and the depth-sorted bin of the nebulae (10).
constexpr int kMilkyWayRenderBin = -10;

}  // namespace nebula
