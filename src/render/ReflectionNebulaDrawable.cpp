#include "render/ReflectionNebulaDrawable.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <osg/Image>

#include "data/VolumeBounds.h"
#include "physics/extinction.h"
#include "render/ShaderLibrary.h"

namespace nebula {

const GridF& oiiiChannel(const VolumeLevel& level)
{
    return level.oiii.values().empty() ? level.emission : level.oiii;
}

osg::ref_ptr<osg::Texture3D> makeReflectionVolumeTexture(const VolumeLevel& level,
                                                         VolumeTextureFormat format)
{
    const int n = level.resolution();
    const auto& density = level.density.values();
    const auto& emission = level.emission.values();
    const auto& oiii = oiiiChannel(level).values();
    std::vector<float> rgb(density.size() * 3);
    for (size_t i = 0; i < density.size(); ++i) {
        rgb[3 * i] = density[i];
        rgb[3 * i + 1] = emission[i];
        rgb[3 * i + 2] = oiii[i];
    }
    return makeRgbTexture3D(n, n, n, rgb.data(), format);
}

osg::ref_ptr<osg::Texture2D> makeBandTableTexture(const BandScatteringTable& table)
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    // s = theta (columns), t = tau (rows): texel (j, i) is Q(tau_i, theta_j).
    image->allocateImage(table.thetaBins, table.tauBins, 1, GL_RGB, GL_FLOAT);
    image->setInternalTextureFormat(GL_RGB32F_ARB);
    image->setPacking(1);
    std::copy(table.values.begin(), table.values.end(), reinterpret_cast<float*>(image->data()));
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
    state.getOrCreateUniform("u_tauLog", osg::Uniform::BOOL)->set(logSpacing);
    setFloat("u_tauMin", p.tauMin);
    setFloat("u_tauSpan", logSpacing ? std::log(p.tauMax / p.tauMin) : p.tauMax - p.tauMin);
    setFloat("u_densityScale", optics.densityScale);
    setVec3("u_relativeExtinction", relativeExtinctionRgb(optics.R_V));
    setFloat("u_inverseAlbedo", 1.0 / std::max(optics.albedo, kMinAlbedo));
    setVec3("u_haEmission", optics.haStrength * optics.haColor);
    setVec3("u_o3Emission", optics.o3Strength * optics.o3Color);
    setFloat("u_sizePc", sizePc);
    setVec3("u_bandGain", glm::dvec3(std::exp2(optics.bandExposure.x),
                                     std::exp2(optics.bandExposure.y),
                                     std::exp2(optics.bandExposure.z)));
    state.getOrCreateUniform("u_starCount", osg::Uniform::INT)->set(int(stars.size()));
    osg::Uniform* positions = state.getOrCreateUniform("u_starTex", osg::Uniform::FLOAT_VEC3,
                                                       kMaxIlluminatingStars);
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
    VolumeTextureFormat format, const ShaderLibrary& shaders)
    : NebulaDrawable(makeReflectionVolumeTexture(level, format), occupiedRadius(level),
                     shaders.program("nebula_reflection", "nebula_raycast.vert.glsl",
                                     "nebula_reflection.frag.glsl")),
      _resolution(level.resolution())
{
    if (transmittance.size() > size_t(kMaxIlluminatingStars))
        throw std::invalid_argument("a nebula has at most 4 illuminating stars");
    osg::StateSet* state = getOrCreateStateSet();
    const char* names[] = {"u_transmittance0", "u_transmittance1", "u_transmittance2",
                           "u_transmittance3"};
    for (int s = 0; s < kMaxIlluminatingStars; ++s)
        state->addUniform(new osg::Uniform(names[s], int(kUnitTransmittance0 + s)));
    for (size_t s = 0; s < transmittance.size(); ++s) {
        const StarTransmittanceField& t = transmittance[s];
        _transmittance.push_back(makeRgbTexture3D(t.nx, t.ny, t.nz, t.values.data(), format));
        state->setTextureAttributeAndModes(kUnitTransmittance0 + int(s), _transmittance.back().get());
    }
    for (int k = 0; k < kMaxMultipleScatteringLevels; ++k)
        state->addUniform(new osg::Uniform(("u_multipleScattering" + std::to_string(k + 1)).c_str(),
                                           int(kUnitMultipleScattering + k)));
    state->getOrCreateUniform("u_multipleScatteringLevels", osg::Uniform::INT)->set(0);
    state->getOrCreateUniform("u_cell", osg::Uniform::FLOAT)->set(float(1.0 / _resolution));
}

void ReflectionNebulaDrawable::setMedium(const ReflectionEmissionOptics& optics,
                                         const ScatteringTable& axes,
                                         const BandScatteringTable& bandTable, double sizePc,
                                         const std::vector<IlluminatingStar>& stars)
{
    osg::StateSet* state = getOrCreateStateSet();
    applyReflectionUniforms(*state, optics, axes, sizePc, stars);
    state->setTextureAttributeAndModes(kUnitBandTable, makeBandTableTexture(bandTable).get());
    // Half the finest voxel, as illumination.h minimumStarDistance.
    state->getOrCreateUniform("u_rMinPc", osg::Uniform::FLOAT)
        ->set(float(0.5 / _resolution * sizePc));
}

void ReflectionNebulaDrawable::setMultipleScatteringImages(
    const std::vector<osg::ref_ptr<osg::Texture2D>>& images, int viewportWidth, int viewportHeight)
{
    if (images.size() > size_t(kMaxMultipleScatteringLevels))
        throw std::invalid_argument("too many multiple-scattering levels");
    osg::StateSet* state = getOrCreateStateSet();
    state->getOrCreateUniform("u_multipleScatteringLevels", osg::Uniform::INT)->set(int(images.size()));
    state->getOrCreateUniform("u_viewportSize", osg::Uniform::FLOAT_VEC2)
        ->set(osg::Vec2(float(viewportWidth), float(viewportHeight)));
    for (int k = 0; k < kMaxMultipleScatteringLevels; ++k) {
        if (k < int(images.size()))
            state->setTextureAttributeAndModes(kUnitMultipleScattering + k, images[k].get());
        else
            state->removeTextureAttribute(kUnitMultipleScattering + k, osg::StateAttribute::TEXTURE);
    }
}

}  // namespace nebula
