#include "app/ViewerEdits.h"

#include "data/ScatteringTableCache.h"
#include "render/core/HistogramCache.h"
#include "render/sky/StarField.h"
#include "render/volume/NebulaDrawable.h"
#include "scene/NebulaOptics.h"

namespace nebula {

LiveSceneEdits::LiveSceneEdits(SceneRenderer& renderer)
    : _renderer(renderer),
      _original(renderer.scene()),
      _edited(renderer.scene()),
      _updaters(renderer.scene().nebulae.size()),
      _pendingSweep(renderer.scene().nebulae.size())
{
}

LiveSceneEdits::~LiveSceneEdits() = default;

std::string LiveSceneEdits::whyNotEditable(size_t i) const
{
    const NebulaSettings& n = _edited.nebulae.at(i);
    if (n.opticsModel != OpticsModel::ReflectionEmission)
        return "emission-absorption optics: edit [nebula.optics] in the scene file";
    if (_renderer.built().nebulae.at(i).evolves())
        return "time-evolving: each time step brings its own light";
    return "";
}

std::vector<NebulaStarSettings> LiveSceneEdits::editableStars(size_t i) const
{
    const NebulaSettings& n = _edited.nebulae.at(i);
    // The fit of a photograph chose its invented star; given explicitly it would be fitted again.
    if (n.stars.empty() && n.photograph.present) return {};
    return effectiveIlluminatingStars(n);
}

bool LiveSceneEdits::starMovable(size_t i, size_t j) const
{
    const std::vector<NebulaStarSettings> stars = editableStars(i);
    return j < stars.size() && stars[j].catalogStar.empty();
}

IlluminationUpdater& LiveSceneEdits::updaterOf(size_t i)
{
    if (!_updaters[i]) {
        // As the nebula was built: the original's optics and stars are what its textures hold.
        const NebulaSettings& built = _original.nebulae[i];
        NebulaNode& node = const_cast<NebulaNode&>(_renderer.built().nebulae[i]);
        _updaters[i] = std::make_unique<IlluminationUpdater>(
            node, reflectionOptics(built), illuminatingStars(built), built.sizePc,
            preferredVolumeTextureFormat(), processTableCache());
        if (node.defersFullResolution()) _updaters[i]->setDeferredLight(_renderer.deferredLight(i));
    }
    return *_updaters[i];
}

bool LiveSceneEdits::setNebula(size_t i, const NebulaSettings& settings)
{
    if (!whyNotEditable(i).empty()) return false;
    NebulaSettings& n = _edited.nebulae.at(i);
    const DustSettings dustBefore = n.dust;
    n.dust.densityScale = settings.dust.densityScale;
    n.dust.albedo = settings.dust.albedo;
    if (settings.dust.g != n.dust.g) n.dust.gPerBand.reset();  // one g for every band now
    n.dust.g = settings.dust.g;
    n.dust.R_V = settings.dust.R_V;
    n.emission = settings.emission;
    n.bandExposure = settings.bandExposure;
    // The default star edited: from now on a [[nebula.star]] of the edited scene.
    if (n.stars.empty()) {
        const std::vector<NebulaStarSettings> implicit = editableStars(i);
        for (size_t j = 0; j < implicit.size() && j < settings.stars.size(); ++j)
            if (settings.stars[j].luminosityLsun != implicit[j].luminosityLsun ||
                settings.stars[j].temperatureK != implicit[j].temperatureK ||
                settings.stars[j].offsetPc != implicit[j].offsetPc)
                n.stars = implicit;
    }
    for (size_t j = 0; j < n.stars.size() && j < settings.stars.size(); ++j) {
        n.stars[j].luminosityLsun = settings.stars[j].luminosityLsun;
        n.stars[j].temperatureK = settings.stars[j].temperatureK;
        if (starMovable(i, j)) n.stars[j].offsetPc = settings.stars[j].offsetPc;
    }
    // The stars behind it see the new dust at once.
    if (n.dust.densityScale != dustBefore.densityScale || n.dust.R_V != dustBefore.R_V) {
        const VolumeExtinction extinction = volumeExtinction(n);
        for (const osg::ref_ptr<StarField>& field : _renderer.built().starFields)
            field->setNebulaExtinction(i, extinction.densityScale, extinction.ratio);
    }
    // The visible stars' sprites follow.
    if (StarField* sprites = _renderer.built().sceneStarField.get())
        for (size_t j = 0; j < n.stars.size(); ++j)
            if (const std::optional<StarSprite> sprite = nebulaStarSprite(n, n.stars[j]))
                if (const int k = sceneStarSpriteIndex(_original, i, j); k >= 0)
                    sprites->setStar(size_t(k), *sprite);
    bool sweeping = false;
    if (settings.dust.multipleScattering != n.dust.multipleScattering) {
        n.dust.multipleScattering = settings.dust.multipleScattering;
        sweeping = updaterOf(i).setMultipleScattering(n.dust.multipleScattering);
    }
    sweeping |= updaterOf(i).request(reflectionOptics(n), illuminatingStars(n));
    if (sweeping)
        _pendingSweep[i] = Clock::now();
    else
        _pendingUniform.push_back(Clock::now());
    return sweeping;
}

void LiveSceneEdits::setExposure(double stops)
{
    _edited.render.exposure = stops;
    _renderer.setExposure(stops);
    _pendingUniform.push_back(Clock::now());
}

void LiveSceneEdits::setToneMap(ToneMap op)
{
    _edited.render.toneMap = op;
    _renderer.setToneMap(op);
    _pendingUniform.push_back(Clock::now());
}

void LiveSceneEdits::setOpacity(double k)
{
    _edited.render.opacity = k;
    _renderer.setOpacity(k);
    _pendingUniform.push_back(Clock::now());
}

void LiveSceneEdits::setBandExposure(const glm::dvec3& stops)
{
    _edited.render.bandExposure = stops;
    _renderer.setBandExposure(stops);
    _pendingUniform.push_back(Clock::now());
}

void LiveSceneEdits::setHistogram(HistogramNormalization mode, double lowPercentile,
                                  double highPercentile, bool overlay)
{
    RenderSettings& r = _edited.render;
    r.histogramNormalization = mode;
    r.histogramLowPercentile = lowPercentile;
    r.histogramHighPercentile = highPercentile;
    r.histogramOverlay = overlay;
    _renderer.setHistogram(mode, lowPercentile, highPercentile, overlay);
    _pendingUniform.push_back(Clock::now());
}

void LiveSceneEdits::setLod(const LodSettings& lod)
{
    _renderer.setLod(lod);
    _edited.lod = _renderer.scene().lod;  // what it took: enabled and the level stay
    _pendingUniform.push_back(Clock::now());
}

void LiveSceneEdits::measureHistogramAgain()
{
    _renderer.renderer().histogramCache().requestHistogramUpdate();
    _pendingUniform.push_back(Clock::now());
}

bool LiveSceneEdits::poll()
{
    bool swapped = false;
    for (size_t i = 0; i < _updaters.size(); ++i)
        if (_updaters[i] && _updaters[i]->poll()) {
            swapped = true;
            // Shown by the frame drawn next, unless a newer request is still being swept.
            if (_pendingSweep[i] && !_updaters[i]->busy()) {
                _swappedIn.push_back(*_pendingSweep[i]);
                _pendingSweep[i].reset();
            }
        }
    return swapped;
}

bool LiveSceneEdits::busy() const
{
    for (const auto& updater : _updaters)
        if (updater && updater->busy()) return true;
    return false;
}

void LiveSceneEdits::finish()
{
    for (const auto& updater : _updaters)
        if (updater) updater->finish();
    poll();
}

void LiveSceneEdits::frameDrawn()
{
    const Clock::time_point now = Clock::now();
    auto seconds = [&](Clock::time_point t) {
        return std::chrono::duration<double>(now - t).count();
    };
    for (const Clock::time_point t : _pendingUniform) _uniformLatencies.push_back(seconds(t));
    for (const Clock::time_point t : _swappedIn) _sweepLatencies.push_back(seconds(t));
    _pendingUniform.clear();
    _swappedIn.clear();
}

}  // namespace nebula
