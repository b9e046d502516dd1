#include "render/MultipleScatteringPasses.h"

#include <cmath>
#include <stdexcept>

#include <osg/BlendFunc>
#include <osg/MatrixTransform>

#include "physics/extinction.h"
#include "render/ReflectionMedium.h"
#include "render/ReflectionNebulaDrawable.h"
#include "render/ShaderLibrary.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"

namespace nebula {

namespace {

// Ray casts level k with the cells of level k and of level k - 1 and writes the difference.
class DifferenceDrawable : public NebulaDrawable {
public:
    DifferenceDrawable(const VolumeLevel& level, const std::vector<StarTransmittanceField>& transmittance,
                       int finerResolution, VolumeTextureFormat format, const ShaderLibrary& shaders,
                       TauSpacing tauSpacing)
        : NebulaDrawable(makeReflectionVolumeTexture(level, transmittance, format), 1.0,
                         reflectionProgram(shaders, "nebula_ms_difference",
                                           int(transmittance.size()), tauSpacing)),
          _resolution(level.resolution())
    {
        osg::StateSet* state = getOrCreateStateSet();
        // One output, written once per pixel: no blending (the base blends dual-source).
        state->setMode(GL_BLEND, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE);
        bindStarDepths(*state, transmittance, format);
        state->getOrCreateUniform("u_cell", osg::Uniform::FLOAT)->set(float(1.0 / finerResolution));
        state->getOrCreateUniform("u_coarseCell", osg::Uniform::FLOAT)
            ->set(float(1.0 / _resolution));
    }

    // New light for the same level and stars.
    void setIllumination(const VolumeLevel& level, const std::vector<StarTransmittanceField>& transmittance,
                         VolumeTextureFormat format)
    {
        setVolumeTexture(makeReflectionVolumeTexture(level, transmittance, format));
        bindStarDepths(*getOrCreateStateSet(), transmittance, format);
    }

    void setMedium(const ReflectionEmissionOptics& optics, const ScatteringTable& axes,
                   osg::Texture2D* bandTable, double sizePc,
                   const std::vector<IlluminatingStar>& stars)
    {
        osg::StateSet* state = getOrCreateStateSet();
        applyReflectionUniforms(*state, optics, axes, sizePc, stars);
        state->setTextureAttributeAndModes(kUnitBandTable, bandTable);
        state->getOrCreateUniform("u_rMinPc", osg::Uniform::FLOAT)
            ->set(float(0.5 / _resolution * sizePc));
    }

private:
    int _resolution;
};

osg::ref_ptr<osg::Texture2D> makeDifferenceTarget(int width, int height)
{
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
    texture->setTextureSize(width, height);
    texture->setInternalFormat(GL_RGBA32F_ARB);
    texture->setSourceFormat(GL_RGBA);
    texture->setSourceType(GL_FLOAT);
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    texture->setResizeNonPowerOfTwoHint(false);
    return texture;
}

osg::ref_ptr<osg::Camera> makePassCamera(osg::Texture2D* target)
{
    osg::ref_ptr<osg::Camera> camera = new osg::Camera;
    // Relative to the main camera with identity matrices: exactly its view and projection.
    camera->setReferenceFrame(osg::Transform::RELATIVE_RF);
    camera->setViewMatrix(osg::Matrixd::identity());
    camera->setProjectionMatrix(osg::Matrixd::identity());
    camera->setRenderOrder(osg::Camera::PRE_RENDER);
    camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    camera->setViewport(0, 0, target->getTextureWidth(), target->getTextureHeight());
    camera->attach(osg::Camera::COLOR_BUFFER, target);
    camera->setClearColor(osg::Vec4(0.0f, 0.0f, 0.0f, 0.0f));
    camera->setClearMask(GL_COLOR_BUFFER_BIT);
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    return camera;
}

}  // namespace

std::vector<std::vector<StarTransmittanceField>> sweepLevels(
    const std::vector<VolumeLevel>& levels, const ReflectionEmissionOptics& optics,
    const std::vector<IlluminatingStar>& stars, int threads)
{
    std::vector<std::vector<StarTransmittanceField>> perLevel;
    for (const VolumeLevel& level : levels) perLevel.push_back(sweepStars(level, stars, optics, threads));
    return perLevel;
}

std::vector<std::vector<StarTransmittanceField>> MultipleScatteringLevels::sweep(
    const ReflectionEmissionOptics& optics, const std::vector<IlluminatingStar>& stars) const
{
    return sweepLevels(_levels, optics, stars);
}

void MultipleScatteringLevels::setIllumination(
    const std::vector<std::vector<StarTransmittanceField>>& perLevel, VolumeTextureFormat format)
{
    if (perLevel.size() != _levels.size())
        throw std::invalid_argument("MultipleScatteringLevels: one sweep per level expected");
    for (size_t k = 0; k < _levels.size(); ++k)
        static_cast<DifferenceDrawable&>(*_passes[k]).setIllumination(_levels[k], perLevel[k], format);
}

void MultipleScatteringLevels::setLevels(
    std::vector<VolumeLevel> levels, const std::vector<std::vector<StarTransmittanceField>>& perLevel,
    VolumeTextureFormat format)
{
    if (levels.size() != _levels.size())
        throw std::invalid_argument("MultipleScatteringLevels: the same levels expected");
    for (size_t k = 0; k < levels.size(); ++k)
        if (levels[k].resolution() != _levels[k].resolution())
            throw std::invalid_argument("MultipleScatteringLevels: the same resolutions expected");
    _levels = std::move(levels);
    setIllumination(perLevel, format);
}

std::vector<VolumeLevel> passLevels(const std::vector<VolumeLevel>& pyramid, int levels)
{
    if (pyramid.empty()) throw std::invalid_argument("passLevels: no levels");
    std::vector<VolumeLevel> all(pyramid.begin(), pyramid.begin() + std::min<size_t>(pyramid.size(), levels + 1));
    while (int(all.size()) <= levels) {
        const VolumeLevel& finer = all.back();
        VolumeLevel coarser;
        coarser.density = downsample2x(finer.density);
        coarser.emission = downsample2x(finer.emission);
        if (!finer.oiii.empty()) coarser.oiii = downsample2x(finer.oiii);
        all.push_back(std::move(coarser));
    }
    return std::vector<VolumeLevel>(all.begin() + 1, all.end());
}

void MultipleScatteringLevels::setMedium(const ReflectionEmissionOptics& optics,
                                         const ScatteringTable& axes,
                                         const BandScatteringTable& bandTable, double sizePc,
                                         const std::vector<IlluminatingStar>& stars)
{
    osg::ref_ptr<osg::Texture2D> table = makeBandTableTexture(bandTable);
    for (const osg::ref_ptr<NebulaDrawable>& pass : _passes)
        static_cast<DifferenceDrawable&>(*pass).setMedium(optics, axes, table.get(), sizePc, stars);
}

int multipleScatteringLevels(int finestResolution)
{
    int levels = 0;
    for (int n = finestResolution; n > kCoarsestMultipleScatteringResolution &&
                                   levels < kMaxMultipleScatteringLevels;
         n /= 2)
        ++levels;
    return levels;
}

int attachMultipleScattering(BuiltScene& built, const Scene& scene, int renderWidth,
                             int renderHeight, VolumeTextureFormat format,
                             const ShaderLibrary& shaders)
{
    int passes = 0;
    for (size_t i = 0; i < built.nebulae.size() && i < scene.nebulae.size(); ++i) {
        const NebulaSettings& settings = scene.nebulae[i];
        NebulaNode& node = built.nebulae[i];
        auto* main = dynamic_cast<ReflectionNebulaDrawable*>(node.drawable.get());
        if (!main || !settings.dust.multipleScattering) continue;
        // The finest level's, whatever the drawable shows now ([lod] may defer it: FullResolutionResidency).
        const int finest = node.volume->finest().resolution();
        const int levels = multipleScatteringLevels(finest);
        if (levels <= 0) continue;
        auto kept = std::make_shared<MultipleScatteringLevels>();
        kept->_levels = passLevels(node.volume->levels, levels);

        const ReflectionEmissionOptics optics = reflectionOptics(settings);
        const std::vector<IlluminatingStar> stars = illuminatingStars(settings);
        const ScatteringTable& axes = *node.tables[0];
        osg::ref_ptr<osg::Texture2D> bandTable =
            makeBandTableTexture(bandTableOf(node.tables, optics.R_V));

        // Star transmittance at every coarse level used.
        const std::vector<std::vector<StarTransmittanceField>> transmittance = kept->sweep(optics, stars);

        std::vector<osg::ref_ptr<osg::Texture2D>> images;
        for (int k = 1; k <= levels; ++k) {
            const int scale = 1 << k;
            osg::ref_ptr<osg::Texture2D> target =
                makeDifferenceTarget(std::max(1, (renderWidth + scale - 1) / scale),
                                     std::max(1, (renderHeight + scale - 1) / scale));
            const int finerResolution = k == 1 ? finest : kept->level(k - 1).resolution();
            osg::ref_ptr<DifferenceDrawable> difference = new DifferenceDrawable(
                kept->level(k), transmittance[k - 1], finerResolution,
                format, shaders, axes.params.tauSpacing);
            difference->setName(settings.name + " multiple scattering " + std::to_string(k));
            difference->setMedium(optics, axes, bandTable.get(), settings.sizePc, stars);
            RayCastQuality quality;
            quality.steps = std::max(1, scene.render.steps >> k);
            quality.jitter = scene.render.jitter;
            quality.jitterSeed = scene.render.jitterSeed;
            difference->setQuality(quality);

            osg::ref_ptr<osg::MatrixTransform> transform =
                new osg::MatrixTransform(node.transform->getMatrix());
            transform->addChild(difference.get());
            osg::ref_ptr<osg::Camera> camera = makePassCamera(target.get());
            camera->addChild(transform.get());
            built.root->insertChild(0, camera.get());
            images.push_back(target);
            kept->_passes.push_back(difference);
            ++passes;
        }
        main->setMultipleScatteringImages(images, renderWidth, renderHeight);
        node.multipleScattering = kept;
    }
    return passes;
}

}  // namespace nebula
