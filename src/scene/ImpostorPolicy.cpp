#include "scene/ImpostorPolicy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace nebula {

double projectedDiameterPx(double distance, double radius, double focalPx)
{
    if (!(distance > radius)) return std::numeric_limits<double>::infinity();
    // The silhouette cone has half-angle asin(r / d); its tangent is r / sqrt(d^2 - r^2).
    return 2.0 * focalPx * radius / std::sqrt(distance * distance - radius * radius);
}

double fadeCurve(double sizePx, const LodSettings& lod, double shiftPx)
{
    const double low = lod.impostorBelowPx + shiftPx;
    if (sizePx <= low) return 1.0;
    if (!(lod.fadePx > 0.0) || sizePx >= low + lod.fadePx) return 0.0;
    return (low + lod.fadePx - sizePx) / lod.fadePx;
}

double nextImpostorWeight(double previous, double sizePx, const LodSettings& lod)
{
    const double lower = fadeCurve(sizePx, lod, 0.0);
    if (previous < 0.0) return lower;
    const double upper = fadeCurve(sizePx, lod, lod.hysteresisPx);
    return std::clamp(previous, lower, upper);
}

LodMode lodModeOf(double impostorWeight)
{
    if (impostorWeight <= 0.0) return LodMode::Full;
    if (impostorWeight >= 1.0) return LodMode::Impostor;
    return LodMode::CrossFade;
}

double angleBetweenDeg(const glm::dvec3& a, const glm::dvec3& b)
{
    // atan2 of |a x b| and a . b keeps its precision near 0, where acos(a . b) has none.
    const double radians = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    return radians * (180.0 / 3.14159265358979323846);
}

bool impostorIsStale(const ImpostorRecord& record, const ImpostorView& view, const LodSettings& lod)
{
    if (!record.made || record.version != view.version) return true;
    const glm::dvec3 offset = view.centre - view.eye;
    const double distance = glm::length(offset);
    if (!(distance > 0.0)) return true;
    if (angleBetweenDeg(record.direction, offset / distance) > lod.refreshAngleDeg) return true;
    return std::fabs(distance - record.distance) > lod.refreshDistanceFraction * record.distance;
}

std::vector<LodDecision> ImpostorPolicy::decideFrame(const std::vector<ImpostorView>& views,
                                                     std::vector<NebulaLodState>& states,
                                                     int64_t frame) const
{
    states.resize(views.size());
    std::vector<LodDecision> decisions(views.size());
    std::vector<size_t> stale;
    for (size_t i = 0; i < views.size(); ++i) {
        const ImpostorView& view = views[i];
        NebulaLodState& state = states[i];
        const double distance = glm::length(view.centre - view.eye);
        const double sizePx = projectedDiameterPx(distance, view.radius, view.focalPx);
        // Updated out of view too, so that a nebula coming back into view has a current weight.
        state.weight = nextImpostorWeight(state.weight, sizePx, _lod);
        decisions[i].impostorWeight = state.weight;
        decisions[i].mode = lodModeOf(state.weight);
        decisions[i].sizePx = sizePx;
        decisions[i].wantsFullResolution =
            (view.visible && decisions[i].mode != LodMode::Impostor) ||
            sizePx >= _lod.impostorBelowPx - _lod.preloadPx;
        if (decisions[i].mode == LodMode::Full || !view.visible) continue;
        if (!state.impostor.made)
            decisions[i].capture = true;
        else if (impostorIsStale(state.impostor, view, _lod))
            stale.push_back(i);
    }
    // Oldest first; the index breaks ties so the order never depends on the sort.
    std::sort(stale.begin(), stale.end(), [&](size_t a, size_t b) {
        const int64_t fa = states[a].impostor.frame, fb = states[b].impostor.frame;
        return fa != fb ? fa < fb : a < b;
    });
    const size_t budget = size_t(std::max(0, _lod.refreshesPerFrame));
    for (size_t k = 0; k < stale.size() && k < budget; ++k) decisions[stale[k]].capture = true;

    for (size_t i = 0; i < views.size(); ++i) {
        if (!decisions[i].capture) continue;
        const glm::dvec3 offset = views[i].centre - views[i].eye;
        ImpostorRecord& record = states[i].impostor;
        record.made = true;
        record.distance = glm::length(offset);
        record.direction = record.distance > 0.0 ? offset / record.distance : glm::dvec3(0.0, 0.0, 1.0);
        record.version = views[i].version;
        record.frame = frame;
    }
    return decisions;
}

}  // namespace nebula
