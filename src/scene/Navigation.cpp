#include "scene/Navigation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

#include "data/StarCatalog.h"
#include "scene/ScenePaths.h"
#include "scene/SceneStarCatalog.h"
#include "scene/ZoomPanPath.h"

namespace nebula {

namespace {

std::string lower(std::string text)
{
    for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

bool startsWith(const std::string& text, const std::string& prefix)
{
    return text.size() >= prefix.size() && text.compare(0, prefix.size(), prefix) == 0;
}

// The nebula's rotation (x, then y, then z, about world axes), as the scene graph applies it.
glm::dmat3 nebulaRotation(const glm::dvec3& degrees)
{
    glm::dmat4 r(1.0);
    r = glm::rotate(r, glm::radians(degrees.z), glm::dvec3(0, 0, 1));
    r = glm::rotate(r, glm::radians(degrees.y), glm::dvec3(0, 1, 0));
    r = glm::rotate(r, glm::radians(degrees.x), glm::dvec3(1, 0, 0));
    return glm::dmat3(r);
}

glm::dvec3 rotateAbout(const glm::dvec3& v, const glm::dvec3& axis, double degrees)
{
    if (degrees == 0.0) return v;
    return glm::dvec3(glm::rotate(glm::dmat4(1.0), glm::radians(degrees), axis) *
                      glm::dvec4(v, 0.0));
}

}  // namespace

std::vector<NavigationTarget> navigationTargets(const Scene& scene)
{
    std::vector<NavigationTarget> targets;
    for (const NebulaSettings& nebula : scene.nebulae) {
        NavigationTarget t;
        t.name = !nebula.name.empty() ? nebula.name : nebula.catalog;
        t.catalog = nebula.catalog;
        t.centre = nebula.position;
        t.radiusPc = 0.5 * std::sqrt(3.0) * nebula.sizePc;  // the cube's bounding sphere
        targets.push_back(t);
    }
    for (const NebulaSettings& nebula : scene.nebulae) {
        const glm::dmat3 rotation = nebulaRotation(nebula.rotationDegrees);
        for (const NebulaStarSettings& star : nebula.stars) {
            NavigationTarget t;
            t.name = star.name;
            t.centre = nebula.position + rotation * star.offsetPc;
            t.nebula = false;
            targets.push_back(t);
        }
    }
    for (const StarSettings& star : scene.starList) {
        NavigationTarget t;
        t.name = star.name;
        t.centre = star.position;
        t.nebula = false;
        targets.push_back(t);
    }
    // The [stars] catalogue's stars as drawn (to mag_limit) that have a distance; one that cannot
    // be read is the renderer's error to report, not ours.
    // Moved ones (Scene::catalogStars: nebula members, stars that light nebulae) where drawn.
    if (const std::string path = sceneStarCatalogPath(scene); !path.empty()) {
        const std::shared_ptr<const StarCatalogLoad> load = sharedStarCatalog(path);
        const std::vector<Star>& stars = load->catalog.stars();
        for (size_t i = 0; load->ok && i < stars.size(); ++i) {
            const Star& star = stars[i];
            const DrawnCatalogStar d = drawnCatalogStar(scene, star, i);
            if (!d.drawn || (!d.placed && star.atInfinity)) continue;
            NavigationTarget t;
            t.name = !star.name.empty() ? star.name : star.designation;
            t.centre = d.positionPc;
            t.nebula = false;
            targets.push_back(t);
        }
    }
    NavigationTarget sun;
    sun.name = "Sun";
    sun.nebula = false;
    targets.push_back(sun);
    return targets;
}

double nearestSurfaceDistance(const glm::dvec3& eye, const std::vector<NavigationTarget>& targets,
                              double ignoreStarsWithinPc)
{
    double nearest = Navigator::kMaxDistancePc;
    for (const NavigationTarget& t : targets) {
        const double toCentre = glm::length(eye - t.centre);
        if (t.radiusPc == 0.0 && toCentre < ignoreStarsWithinPc) continue;
        // Inside a nebula's sphere (or nearly): a tenth of its radius, so that crossing it takes
        // seconds and the speed does not drop to zero at its surface.
        const double d =
            t.radiusPc > 0.0 ? std::max(toCentre - t.radiusPc, 0.1 * t.radiusPc) : toCentre;
        nearest = std::min(nearest, d);
    }
    return std::clamp(nearest, Navigator::kMinDistancePc, Navigator::kMaxDistancePc);
}

double flySpeed(double surfaceDistancePc)
{
    return std::clamp(surfaceDistancePc, Navigator::kMinDistancePc, Navigator::kMaxDistancePc) /
           Navigator::kSecondsToSurface;
}

double goToDistance(double radiusPc, double fovDegrees)
{
    // The sphere's angular radius is 0.3 of the half-height: r / d = 0.3 tan(fov / 2) nearly.
    const double r = std::max(radiusPc, 1e3 * Navigator::kMinDistancePc);
    return r / (0.6 * std::tan(glm::radians(0.5 * fovDegrees)));
}

double goToSeconds(double zoomPanLength) { return std::clamp(0.8 * zoomPanLength, 1.0, 8.0); }

int findTarget(const std::vector<NavigationTarget>& targets, const std::string& text)
{
    const std::string key = lower(text);
    if (key.empty()) return -1;
    for (size_t i = 0; i < targets.size(); ++i)
        if (lower(targets[i].name) == key ||
            (!targets[i].catalog.empty() && lower(targets[i].catalog) == key))
            return int(i);
    for (size_t i = 0; i < targets.size(); ++i)
        if (startsWith(lower(targets[i].name), key) ||
            (!targets[i].catalog.empty() && startsWith(lower(targets[i].catalog), key)))
            return int(i);
    return -1;
}

std::string completeTargetName(const std::vector<NavigationTarget>& targets,
                               const std::string& text)
{
    const std::string key = lower(text);
    std::optional<std::string> common;
    for (const NavigationTarget& t : targets)
        for (const std::string& name : {t.name, t.catalog}) {
            if (name.empty() || !startsWith(lower(name), key)) continue;
            if (!common) {
                common = name;
                continue;
            }
            size_t n = 0;
            while (n < common->size() && n < name.size() &&
                   std::tolower(static_cast<unsigned char>((*common)[n])) ==
                       std::tolower(static_cast<unsigned char>(name[n])))
                ++n;
            common->resize(n);
        }
    if (!common || common->size() < text.size()) return text;
    return *common;
}

int pickTarget(const std::vector<NavigationTarget>& targets, const CameraPose& pose,
               double fovDegrees, double aspect, double ndcX, double ndcY, double pickDegrees)
{
    const glm::dvec3 f = pose.forward(), u = pose.trueUp(), r = glm::normalize(glm::cross(f, u));
    const double t = std::tan(glm::radians(0.5 * fovDegrees));
    const glm::dvec3 ray = glm::normalize(f + ndcX * t * aspect * r + ndcY * t * u);
    int best = -1;
    double bestAlong = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < targets.size(); ++i) {
        const glm::dvec3 toCentre = targets[i].centre - pose.eye;
        const double along = glm::dot(toCentre, ray);
        const double distance = glm::length(toCentre);
        if (along <= 0.0 || distance <= targets[i].radiusPc) continue;
        const double across = glm::length(toCentre - along * ray);
        const bool hit = targets[i].radiusPc > 0.0
                             ? across <= targets[i].radiusPc
                             : std::atan2(across, along) <= glm::radians(pickDegrees);
        // A sphere is entered at along - sqrt(r^2 - across^2); a star is a point.
        const double enter =
            along -
            std::sqrt(std::max(0.0, targets[i].radiusPc * targets[i].radiusPc - across * across));
        if (hit && enter < bestAlong) {
            bestAlong = enter;
            best = int(i);
        }
    }
    return best;
}

std::optional<glm::dvec2> projectToView(const glm::dvec3& point, const CameraPose& pose,
                                        double fovDegrees, double aspect)
{
    const glm::dvec3 f = pose.forward(), u = pose.trueUp(), r = glm::normalize(glm::cross(f, u));
    const glm::dvec3 d = point - pose.eye;
    const double z = glm::dot(d, f);
    if (z <= 0.0) return std::nullopt;
    const double t = std::tan(glm::radians(0.5 * fovDegrees));
    return glm::dvec2(glm::dot(d, r) / (z * t * aspect), glm::dot(d, u) / (z * t));
}

Navigator::Navigator(const CameraPose& start, double fovDegrees,
                     std::vector<NavigationTarget> targets)
    : _eye(start.eye),
      _forward(start.forward()),
      _up(start.trueUp()),
      _fov(fovDegrees),
      _targets(std::move(targets))
{
}

Navigator::~Navigator() = default;

CameraPose Navigator::pose() const
{
    // As SceneCamera does for flights: the look-at point 1 pc ahead, only its direction matters.
    return CameraPose{_eye, _eye + _forward, _up};
}

void Navigator::place(const CameraSample& camera)
{
    _eye = camera.eye;
    _forward = camera.forward;
    _up = camera.up;
    _fov = camera.fovDegrees;
    orthonormalise();
    _flight.reset();
    _mode = NavigationMode::Fly;
}

CameraSample Navigator::sample(double timeSeconds) const
{
    CameraSample s;
    s.timeSeconds = timeSeconds;
    s.eye = _eye;
    s.forward = _forward;
    s.up = _up;
    s.fovDegrees = _fov;
    return s;
}

void Navigator::orthonormalise()
{
    _forward = glm::normalize(_forward);
    _up = glm::normalize(_up - glm::dot(_up, _forward) * _forward);
}

void Navigator::turn(double yawDegrees, double pitchDegrees, double rollDegrees)
{
    _forward = rotateAbout(_forward, _up, -yawDegrees);
    const glm::dvec3 right = glm::normalize(glm::cross(_forward, _up));
    _forward = rotateAbout(_forward, right, pitchDegrees);
    _up = rotateAbout(_up, right, pitchDegrees);
    _up = rotateAbout(_up, _forward, rollDegrees);
    orthonormalise();
}

void Navigator::update(double dt, const NavigationInput& input)
{
    dt = std::max(0.0, dt);
    switch (_mode) {
        case NavigationMode::Fly: {
            turn(input.yawDegrees, input.pitchDegrees, input.roll * kRollDegreesPerSecond * dt);
            const glm::dvec3 right = glm::normalize(glm::cross(_forward, _up));
            glm::dvec3 direction = input.forward * _forward + input.right * right + input.up * _up;
            const double len = glm::length(direction);
            if (len > 1.0) direction /= len;
            // At most a fraction dt / kSecondsToSurface of the distance per frame, however long the
            // frame: a slow frame never throws the camera through a surface.
            const double step = flySpeed(surfaceDistance()) * std::min(dt, 0.5 * kSecondsToSurface);
            _eye += step * direction;
            break;
        }
        case NavigationMode::Orbit: {
            const glm::dvec3 centre = _targets[size_t(_selected)].centre;
            glm::dvec3 offset = _eye - centre;
            double distance = glm::length(offset);
            // Turning the whole view rigidly about the centre keeps the camera looking where it
            // did.
            const glm::dvec3 right = glm::normalize(glm::cross(_forward, _up));
            const double yaw = -input.yawDegrees - input.right * 45.0 * dt;
            const double pitch = -input.pitchDegrees + input.up * 45.0 * dt;
            auto rigid = [&](const glm::dvec3& axis, double degrees) {
                offset = rotateAbout(offset, axis, degrees);
                _forward = rotateAbout(_forward, axis, degrees);
                _up = rotateAbout(_up, axis, degrees);
            };
            rigid(_up, yaw);
            rigid(right, pitch);
            distance *= std::exp(-input.forward * kOrbitZoomPerSecond * dt);
            distance = std::max(distance, kMinDistancePc);
            _eye = centre + distance * glm::normalize(offset);
            orthonormalise();
            break;
        }
        case NavigationMode::GoTo: {
            _flightTime = std::min(_flightTime + dt, _flightSeconds);
            const FlightPose p = _flight->at(_flightTime);
            _eye = p.eye;
            _forward = p.forward;
            _up = p.up;
            orthonormalise();
            if (_flightTime >= _flightSeconds) {
                _flight.reset();
                _mode = _orbitAfter ? NavigationMode::Orbit : NavigationMode::Fly;
            }
            break;
        }
    }
}

void Navigator::goTo(size_t index, bool orbitAfter)
{
    if (index >= _targets.size()) return;
    const NavigationTarget& target = _targets[index];
    // Where the view starts from: the point it looks at, as far ahead as the nearest surface
    // (what the eye "looks at" while flying has no other natural distance).
    const double w0 =
        std::max(surfaceDistance(), 1e-3 * glm::length(target.centre - _eye) + kMinDistancePc);
    const glm::dvec3 lookAt0 = _eye + w0 * _forward;
    const double w1 = goToDistance(target.radiusPc, _fov);
    glm::dvec3 approach = target.centre - _eye;
    approach = glm::length(approach) > 1e-3 * w1 ? glm::normalize(approach) : _forward;
    const glm::dvec3 eye1 = target.centre - w1 * approach;
    // The up of the end view: the current up made orthogonal to the approach.
    glm::dvec3 up1 = _up - glm::dot(_up, approach) * approach;
    if (glm::length(up1) < 1e-6) up1 = glm::cross(approach, glm::cross(_up, _forward));

    const ZoomPanPath zoomPan(glm::length(_eye - lookAt0), glm::length(eye1 - target.centre),
                              glm::length(target.centre - lookAt0));
    FlightSettings flight;
    FlightKey from;
    from.timeSeconds = 0.0;
    from.eye = _eye;
    from.lookAt = lookAt0;
    from.up = _up;
    from.fovDegrees = _fov;
    from.segment = FlightSegmentKind::FlyTo;
    from.ease = FlightEase::InOut;
    from.place = "go-to start";
    FlightKey to = from;
    to.timeSeconds = goToSeconds(zoomPan.length());
    to.eye = eye1;
    to.lookAt = target.centre;
    to.up = glm::normalize(up1);
    to.ease = FlightEase::None;
    to.place = "go-to " + target.name;
    flight.keys = {from, to};
    _flight = std::make_unique<FlightPath>(flight);
    _flightTime = 0.0;
    _flightSeconds = to.timeSeconds;
    _selected = int(index);
    _orbitAfter = orbitAfter;
    _mode = NavigationMode::GoTo;
}

int Navigator::nextNebula() const
{
    const int n = int(_targets.size());
    for (int k = 1; k <= n; ++k) {
        const int i = ((_selected < 0 ? -1 : _selected) + k) % n;
        if (_targets[size_t(i)].nebula) return i;
    }
    return -1;
}

void Navigator::orbit(size_t index)
{
    if (index >= _targets.size()) return;
    _selected = int(index);
    _flight.reset();
    _mode = NavigationMode::Orbit;
}

void Navigator::fly()
{
    _flight.reset();
    _mode = NavigationMode::Fly;
}

}  // namespace nebula
