#include "scene/ImpostorPolicy.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace nebula {

double projectedDiameterPx(double distance, double radius, double focalPx)
{
    if (!(distance > radius)) return std::numeric_limits<double>::infinity();
    // The silhouette cone has half-angle asin(r / d); its tangent is r / sqrt(d^2 - r^2).
    return 2.0 * focalPx * radius / std::sqrt(distance * distance - radius * radius);
}

double immersiveFocalPx(const ImmersiveProjection& projection, const glm::dvec3& eyeDir,
                        double widthPx, double heightPx)
{
    if (!(glm::length(eyeDir) > 0.0)) return 0.0;
    const glm::dvec2 scale = pixelsPerRadian(projection, eyeDir, int(widthPx), int(heightPx));
    return std::max(scale.x, scale.y);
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
        record.direction =
            record.distance > 0.0 ? offset / record.distance : glm::dvec3(0.0, 0.0, 1.0);
        record.version = views[i].version;
        record.frame = frame;
        record.eye = views[i].eye;
        record.up = views[i].up;
    }
    return decisions;
}

bool sphereInView(const LodCamera& camera, const LodSphere& sphere)
{
    const glm::dvec3 d = sphere.centre - camera.eye;
    const glm::dvec3 right = glm::cross(camera.forward, camera.up);
    const double z = glm::dot(d, camera.forward);
    const double x = glm::dot(d, right);
    const double y = glm::dot(d, camera.up);
    const double r = sphere.radius;
    if (z < -r) return false;  // behind the eye
    if (camera.orthoHeight > 0.0) {
        const double h = 0.5 * camera.orthoHeight, w = h * camera.aspect;
        return std::fabs(x) <= w + r && std::fabs(y) <= h + r;
    }
    const double tanY = std::tan(0.5 * camera.fovYDeg * (3.14159265358979323846 / 180.0));
    const double tanX = tanY * camera.aspect;
    // Signed distance to each side plane through the eye (positive inside): for the top plane
    // y = z tanY, the inward normal is (tanY forward - up) / sqrt(1 + tanY^2).
    const double ny = std::sqrt(1.0 + tanY * tanY), nx = std::sqrt(1.0 + tanX * tanX);
    return (z * tanY - std::fabs(y)) / ny >= -r && (z * tanX - std::fabs(x)) / nx >= -r;
}

std::vector<ImpostorView> viewsFrom(const LodCamera& camera, const std::vector<LodSphere>& nebulae)
{
    // What ImpostorManager reads from the projection: (1,1) is cot(fov_y / 2) perspective and
    // 2 / height orthographic, times half the viewport's height.
    const double focalPx =
        camera.orthoHeight > 0.0
            ? camera.viewportHeightPx / camera.orthoHeight
            : 0.5 * camera.viewportHeightPx /
                  std::tan(0.5 * camera.fovYDeg * (3.14159265358979323846 / 180.0));
    const bool immersive = camera.projection.kind != ProjectionKind::Planar;
    const glm::dvec3 right = glm::cross(camera.forward, camera.up);
    std::vector<ImpostorView> views(nebulae.size());
    for (size_t i = 0; i < nebulae.size(); ++i) {
        ImpostorView& v = views[i];
        v.eye = camera.eye;
        v.up = camera.up;
        v.centre = nebulae[i].centre;
        v.radius = nebulae[i].radius;
        v.focalPx = focalPx;
        v.visible = sphereInView(camera, nebulae[i]);
        if (immersive) {
            const glm::dvec3 d = v.centre - camera.eye;
            const glm::dvec3 eyeDir(glm::dot(d, right), glm::dot(d, camera.up),
                                    -glm::dot(d, camera.forward));
            v.focalPx = immersiveFocalPx(camera.projection, eyeDir, camera.viewportWidthPx,
                                         camera.viewportHeightPx);
            // As the main camera culls under these projections: nothing (every direction).
            v.visible = true;
        }
        v.version = 0;
    }
    return views;
}

const std::vector<LodDecision>& ImpostorReplay::decide(int64_t frame, const CameraOfFrame& cameraOf)
{
    if (frame < 0) frame = 0;
    if (frame < _last) {  // back in the flight: from the start again
        _states.clear();
        _last = -1;
    }
    while (_last < frame) {
        ++_last;
        _views = viewsFrom(cameraOf(_last), _nebulae);
        _decisions = _policy.decideFrame(_views, _states, _last);
        ++_framesDecided;
    }
    return _decisions;
}

}  // namespace nebula
