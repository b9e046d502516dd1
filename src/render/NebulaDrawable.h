#pragma once
// One nebula volume, ray-cast on the GPU in a single pass. Owns its 3D texture and program
// state; draws its bounding cube (back faces) and lets the fragment shader march the ray.
// Lives in texture space: a parent transform maps the unit cube to world space.

#include <cstdint>

#include <osg/Geometry>
#include <osg/Texture3D>

#include "data/NebulaVolume.h"
#include "physics/emission_absorption.h"

namespace nebula {

class ShaderLibrary;

// How voxels are stored on the GPU. Both hold exactly the half-rounded values (quantizeToHalf),
// so images do not depend on the choice: half is what GPUs filter fastest and holds half the
// bytes; float spares a software rasteriser (llvmpipe) the half-to-float conversion of every
// texel it filters, about 10 % of a frame there.
enum class VolumeTextureFormat { Half, Float };

// Float on software rasterisers (llvmpipe, softpipe, SwiftShader), half elsewhere. Needs a
// current GL context.
VolumeTextureFormat preferredVolumeTextureFormat();

struct RayCastQuality {
    int steps = 128;  // segments per cube edge
    bool jitter = true;
    uint32_t jitterSeed = 0;
};

// The emission-absorption caster, and the base of every ray-cast cube (ReflectionNebulaDrawable):
// the cube, the blend and depth state, the quality uniforms and the per-draw camera position.
class NebulaDrawable : public osg::Geometry {
public:
    // Emission-absorption optics (shaders/nebula_raycast.*).
    NebulaDrawable(const VolumeLevel& level, VolumeTextureFormat format, const ShaderLibrary& shaders);

    void setOptics(const EmissionAbsorption& optics);
    void setQuality(const RayCastQuality& quality);
    void setJitterSeed(uint32_t seed);

    // r = density in every kind of nebula (StarField samples it for the stars behind).
    osg::Texture3D* volumeTexture() const { return _texture.get(); }

    // Sets the camera position in texture space (computed in double precision from this
    // draw's model-view matrix, so it is right for every camera that draws it), then draws.
    void drawImplementation(osg::RenderInfo& renderInfo) const override;

protected:
    // Replaces the volume texture (same unit and sampler): a new illumination swapped in.
    void setVolumeTexture(osg::ref_ptr<osg::Texture3D> volume);

    // A cube over `volume` (bound to unit 0 as u_volume) drawn with `program`.
    NebulaDrawable(osg::ref_ptr<osg::Texture3D> volume, double occupiedRadius,
                   osg::ref_ptr<osg::Program> program);

private:
    void buildCube();
    void buildState(osg::ref_ptr<osg::Program> program);

    osg::ref_ptr<osg::Texture3D> _texture;
    double _occupiedRadius;  // texture units; see data/VolumeBounds.h
};

// A 3D RG texture (r = density, g = emission) holding exactly the half-rounded values that
// quantizeToHalf gives on the CPU.
osg::ref_ptr<osg::Texture3D> makeVolumeTexture(const VolumeLevel& level, VolumeTextureFormat format);

// A 3D RGB or RGBA texture from interleaved floats (values[i * channels + c], x fastest),
// stored half-rounded in either format like makeVolumeTexture; linear filtering, clamp to edge.
osg::ref_ptr<osg::Texture3D> makeTexture3D(int nx, int ny, int nz, int channels,
                                           const float* texelValues, VolumeTextureFormat format);

}  // namespace nebula
