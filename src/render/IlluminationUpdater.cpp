#include "render/IlluminationUpdater.h"

#include <stdexcept>

#include "render/MultipleScatteringPasses.h"
#include "render/ReflectionMedium.h"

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

}  // namespace

IlluminationUpdater::IlluminationUpdater(NebulaNode& node, const ReflectionEmissionOptics& optics,
                                         const std::vector<IlluminatingStar>& stars,
                                         double sizePc, VolumeTextureFormat format,
                                         ScatteringTableSource tables)
    : _node(node),
      _drawable(dynamic_cast<ReflectionNebulaDrawable*>(node.drawable.get())),
      _sizePc(sizePc),
      _format(format),
      _tables(std::move(tables)),
      _current{optics, stars}
{
    if (!_drawable) throw std::invalid_argument("IlluminationUpdater: not a reflection nebula");
    // Its drawable shows the impostor level or the finest by turns (FullResolutionResidency),
    // which sweeps its own light: a new sweep here would not reach the level it draws.
    // An evolving nebula's light comes with each streamed step (ScenePlayback), not from here.
    if (node.evolves())
        throw std::logic_error("IlluminationUpdater: not for a time-evolving nebula");
    if (node.defersFullResolution())
        throw std::logic_error("IlluminationUpdater: not for a nebula whose full resolution [lod] defers");
}

IlluminationUpdater::~IlluminationUpdater()
{
    if (_running.valid()) _running.wait();
}

bool IlluminationUpdater::request(const ReflectionEmissionOptics& optics,
                                  const std::vector<IlluminatingStar>& stars)
{
    if (stars.size() != _drawable->starCount())
        throw std::invalid_argument("IlluminationUpdater: the number of stars is fixed");
    const Request next{optics, stars};
    const Request& reference = _running.valid() ? (_queued ? *_queued : _runningRequest) : _current;
    if (sameDust(optics, reference.optics) && samePositions(stars, reference.stars) &&
        !_running.valid()) {
        // Luminosity, colours, emission, exposure: uniforms only (the band table depends on the
        // dust alone, which is unchanged).
        _current = next;
        applyReflectionUniforms(*_drawable->getOrCreateStateSet(), optics, *_node.tables[0],
                                _sizePc, stars);
        if (_node.multipleScattering)
            _node.multipleScattering->setMedium(optics, *_node.tables[0],
                                                bandTableOf(_node.tables, optics.R_V), _sizePc, stars);
        return false;
    }
    if (_running.valid())
        _queued = next;
    else
        start(next);
    return true;
}

void IlluminationUpdater::start(const Request& request)
{
    _runningRequest = request;
    auto volume = _node.volume;  // kept alive by the task, as the passes' levels
    auto passes = _node.multipleScattering;
    auto tables = _tables;
    _running = std::async(std::launch::async, [volume, passes, tables, request]() {
        Result result;
        result.transmittance = sweepStars(volume->finest(), request.stars, request.optics);
        if (passes) result.multipleScattering = passes->sweep(request.optics, request.stars);
        result.tables = fetchBandTables(request.optics, tables, "");
        result.bandTable = bandTableOf(result.tables, request.optics.R_V);
        return result;
    });
}

void IlluminationUpdater::apply(const Request& request, Result result)
{
    _node.transmittance = std::move(result.transmittance);
    _node.tables = result.tables;
    _drawable->setIllumination(_node.volume->finest(), _node.transmittance, _format);
    _drawable->setMedium(request.optics, *_node.tables[0], result.bandTable, _sizePc,
                         request.stars);
    if (_node.multipleScattering) {
        _node.multipleScattering->setIllumination(result.multipleScattering, _format);
        _node.multipleScattering->setMedium(request.optics, *_node.tables[0], result.bandTable,
                                            _sizePc, request.stars);
    }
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
