#pragma once
// One nebula volume, ray-cast on the GPU in a single pass. Owns its 3D texture and program
// state; draws its bounding cube (back faces) and lets the fragment shader march the ray.
// Lives in texture space: a parent transform maps the unit cube to world space.

#include <cstdint>
#include <osg/Geometry>
#include <osg/Texture3D>
#include <string>
#include <vector>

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

// Texture units every caster shares. Time-evolving nebulae (NebulaPlayback) draw a blend of
// two time steps: the later one's volume sits at kUnitVolumeNext.
enum NebulaTextureUnit : int {
    kUnitVolume = 0,
    kUnitVolumeNext = 2,
};

// The textures of one time step as a time-blending drawable samples them.
struct TimeStepTextures {
    osg::ref_ptr<osg::Texture3D> volume;
    osg::ref_ptr<osg::Texture3D> starDepths;  // reflection with two or more stars; else null
    double occupiedRadius = 0.0;              // data/VolumeBounds.h, texture units
};

// The emission-absorption caster, and the base of every ray-cast cube (ReflectionNebulaDrawable):
// the cube, the blend and depth state, the quality uniforms and the per-draw camera position.
class NebulaDrawable : public osg::Geometry {
public:
    // Emission-absorption optics (shaders/nebula_raycast.*). timeBlend: compiled to blend two
    // time steps (setTimeSteps), the program time-evolving data need.
    NebulaDrawable(const VolumeLevel& level, VolumeTextureFormat format,
                   const ShaderLibrary& shaders, bool timeBlend = false);
    // The same over textures made elsewhere (a level several drawables share: the impostor's
    // and, until its full resolution is resident, the full drawable's).
    NebulaDrawable(const TimeStepTextures& textures, const ShaderLibrary& shaders);

    void setOptics(const EmissionAbsorption& optics);
    void setQuality(const RayCastQuality& quality);
    // The opacity control ([render] opacity, physics/reflection_optics.h): the dust the view ray
    // sees is k times as dense, the star light is not swept again. 1 (the default) is physical.
    void setViewOpacity(double k);
    void setJitterSeed(uint32_t seed);

    // r = density in every kind of nebula (StarField samples it for the stars behind).
    osg::Texture3D* volumeTexture() const { return _texture.get(); }

    // Draws (1 - blend) * earlier + blend * later (thesis eq. 3.2), blend in [0, 1]; the empty-
    // space skip uses the larger occupied sphere of the two. Only for a drawable compiled with
    // timeBlend (std::logic_error otherwise). `earlier` becomes volumeTexture().
    virtual void setTimeSteps(const TimeStepTextures& earlier, const TimeStepTextures& later,
                              float blend);
    bool blendsTimeSteps() const { return _timeBlend; }
    // Draws `textures`, a level of `resolution` voxels per edge in this drawable's layout, from
    // now on: the full resolution swapped in once resident, the impostor level back when it is
    // dropped (FullResolutionResidency). Not for a drawable that blends time steps.
    virtual void setResidentTextures(const TimeStepTextures& textures, int resolution);
    // Radius (texture units) outside which the data it draws is zero (data/VolumeBounds.h).
    double occupiedRadius() const { return _occupiedRadius; }

    // Sets the camera position in texture space (computed in double precision from this
    // draw's model-view matrix, so it is right for every camera that draws it), then draws.
    void drawImplementation(osg::RenderInfo& renderInfo) const override;

protected:
    // Replaces the volume texture (same unit and sampler): a new illumination swapped in.
    void setVolumeTexture(osg::ref_ptr<osg::Texture3D> volume);

    // A cube over `volume` (bound to unit 0 as u_volume) drawn with `program`; timeBlend: the
    // program samples u_volumeNext and u_timeBlend too (shaders/common/time_blend.glsl).
    NebulaDrawable(osg::ref_ptr<osg::Texture3D> volume, double occupiedRadius,
                   osg::ref_ptr<osg::Program> program, bool timeBlend = false);

private:
    void buildCube();
    void buildState(osg::ref_ptr<osg::Program> program);
    // The triangle covering the viewport that non-planar projections draw instead of the cube.
    osg::Geometry* screenTriangle() const;

    osg::ref_ptr<osg::Texture3D> _texture;
    double _occupiedRadius;  // texture units; see data/VolumeBounds.h
    bool _timeBlend;
    mutable osg::ref_ptr<osg::Geometry> _screenTriangle;  // made on first non-planar draw
};

// The #define line that compiles a caster's time-step blend in ("" without).
std::string timeBlendDefine(bool timeBlend);

// What a texture holds, and what a streamed time step uploads into one: texels rounded to half
// precision (quantizeToHalf), in the format's own type (uint16 bits for Half, float for Float).
struct TexelUpload {
    std::vector<uint16_t> half;
    std::vector<float> full;
    const void* data() const
    {
        return half.empty() ? static_cast<const void*>(full.data()) : half.data();
    }
    size_t bytes() const { return half.size() * 2 + full.size() * 4; }
};

// The channels of a texture, one array each (channels[c][i], voxel i, x fastest); null is 0.
using TexelChannels = std::vector<const float*>;

// Texel i channel c = channels[c][i], interleaved and rounded in one pass. Every volume texture,
// still or streamed, is made through this.
TexelUpload interleavedTexelUpload(const TexelChannels& channels, size_t count,
                                   VolumeTextureFormat format);
// halfBitsToFloat(floatToHalfBits(value)) bit for bit, fast for normal halves (streamed steps
// round millions of texels each).
float roundedToHalf(float value);

// The emission-absorption caster's RG layout: r = density, g = emission.
TexelChannels densityEmissionChannels(const VolumeLevel& level);
osg::ref_ptr<osg::Texture3D> makeVolumeTexture(const VolumeLevel& level,
                                               VolumeTextureFormat format);

// A 3D RG, RGB or RGBA texture of `texels` (made in `format`); linear filtering, clamp to edge.
osg::ref_ptr<osg::Texture3D> makeTexture3D(int nx, int ny, int nz, int channels,
                                           const TexelUpload& texels, VolumeTextureFormat format);

// An n^3 texture of `channels` (2..4) allocated on first use with no data: what streamed time
// steps are uploaded into, slice by slice (TimeStepUploader). Same filtering as makeTexture3D.
osg::ref_ptr<osg::Texture3D> makeEmptyTexture3D(int n, int channels, VolumeTextureFormat format);
// Bytes the GPU holds for such a texture (what makeEmptyTexture3D allocates).
size_t texture3DBytes(int n, int channels, VolumeTextureFormat format);

}  // namespace nebula
