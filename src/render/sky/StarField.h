#pragma once
// Stars as point sprites (shaders/star_sprite.*.glsl), drawn after every nebula and added to the
// HDR image, each dimmed per band by the nebulae between it and the camera (computed per star in
// the vertex shader by marching the nebulae's own volume textures, same optics as the ray
// caster). Owns its vertex data and GPU state; per draw it sets the camera-dependent uniforms.
//
// Precision (docs/precision.md): each position relative to the field's origin (the Sun for the
// catalogue) is stored as two floats, high + low (splitPosition), ~1e-14 relative together; the
// camera's position in the field's frame is split the same way per draw, from double. The vertex
// shader forms star - camera as (high - camera high) + (low - camera low), exact to float
// rounding of the *difference*, and applies only the view's rotation: a star 1e-5 pc from the
// camera 400 pc from the Sun is placed to ~1e-12 pc, where one float of 400 pc would be off by
// 3e-5 pc (tests/gl/StarNearCameraTest.cpp). The camera in each nebula's texture space is formed
// in double too, so only differences of nearby values are ever formed in float.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Program>
#include <osg/Texture3D>
#include <vector>

#include "render/core/ShaderConstants.h"

namespace nebula {

class ShaderLibrary;

// A double as the sum of two floats: high = float(p), low = float(p - high).
struct SplitPosition {
    osg::Vec3 high;
    osg::Vec3 low;
};
SplitPosition splitPosition(const glm::dvec3& p);

struct StarSprite {
    glm::dvec3 positionPc{0.0};  // world (ICRS, pc)
    double absMag = 0.0;         // absolute V magnitude
    glm::dvec3 colour{1.0};      // linear RGB of unit luminance (photometry_stars.h)
    // The magnitude a frame's limit cuts the star at (StarField::setCutLimit): a flat
    // catalogue's V from the Sun; -inf (the default): never cut.
    double cutMag = -std::numeric_limits<double>::infinity();
};

// What the star pass needs to know of a nebula to attenuate the stars behind or inside it.
struct StarFieldNebula {
    osg::ref_ptr<osg::Texture3D> volume;  // r = density (NebulaDrawable::volumeTexture())
    glm::dmat4 worldFromTexture{1.0};
    double densityScale = 0.0;
    glm::dvec3 extinctionRatio{1.0};
};

class StarField : public osg::Geometry {
public:
    // At most this many nebulae attenuate the stars (one sampler each in the vertex shader).
    static constexpr int kMaxNebulae = kMaxStarNebulae;

    StarField(const std::vector<StarSprite>& stars, const glm::dvec3& originPc,
              const ShaderLibrary& shaders);
    // With the star_sprite program already made (starSpriteProgram): what the star octree's
    // nodes use, made long after the shader library was at hand.
    StarField(const std::vector<StarSprite>& stars, const glm::dvec3& originPc,
              osg::ref_ptr<osg::Program> program);

    void setBrightness(double stops);
    // Star `index` (of those it was made with) is now this one: moved, brighter, another colour
    // (the viewer's panel edits a nebula's star).
    void setStar(size_t index, const StarSprite& star);
    // [stars] bloom: bright stars drawn bigger, their flux unchanged (physics/star_sprite.h).
    void setBloom(bool on) { _bloom = on; }
    // Stars fainter than this apparent V seen from the camera are not drawn (the star octree's
    // limit, which moves with the camera); +inf (the default) draws every star given.
    void setMagLimit(double apparentV) { _magLimit = apparentV; }
    // Only the stars whose cutMag is at most `limit` are drawn (a flat catalogue's limit, which
    // moves with the field of view; +inf: all). The field's stars come sorted by cutMag
    // (catalogStarSprites sorts them; the constructor refuses them otherwise), so this is a
    // draw count: a star left out costs nothing.
    void setCutLimit(double limit);
    // With more than kMaxNebulae, each draw uses the kMaxNebulae whose bounding spheres are
    // nearest the camera: the nebulae that can hide the most sky and whose dust lies in front
    // of the most stars; a far nebula left out leaves its stars undimmed.
    void setNebulae(std::vector<StarFieldNebula> nebulae);
    // Nebula `index` of that list now has this density texture (a time step streamed in).
    void setNebulaVolume(size_t index, osg::ref_ptr<osg::Texture3D> volume);
    // Nebula `index` now has this dust (the viewer's panel changed its density or R_V).
    void setNebulaExtinction(size_t index, double densityScale, const glm::dvec3& ratio);
    // The nebulae's opacity control (NebulaDrawable::setViewOpacity): a star behind is dimmed by
    // the column of dust the eye sees.
    void setViewOpacity(double k) { _viewOpacity = k; }
    // Draw with `source`'s nebulae and view opacity (as they are at each draw) instead of this
    // field's own: a star octree's nodes share one field that everything updating star fields
    // (residency, playback, new light) updates (StarOctreeField::shareNebulaeOf).
    void useNebulaeOf(osg::ref_ptr<const StarField> source) { _nebulaSource = std::move(source); }

    const glm::dvec3& origin() const { return _origin; }
    unsigned starCount() const { return _count; }
    unsigned drawnStarCount() const;  // within the cut limit

    void drawImplementation(osg::RenderInfo& renderInfo) const override;

private:
    glm::dvec3 _origin;
    unsigned _count = 0;
    std::vector<double> _cutMags;  // each star's, non-decreasing; empty when none is ever cut
    double _brightness = 0.0;
    bool _bloom = false;
    double _magLimit = std::numeric_limits<double>::infinity();
    std::vector<StarFieldNebula> _nebulae;
    double _viewOpacity = 1.0;
    osg::ref_ptr<const StarField> _nebulaSource;
};

osg::ref_ptr<osg::Program> starSpriteProgram(const ShaderLibrary& shaders);

// Indices of the at most `count` nebulae whose bounding spheres are nearest eyeWorld (distance
// to the sphere, 0 inside it), nearest first; ties keep the given order.
std::vector<size_t> nearestNebulae(const std::vector<StarFieldNebula>& nebulae,
                                   const glm::dvec3& eyeWorld, size_t count);

// The node to add to a scene: a transform placing the field at its origin, holding the field.
osg::ref_ptr<osg::MatrixTransform> makeStarFieldNode(StarField* field);

}  // namespace nebula
