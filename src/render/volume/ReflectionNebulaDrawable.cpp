#include "render/volume/ReflectionNebulaDrawable.h"

#include <cmath>
#include <osg/Image>
#include <stdexcept>
#include <string>

#include "data/VolumeBounds.h"
#include "physics/extinction.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

osg::ref_ptr<osg::Program> reflectionProgram(const ShaderLibrary& shaders, const std::string& name,
                                             int starCount, TauSpacing tauSpacing, bool timeBlend,
                                             bool diffuseLight)
{
    if (starCount < 0 || starCount > kMaxIlluminatingStars)
        throw std::invalid_argument("a nebula has at most 4 illuminating stars");
    const bool linear = tauSpacing == TauSpacing::Linear;
    return shaders.program(
        name + "_" + std::to_string(starCount) + "_stars" + (linear ? "_linear_tau" : "") +
            (timeBlend ? "_time_blend" : "") + (diffuseLight ? "_diffuse_light" : ""),
        "nebula_raycast.vert.glsl", name + ".frag.glsl",
        "#define NEBULA_STAR_COUNT " + std::to_string(starCount) + "\n" +
            (linear ? "#define NEBULA_LINEAR_TAU_ROWS 1\n" : "") +
            (diffuseLight ? "#define NEBULA_DIFFUSE_LIGHT 1\n" : "") + timeBlendDefine(timeBlend));
}

const GridF& oiiiChannel(const VolumeLevel& level)
{
    return level.oiii.values().empty() ? level.emission : level.oiii;
}

TexelChannels reflectionVolumeChannels(const VolumeLevel& level,
                                       const std::vector<StarTransmittanceField>& stars)
{
    for (const StarTransmittanceField& star : stars)
        if (star.opticalDepthV.size() != level.density.values().size())
            throw std::invalid_argument("star optical depth not at the level's resolution");
    return {level.density.values().data(), level.emission.values().data(),
            oiiiChannel(level).values().data(),
            stars.empty() ? nullptr : stars[0].opticalDepthV.data()};
}

TexelChannels starDepthChannels(const std::vector<StarTransmittanceField>& stars)
{
    if (stars.size() < 2) return {};
    TexelChannels channels(3, nullptr);
    for (size_t s = 1; s < stars.size() && s < 4; ++s)
        channels[s - 1] = stars[s].opticalDepthV.data();
    return channels;
}

osg::ref_ptr<osg::Texture3D> makeReflectionVolumeTexture(
    const VolumeLevel& level, const std::vector<StarTransmittanceField>& stars,
    VolumeTextureFormat format)
{
    const int n = level.resolution();
    return makeTexture3D(n, n, n, 4,
                         interleavedTexelUpload(reflectionVolumeChannels(level, stars),
                                                level.density.values().size(), format),
                         format);
}

osg::ref_ptr<osg::Texture3D> makeStarDepthsTexture(const std::vector<StarTransmittanceField>& stars,
                                                   VolumeTextureFormat format)
{
    if (stars.size() < 2) return nullptr;
    const StarTransmittanceField& first = stars[0];
    return makeTexture3D(
        first.nx, first.ny, first.nz, 3,
        interleavedTexelUpload(starDepthChannels(stars), first.opticalDepthV.size(), format),
        format);
}

void bindStarDepths(osg::StateSet& state, const std::vector<StarTransmittanceField>& stars,
                    VolumeTextureFormat format)
{
    state.addUniform(new osg::Uniform("u_starDepths", int(kUnitStarDepths)));
    if (osg::ref_ptr<osg::Texture3D> depths = makeStarDepthsTexture(stars, format))
        state.setTextureAttributeAndModes(kUnitStarDepths, depths.get());
}

osg::ref_ptr<osg::Texture2D> makeBandTableTexture(const BandScatteringTable& table)
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    // s = theta (columns), t = tau (rows): texel (j, i) is Q(tau_i, theta_j).
    // RGBA, the fourth channel unused: llvmpipe filters 16-byte texels faster than 12-byte ones
    // (the single-scattering frame 5 % faster, measured A/B; 64 x 360 texels: 360 KiB).
    image->allocateImage(table.thetaBins, table.tauBins, 1, GL_RGBA, GL_FLOAT);
    image->setInternalTextureFormat(GL_RGBA32F_ARB);
    float* texels = reinterpret_cast<float*>(image->data());
    for (size_t i = 0; i * 3 < table.values.size(); ++i) {
        for (int c = 0; c < 3; ++c) texels[4 * i + c] = table.values[3 * i + c];
        texels[4 * i + 3] = 0.0f;
    }
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D(image.get());
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    texture->setResizeNonPowerOfTwoHint(false);
    return texture;
}

void applyReflectionUniforms(osg::StateSet& state, const ReflectionEmissionOptics& optics,
                             const ScatteringTable& axes, double sizePc,
                             const std::vector<IlluminatingStar>& stars)
{
    if (stars.size() > size_t(kMaxIlluminatingStars))
        throw std::invalid_argument("a nebula has at most 4 illuminating stars");
    auto vec3 = [](const glm::dvec3& v) { return osg::Vec3(v.x, v.y, v.z); };
    auto setFloat = [&](const char* name, double v) {
        state.getOrCreateUniform(name, osg::Uniform::FLOAT)->set(float(v));
    };
    auto setVec3 = [&](const char* name, const glm::dvec3& v) {
        state.getOrCreateUniform(name, osg::Uniform::FLOAT_VEC3)->set(vec3(v));
    };
    const ScatteringTableParams& p = axes.params;
    const bool logSpacing = p.tauSpacing == TauSpacing::Log;
    setFloat("u_tauBins", p.tauBins);
    setFloat("u_tauMin", p.tauMin);
    setFloat("u_tauSpan", logSpacing ? std::log(p.tauMax / p.tauMin) : p.tauMax - p.tauMin);
    setFloat("u_densityScale", optics.densityScale);
    setVec3("u_relativeExtinction", relativeExtinctionRgb(optics.R_V));
    setVec3("u_phaseG", optics.g);  // the multiple-scattering lobe's (diffuse_light.h)
    setFloat("u_inverseAlbedo", 1.0 / std::max(optics.albedo, kMinAlbedo));
    setVec3("u_haEmission", optics.haStrength * optics.haColor);
    setVec3("u_o3Emission", optics.o3Strength * optics.o3Color);
    setFloat("u_sizePc", sizePc);
    setVec3("u_bandGain",
            glm::dvec3(std::exp2(optics.bandExposure.x), std::exp2(optics.bandExposure.y),
                       std::exp2(optics.bandExposure.z)));
    osg::Uniform* positions =
        state.getOrCreateUniform("u_starTex", osg::Uniform::FLOAT_VEC3, kMaxIlluminatingStars);
    osg::Uniform* luminosities = state.getOrCreateUniform(
        "u_starLuminosity", osg::Uniform::FLOAT_VEC3, kMaxIlluminatingStars);
    for (int s = 0; s < kMaxIlluminatingStars; ++s) {
        const bool used = s < int(stars.size());
        positions->setElement(s, used ? vec3(stars[s].positionTex) : osg::Vec3());
        luminosities->setElement(s, used ? vec3(stars[s].luminosityRgb) : osg::Vec3());
    }
    state.addUniform(new osg::Uniform("u_bandTable", int(kUnitBandTable)));
}

ReflectionNebulaDrawable::ReflectionNebulaDrawable(
    const VolumeLevel& level, const std::vector<StarTransmittanceField>& transmittance,
    VolumeTextureFormat format, const ShaderLibrary& shaders, TauSpacing tauSpacing, bool timeBlend)
    : NebulaDrawable(makeReflectionVolumeTexture(level, transmittance, format),
                     nebula::occupiedRadius(level),
                     reflectionProgram(shaders, "nebula_reflection", int(transmittance.size()),
                                       tauSpacing, timeBlend),
                     timeBlend),
      _resolution(level.resolution()),
      _starCount(transmittance.size()),
      _tauSpacing(tauSpacing),
      _shaders(&shaders),
      _timeBlend(timeBlend)
{
    bindStarDepths(*getOrCreateStateSet(), transmittance, format);
    initState(timeBlend);
}

ReflectionNebulaDrawable::ReflectionNebulaDrawable(const TimeStepTextures& textures, int resolution,
                                                   size_t starCount, const ShaderLibrary& shaders,
                                                   TauSpacing tauSpacing)
    : NebulaDrawable(
          textures.volume, textures.occupiedRadius,
          reflectionProgram(shaders, "nebula_reflection", int(starCount), tauSpacing, false),
          false),
      _resolution(resolution),
      _starCount(starCount),
      _tauSpacing(tauSpacing),
      _shaders(&shaders),
      _timeBlend(false)
{
    if ((starCount >= 2) != bool(textures.starDepths))
        throw std::invalid_argument(
            "ReflectionNebulaDrawable: star depths are for two or more stars");
    osg::StateSet* state = getOrCreateStateSet();
    state->addUniform(new osg::Uniform("u_starDepths", int(kUnitStarDepths)));
    if (textures.starDepths)
        state->setTextureAttributeAndModes(kUnitStarDepths, textures.starDepths.get());
    initState(false);
}

void ReflectionNebulaDrawable::initState(bool timeBlend)
{
    osg::StateSet* state = getOrCreateStateSet();
    state->addUniform(new osg::Uniform("u_diffuseFluence", int(kUnitDiffuseFluence)));
    state->addUniform(new osg::Uniform("u_diffuseFlow", int(kUnitDiffuseFlow)));
    setResolutionUniforms();
    if (timeBlend) {
        state->addUniform(new osg::Uniform("u_starDepthsNext", int(kUnitStarDepthsNext)));
        if (osg::StateAttribute* depths =
                state->getTextureAttribute(kUnitStarDepths, osg::StateAttribute::TEXTURE))
            state->setTextureAttributeAndModes(kUnitStarDepthsNext, depths);
    }
}

void ReflectionNebulaDrawable::setResolutionUniforms()
{
    osg::StateSet* state = getOrCreateStateSet();
    state->getOrCreateUniform("u_cell", osg::Uniform::FLOAT)->set(float(1.0 / _resolution));
    // Half the finest voxel, as illumination.h minimumStarDistance.
    state->getOrCreateUniform("u_rMinPc", osg::Uniform::FLOAT)
        ->set(float(0.5 / _resolution * _sizePc));
}

void ReflectionNebulaDrawable::setResidentTextures(const TimeStepTextures& textures, int resolution)
{
    if ((_starCount >= 2) != bool(textures.starDepths))
        throw std::invalid_argument("setResidentTextures: star depths are for two or more stars");
    NebulaDrawable::setResidentTextures(textures, resolution);
    if (textures.starDepths)
        getOrCreateStateSet()->setTextureAttributeAndModes(kUnitStarDepths,
                                                           textures.starDepths.get());
    _resolution = resolution;
    setResolutionUniforms();
}

void ReflectionNebulaDrawable::setTimeSteps(const TimeStepTextures& earlier,
                                            const TimeStepTextures& later, float blend)
{
    NebulaDrawable::setTimeSteps(earlier, later, blend);
    if (_starCount < 2) return;
    if (!earlier.starDepths || !later.starDepths)
        throw std::invalid_argument("setTimeSteps: star depths expected for two or more stars");
    osg::StateSet* state = getOrCreateStateSet();
    state->setTextureAttributeAndModes(kUnitStarDepths, earlier.starDepths.get());
    state->setTextureAttributeAndModes(kUnitStarDepthsNext, later.starDepths.get());
}

void ReflectionNebulaDrawable::setMedium(const ReflectionEmissionOptics& optics,
                                         const ScatteringTable& axes,
                                         const BandScatteringTable& bandTable, double sizePc,
                                         const std::vector<IlluminatingStar>& stars)
{
    if (stars.size() != _starCount)
        throw std::invalid_argument("setMedium: one transmittance volume per star expected");
    if (axes.params.tauSpacing != _tauSpacing)
        throw std::invalid_argument(
            "setMedium: the table's tau spacing differs from the program's");
    osg::StateSet* state = getOrCreateStateSet();
    applyReflectionUniforms(*state, optics, axes, sizePc, stars);
    state->setTextureAttributeAndModes(kUnitBandTable, makeBandTableTexture(bandTable).get());
    _sizePc = sizePc;
    setResolutionUniforms();
}

void ReflectionNebulaDrawable::setIllumination(
    const VolumeLevel& level, const std::vector<StarTransmittanceField>& transmittance,
    VolumeTextureFormat format)
{
    if (transmittance.size() != _starCount || level.resolution() != _resolution)
        throw std::invalid_argument("setIllumination: same level and star count expected");
    setVolumeTexture(makeReflectionVolumeTexture(level, transmittance, format));
    bindStarDepths(*getOrCreateStateSet(), transmittance, format);
}

void ReflectionNebulaDrawable::setDiffuseLight(osg::Texture3D* fluence, osg::Texture3D* flow)
{
    const bool on = fluence && flow;
    osg::StateSet* state = getOrCreateStateSet();
    if (on != _diffuseLight)
        state->setAttributeAndModes(reflectionProgram(*_shaders, "nebula_reflection",
                                                      int(_starCount), _tauSpacing, _timeBlend, on)
                                        .get());
    _diffuseLight = on;
    if (on) {
        state->setTextureAttributeAndModes(kUnitDiffuseFluence, fluence);
        state->setTextureAttributeAndModes(kUnitDiffuseFlow, flow);
    } else {
        state->removeTextureAttribute(kUnitDiffuseFluence, osg::StateAttribute::TEXTURE);
        state->removeTextureAttribute(kUnitDiffuseFlow, osg::StateAttribute::TEXTURE);
    }
}

}  // namespace nebula
