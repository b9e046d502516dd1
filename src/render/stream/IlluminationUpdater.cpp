#include "render/stream/IlluminationUpdater.h"

#include <stdexcept>

#include "render/lod/FullResolutionResidency.h"
#include "render/lod/ImpostorManager.h"
#include "render/sky/StarField.h"
#include "render/stream/TimeStepPrefetcher.h"
#include "render/volume/LevelTexels.h"
#include "render/volume/MultipleScattering.h"
#include "render/volume/ReflectionMedium.h"

namespace nebula {

namespace {

bool sameDust(const ReflectionEmissionOptics& a, const ReflectionEmissionOptics& b)
{
    return a.densityScale == b.densityScale && a.albedo == b.albedo && a.g == b.g && a.R_V == b.R_V;
}

bool samePositions(const std::vector<IlluminatingStar>& a, const std::vector<IlluminatingStar>& b)
{
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].positionTex != b[i].positionTex) return false;
    return true;
}

// `base` with what needs no sweep taken from `from`: luminosities, colours, emission, band
// exposure and the view opacity. The dust and the stars' positions stay base's.
void takeUniformsOf(ReflectionEmissionOptics& base, std::vector<IlluminatingStar>& baseStars,
                    const ReflectionEmissionOptics& from,
                    const std::vector<IlluminatingStar>& fromStars)
{
    base.haColor = from.haColor;
    base.haStrength = from.haStrength;
    base.o3Color = from.o3Color;
    base.o3Strength = from.o3Strength;
    base.bandExposure = from.bandExposure;
    base.viewOpacity = from.viewOpacity;
    for (size_t i = 0; i < baseStars.size() && i < fromStars.size(); ++i)
        baseStars[i].luminosityRgb = fromStars[i].luminosityRgb;
}

}  // namespace

void IlluminationUpdater::applyUniforms(const Request& request)
{
    applyReflectionUniforms(*_drawable->getOrCreateStateSet(), request.optics, *_node.tables[0],
                            _sizePc, request.stars);
    // The solve is per star at unit luminosity: its fields recombined, no new solve.
    if (_node.multipleScattering) _node.multipleScattering->setLuminosities(request.stars);
    if (_deferred) {
        if (ReflectionNebulaDrawable* impostor = impostorDrawable())
            applyReflectionUniforms(*impostor->getOrCreateStateSet(), request.optics,
                                    *_node.tables[0], _sizePc, request.stars);
        _deferred->impostors->invalidate(_deferred->sceneIndex);
    }
}

IlluminationUpdater::IlluminationUpdater(NebulaNode& node, const ReflectionEmissionOptics& optics,
                                         const std::vector<IlluminatingStar>& stars, double sizePc,
                                         VolumeTextureFormat format, ScatteringTableSource tables)
    : _node(node),
      _drawable(dynamic_cast<ReflectionNebulaDrawable*>(node.drawable.get())),
      _sizePc(sizePc),
      _format(format),
      _tables(std::move(tables)),
      _current{optics, stars}
{
    if (!_drawable) throw std::invalid_argument("IlluminationUpdater: not a reflection nebula");
    // An evolving nebula's light comes with each streamed step (ScenePlayback), not from here.
    if (node.evolves())
        throw std::logic_error("IlluminationUpdater: not for a time-evolving nebula");
}

void IlluminationUpdater::setDeferredLight(DeferredLight links)
{
    if (!_node.defersFullResolution())
        throw std::logic_error("IlluminationUpdater: the nebula's full resolution is not deferred");
    _deferred = std::move(links);
}

IlluminationUpdater::~IlluminationUpdater()
{
    if (_running.valid()) _running.wait();
}

bool IlluminationUpdater::request(const ReflectionEmissionOptics& optics,
                                  const std::vector<IlluminatingStar>& stars)
{
    // Its drawable shows the impostor level or the finest by turns (FullResolutionResidency):
    // without the links a new sweep would miss what is drawn.
    if (_node.defersFullResolution() && !_deferred)
        throw std::logic_error("IlluminationUpdater: a deferred nebula needs setDeferredLight");
    if (stars.size() != _drawable->starCount())
        throw std::invalid_argument("IlluminationUpdater: the number of stars is fixed");
    const Request next{optics, stars};
    Request& reference = _running.valid() ? (_queued ? *_queued : _runningRequest) : _current;
    if (sameDust(optics, reference.optics) && samePositions(stars, reference.stars)) {
        // Luminosity, colours, emission, exposure: uniforms only (the band table depends on the
        // dust alone, which is unchanged), at once, also while a sweep runs: what is drawn keeps
        // its dust and positions and takes the new uniforms, and so does the request the sweep
        // works for (its result depends on neither: optical depths and unit-luminosity fields),
        // so what it swaps in later carries them too.
        takeUniformsOf(_current.optics, _current.stars, optics, stars);
        applyUniforms(_current);
        if (_running.valid()) takeUniformsOf(reference.optics, reference.stars, optics, stars);
        return false;
    }
    if (_running.valid())
        _queued = next;
    else
        start(next);
    return true;
}

bool IlluminationUpdater::setMultipleScattering(bool on)
{
    if (on == bool(_node.multipleScattering)) return false;
    ReflectionNebulaDrawable* impostor = _deferred ? impostorDrawable() : nullptr;
    if (!on) {
        _node.multipleScattering->setFields({}, _current.stars);  // no fields: no diffuse light
        _node.multipleScattering.reset();
        if (_deferred) _deferred->impostors->invalidate(_deferred->sceneIndex);
        return false;
    }
    // No fields yet (single scattering, as now) until the solve lands; the drawables made later
    // (impostors, residency) take it from the node (setMediumOf).
    _node.multipleScattering = std::make_shared<MultipleScattering>(
        diffuseLightSourceLevel(*_node.volume), DiffuseLightFields{}, _current.stars);
    _node.multipleScattering->attach(*_drawable);
    if (impostor) _node.multipleScattering->attach(*impostor);
    // The solve comes with a sweep of the light as it is or will be: a sweep under way started
    // without it, so the light it works for is queued again (unless a newer request is).
    if (_running.valid()) {
        if (!_queued) _queued = _runningRequest;
    } else {
        start(_current);
    }
    return true;
}

void IlluminationUpdater::start(const Request& request)
{
    _runningRequest = request;
    auto volume = _node.volume;  // kept alive by the task, as the passes' levels
    std::shared_ptr<const VolumeLevel> diffuseSource;
    if (_node.multipleScattering)
        diffuseSource = std::make_shared<const VolumeLevel>(_node.multipleScattering->source());
    const double sizePc = _sizePc;
    auto tables = _tables;
    const bool deferred = _deferred.has_value();
    const int coarseResolution = _node.coarseResolution;
    const VolumeTextureFormat format = _format;
    _running = std::async(std::launch::async, [=]() {
        // At nice 19 on all cores but the frames' (as the prefetchers): a sweep at normal priority
        // on every core made the frames it overlapped 1.4-1.8x slower on 2 cores (measured there).
        runAtBackgroundPriority();
        const int threads = backgroundSweepThreads();
        Result result;
        if (deferred) {
            result.coarse = levelTexels(volume->levelAtMost(coarseResolution), request.optics,
                                        request.stars, format, threads);
            result.finest =
                levelTexels(volume->finest(), request.optics, request.stars, format, threads);
        } else {
            result.transmittance =
                sweepStars(volume->finest(), request.stars, request.optics, threads);
        }
        if (diffuseSource)
            result.multipleScattering = solveNebulaDiffuseLight(*diffuseSource, request.optics,
                                                                request.stars, sizePc, threads);
        result.tables = fetchBandTables(request.optics, tables, "");
        result.bandTable = bandTableOf(result.tables, request.optics);
        return result;
    });
}

ReflectionNebulaDrawable* IlluminationUpdater::impostorDrawable() const
{
    auto* transform =
        dynamic_cast<osg::Group*>(_deferred->impostors->nebula(_deferred->sceneIndex).coarse.get());
    return transform && transform->getNumChildren() > 0
               ? dynamic_cast<ReflectionNebulaDrawable*>(transform->getChild(0))
               : nullptr;
}

void IlluminationUpdater::applyDeferred(const Request& request, const Result& result)
{
    const DeferredLight& links = *_deferred;
    const int n = _node.coarseResolution;
    _node.coarse = texturesOf(result.coarse, n, 4, _format);
    if (links.residency && links.residency->holds(links.sceneIndex)) {
        auto volume = _node.volume;
        const VolumeTextureFormat format = _format;
        links.residency->replaceLight(
            links.sceneIndex, _node.coarse,
            [volume, request, format](int threads) {
                return levelTexels(volume->finest(), request.optics, request.stars, format,
                                   threads);
            },
            result.finest);
    } else {  // the impostor level is the finest: the drawable shows it, as the stars' pass
        _drawable->setResidentTextures(_node.coarse, n);
        for (StarField* field : links.starFields)
            field->setNebulaVolume(links.sceneIndex, _node.coarse.volume);
    }
    if (ReflectionNebulaDrawable* impostor = impostorDrawable()) {
        impostor->setResidentTextures(_node.coarse, n);
        impostor->setMedium(request.optics, *_node.tables[0], result.bandTable, _sizePc,
                            request.stars);
    }
    links.impostors->invalidate(links.sceneIndex);
}

void IlluminationUpdater::apply(const Request& request, Result result)
{
    _node.tables = result.tables;
    if (_deferred) {
        applyDeferred(request, result);
    } else {
        _node.transmittance = std::move(result.transmittance);
        _drawable->setIllumination(_node.volume->finest(), _node.transmittance, _format);
    }
    _drawable->setMedium(request.optics, *_node.tables[0], result.bandTable, _sizePc,
                         request.stars);
    if (_node.multipleScattering)
        _node.multipleScattering->setFields(std::move(result.multipleScattering), request.stars);
    _current = request;
}

bool IlluminationUpdater::poll()
{
    if (!_running.valid() ||
        _running.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return false;
    apply(_runningRequest, _running.get());
    if (_queued) {
        const Request next = *_queued;
        _queued.reset();
        start(next);
    }
    return true;
}

void IlluminationUpdater::finish()
{
    while (_running.valid()) {
        _running.wait();
        poll();
    }
}

}  // namespace nebula
