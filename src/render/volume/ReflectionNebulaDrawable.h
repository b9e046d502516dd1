#pragma once
// One reflection/emission nebula ray-cast on the GPU (shaders/nebula_reflection.frag.glsl;
// the model is physics/reflection_optics.h). Owns its textures: the volume (rho, e_Ha, e_O3 and
// the first illuminating star's optical depth tau_0), the other stars' tau_1..3 when there are
// any, and the band scattering table.

#include <memory>
#include <osg/Texture2D>
#include <string>
#include <vector>

#include "physics/reflection_optics.h"
#include "physics/star_transmittance.h"
#include "render/volume/NebulaDrawable.h"

namespace nebula {

// Texture units of the reflection shaders (distinct per sampler type, as GL requires).
// (Units 0 and 2 are NebulaTextureUnit's volume and next volume.)
enum ReflectionTextureUnit : int {
    kUnitStarDepths = 1,      // tau of stars 1..3
    kUnitStarDepthsNext = 3,  // the same for the later of two time steps (time blend)
    kUnitBandTable = 5,
    kUnitDiffuseFluence = 6,  // multiple scattering (MultipleScattering.h): fluence per band
    kUnitDiffuseFlow = 7,     // and the mean direction of the scattered light's flow
};

// The [OIII] channel of a level: its own where the data have one, else the emission channel
// (reflection_optics.h: e_O3 = e where the data hold a single ionised-gas channel).
const GridF& oiiiChannel(const VolumeLevel& level);

// The program `name` (.frag.glsl, with the ray-cast vertex shader) compiled for starCount
// illuminating stars (NEBULA_STAR_COUNT in shaders/common/reflection_source.glsl).
// The table's tau spacing is compiled in too (NEBULA_LINEAR_TAU_ROWS); the renderer's own tables
// are log-spaced.
// timeBlend: compiled to blend two time steps (NEBULA_TIME_BLEND, common/time_blend.glsl).
// diffuseLight: compiled to add multiple scattering from the solve's textures
// (NEBULA_DIFFUSE_LIGHT), two more fetches a sample.
osg::ref_ptr<osg::Program> reflectionProgram(const ShaderLibrary& shaders, const std::string& name,
                                             int starCount, TauSpacing tauSpacing = TauSpacing::Log,
                                             bool timeBlend = false, bool diffuseLight = false);

// RGBA: rho, e_Ha, e_O3 and tau of the first star (0 without stars), all at the level's
// resolution; and RGB: tau of stars 1, 2, 3 (0 where there are fewer). The *Channels functions
// give those layouts (interleavedTexelUpload), the still textures' and a streamed step's;
// starDepthChannels is empty with fewer than two stars.
TexelChannels reflectionVolumeChannels(const VolumeLevel& level,
                                       const std::vector<StarTransmittanceField>& stars);
TexelChannels starDepthChannels(const std::vector<StarTransmittanceField>& stars);
osg::ref_ptr<osg::Texture3D> makeReflectionVolumeTexture(
    const VolumeLevel& level, const std::vector<StarTransmittanceField>& stars,
    VolumeTextureFormat format);
osg::ref_ptr<osg::Texture3D> makeStarDepthsTexture(const std::vector<StarTransmittanceField>& stars,
                                                   VolumeTextureFormat format);

// Binds the star-depth texture (two or more stars) and its sampler to a reflection program.
void bindStarDepths(osg::StateSet& state, const std::vector<StarTransmittanceField>& stars,
                    VolumeTextureFormat format);
osg::ref_ptr<osg::Texture2D> makeBandTableTexture(const BandScatteringTable& table);

// Binds the table, its axes and the medium's uniforms shared by every reflection program.
void applyReflectionUniforms(osg::StateSet& state, const ReflectionEmissionOptics& optics,
                             const ScatteringTable& axes, double sizePc,
                             const std::vector<IlluminatingStar>& stars);

class ReflectionNebulaDrawable : public NebulaDrawable {
public:
    // transmittance[s] belongs to star s of setMedium's list, all at the level's resolution.
    // tauSpacing: that of the scattering tables setMedium will be given.
    // timeBlend: compiled to blend two time steps (setTimeSteps), for time-evolving data.
    ReflectionNebulaDrawable(const VolumeLevel& level,
                             const std::vector<StarTransmittanceField>& transmittance,
                             VolumeTextureFormat format, const ShaderLibrary& shaders,
                             TauSpacing tauSpacing = TauSpacing::Log, bool timeBlend = false);

    // Over textures made elsewhere (NebulaDrawable's twin constructor): a level of `resolution`
    // voxels per edge for starCount stars (its star depths with two or more), not blending.
    ReflectionNebulaDrawable(const TimeStepTextures& textures, int resolution, size_t starCount,
                             const ShaderLibrary& shaders, TauSpacing tauSpacing = TauSpacing::Log);

    // Also the star depths (units 1 and 3) when there are two or more stars.
    void setTimeSteps(const TimeStepTextures& earlier, const TimeStepTextures& later,
                      float blend) override;

    // Optics, the table (axes of `axes`, values of `bandTable`), the cube's size and the stars.
    void setMedium(const ReflectionEmissionOptics& optics, const ScatteringTable& axes,
                   const BandScatteringTable& bandTable, double sizePc,
                   const std::vector<IlluminatingStar>& stars);

    // Also the star depths and the uniforms that follow the resolution (the cell the table's
    // tau is looked up for, the star's minimum distance).
    void setResidentTextures(const TimeStepTextures& textures, int resolution) override;

    // Multiple scattering: the solve's fluence and flow textures (MultipleScattering.h) added
    // at every sample; null turns it off. Switches to the program compiled for it.
    void setDiffuseLight(osg::Texture3D* fluence, osg::Texture3D* flow);

    // Swaps in new star light for the same level and the same number of stars (what
    // IlluminationUpdater computed in the background); setMedium then sets the new medium.
    void setIllumination(const VolumeLevel& level,
                         const std::vector<StarTransmittanceField>& transmittance,
                         VolumeTextureFormat format);

    int resolution() const { return _resolution; }
    size_t starCount() const { return _starCount; }

private:
    void initState(bool timeBlend);
    void setResolutionUniforms();

    int _resolution;
    size_t _starCount;
    TauSpacing _tauSpacing;
    double _sizePc = 1.0;           // setMedium's
    const ShaderLibrary* _shaders;  // outlives the drawable (SceneRenderer owns both)
    bool _timeBlend;
    bool _diffuseLight = false;
};

}  // namespace nebula
