// [flight] and [[flight.key]] beyond their schema keys: every key's eye, look-at point and orbit
// centre resolved into pc (given, on the sky, or near a named nebula or star), what a key leaves
// out taken from the key before, the segment kinds, the per-frame camera file, the frame count,
// and the checks a flight needs as a whole (time order, zero-length segments, an eye inside a
// star, frames past the end). Runs after the nebulae and the camera are placed.

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <memory>

#include "data/StarCatalog.h"
#include "scene/CameraPathFile.h"
#include "scene/FlightPath.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"
#include "scene/ScenePaths.h"
#include "scene/SceneStarCatalog.h"
#include "scene/SceneText.h"
#include "scene/SceneValidator.h"

namespace nebula {

namespace {

// A nebula or star a key names: where its centre is and how large it is (0 for a star).
struct NamedObject {
    std::string what;  // "nebula 'M42'", "star 'Rigel'": for messages
    glm::dvec3 centre{0.0};
    double radius = 0.0;
    bool isStar = false;
};

// Every star the scene draws or lights with: [[star]]s and each nebula's illuminating stars
// (its [[nebula.star]]s, or the central star a nebula without them gets), in world pc.
std::vector<std::pair<std::string, glm::dvec3>> sceneStars(const Scene& scene)
{
    std::vector<std::pair<std::string, glm::dvec3>> stars;
    for (const StarSettings& star : scene.starList) stars.emplace_back(star.name, star.position);
    for (const NebulaSettings& nebula : scene.nebulae)
        for (const NebulaStarSettings& star : effectiveIlluminatingStars(nebula))
            stars.emplace_back(star.name,
                               glm::dvec3(worldFromTexture(nebula) *
                                          glm::dvec4(starPositionTex(nebula, star), 1.0)));
    return stars;
}

// Resolves the names [[flight.key]]s use: the scene's nebulae (name or catalogue id), its stars
// ([[star]], [[nebula.star]]), the [stars] catalogue, then the nebula catalogue.
class FlightNames {
public:
    FlightNames(SceneValidator& validator, const toml::table& root)
        : _validator(validator), _root(root)
    {
    }

    // Null, with the problem reported at table[key], when nothing has this name.
    std::unique_ptr<NamedObject> find(const toml::table& table, const std::string& key,
                                      const std::string& name, const std::string& keyPath)
    {
        const Scene& scene = _validator.scene();
        const std::string wanted = identifierKey(name);
        std::vector<std::string> candidates;
        for (const NebulaSettings& nebula : scene.nebulae) {
            candidates.push_back(nebula.name);
            if (identifierKey(nebula.name) == wanted ||
                (!nebula.catalog.empty() && identifierKey(nebula.catalog) == wanted))
                return std::make_unique<NamedObject>(NamedObject{
                    "nebula '" + nebula.name + "'", nebula.position, 0.5 * nebula.sizePc, false});
        }
        for (const auto& [starName, position] : sceneStars(scene)) {
            candidates.push_back(starName);
            if (!starName.empty() && identifierKey(starName) == wanted)
                return std::make_unique<NamedObject>(
                    NamedObject{"star '" + starName + "'", position, 0.0, true});
        }
        if (const Star* star = catalogueStar(name))
            if (!star->atInfinity)
                return std::make_unique<NamedObject>(
                    NamedObject{"star '" + star->name + "'", star->positionPc, 0.0, true});
        // A near miss of a name in the scene is more likely meant than a catalogue entry.
        const std::string guess = closestName(name, candidates);
        if (!guess.empty() && identifierKey(guess) != wanted) {
            _validator.report(placeOf(*table.get(key)), keyPath,
                              "expected a nebula or star of the scene or a catalogue id, got " +
                                  quoteForMessage(name) + "; did you mean \"" + guess + "\"?");
            return nullptr;
        }
        const CatalogNebula* found = _validator.findInCatalog(_root, table, key, name, keyPath);
        if (!found) return nullptr;
        return std::make_unique<NamedObject>(NamedObject{"nebula '" + found->name + "'",
                                                         found->positionPc(),
                                                         0.5 * found->majorSizePc(), false});
    }

private:
    const Star* catalogueStar(const std::string& name)
    {
        const Scene& scene = _validator.scene();
        if (scene.stars.catalog.empty()) return nullptr;
        if (!_starsTried) {
            _starsTried = true;
            // The shared one: the scene's other lookups read it too (and for a star octree, its
            // named stars).
            _stars = sharedStarCatalog(resolveScenePath(scene, scene.stars.catalog));
        }
        return _stars && _stars->ok ? _stars->catalog.findByName(name) : nullptr;
    }

    SceneValidator& _validator;
    const toml::table& _root;
    bool _starsTried = false;
    std::shared_ptr<const StarCatalogLoad> _stars;
};

FlightSegmentKind segmentKindOf(const std::string& name)
{
    if (name == "fly_to") return FlightSegmentKind::FlyTo;
    if (name == "orbit") return FlightSegmentKind::Orbit;
    return FlightSegmentKind::Spline;
}

FlightEase easeOf(const std::string& name)
{
    if (name == "in") return FlightEase::In;
    if (name == "out") return FlightEase::Out;
    if (name == "in_out") return FlightEase::InOut;
    return FlightEase::None;
}

std::string keyPathOf(size_t index, const std::string& key)
{
    return "flight.key[" + std::to_string(index) + "]" + (key.empty() ? "" : "." + key);
}

Place placeIn(const toml::table& table, const char* key)
{
    const toml::node* node = table.get(key);
    return node ? placeOf(*node) : placeOf(table);
}

// One key's eye, look-at point and the rest, from what it says and the key before it. False when
// something was wrong (and reported).
bool resolveKey(SceneValidator& v, FlightNames& names, const toml::table& table, size_t i)
{
    Scene& scene = v.scene();
    FlightKey& key = scene.flight.keys[i];
    const FlightKeyInput& input = scene.flightKeyInputs[i];
    const FlightKey* previous = i > 0 ? &scene.flight.keys[i - 1] : nullptr;
    const bool afterOrbit = previous && previous->segment == FlightSegmentKind::Orbit;
    bool ok = true;

    // The eye: one way of placing it at most.
    std::vector<const char*> ways;
    if (table.contains("position")) ways.push_back("position");
    if (table.contains("ra") || table.contains("dec")) ways.push_back("ra");
    if (table.contains("galactic_l_deg") || table.contains("galactic_b_deg"))
        ways.push_back("galactic_l_deg");
    if (table.contains("near")) ways.push_back("near");
    if (ways.size() > 1) {
        v.report(placeIn(table, ways[1]), keyPathOf(i, ways[1]),
                 std::string("expected one way of placing the eye, got '") + ways[0] + "' and '" +
                     ways[1] +
                     "'; give one of 'position', 'ra'/'dec', 'galactic_l_deg'/'galactic_b_deg' or "
                     "'near'");
        return false;
    }
    if (afterOrbit && !ways.empty()) {
        v.report(placeIn(table, ways[0]), keyPathOf(i, ways[0]),
                 "expected no eye placement on the key after an orbit segment (it starts where the "
                 "orbit ends), got '" +
                     std::string(ways[0]) + "'");
        return false;
    }
    std::unique_ptr<NamedObject> nearObject;
    if (!input.near.empty()) {
        nearObject = names.find(table, "near", input.near, keyPathOf(i, "near"));
        if (!nearObject) return false;
        double distance = 0.0;
        if (input.nearDistancePc && input.nearDistanceRadii) {
            v.report(placeIn(table, "near_distance_radii"), keyPathOf(i, "near_distance_radii"),
                     "expected one of near_distance_pc and near_distance_radii, got both");
            return false;
        } else if (input.nearDistancePc) {
            distance = *input.nearDistancePc;
        } else if (input.nearDistanceRadii) {
            if (nearObject->isStar) {
                v.report(placeIn(table, "near_distance_radii"), keyPathOf(i, "near_distance_radii"),
                         "expected near_distance_pc for " + nearObject->what +
                             " (a star has no radius)");
                return false;
            }
            distance = *input.nearDistanceRadii * nearObject->radius;
        } else {
            v.report(placeIn(table, "near"), keyPathOf(i, "near"),
                     "expected near_distance_pc or near_distance_radii with near, got neither");
            return false;
        }
        glm::dvec3 direction;
        if (input.nearDirection) {
            if (table.contains("near_side")) {
                v.report(placeIn(table, "near_direction"), keyPathOf(i, "near_direction"),
                         "expected one of near_side and near_direction, got both");
                return false;
            }
            direction = glm::normalize(*input.nearDirection);
        } else {
            // Towards the Sun (the origin) from the object; an object at the Sun has no such side.
            const double fromSun = glm::length(nearObject->centre);
            if (!(fromSun > 0.0)) {
                v.report(
                    placeIn(table, "near"), keyPathOf(i, "near"),
                    nearObject->what + " is at the Sun: give near_direction instead of near_side");
                return false;
            }
            direction = -nearObject->centre / fromSun * (input.nearSide == "away" ? -1.0 : 1.0);
        }
        key.eye = nearObject->centre + direction * distance;
    } else if (input.position) {
        key.eye = *input.position;
    } else if (table.contains("ra") || table.contains("dec") || table.contains("galactic_l_deg") ||
               table.contains("galactic_b_deg") || table.contains("distance_pc")) {
        glm::dvec3 onSky{0.0};
        bool placed = false;
        if (!v.resolveSky(table, keyPathOf(i, ""), input.sky,
                          {{"ra", "dec"}, {"galactic_l_deg", "galactic_b_deg"}}, onSky, placed))
            return false;
        if (!placed) {
            v.report(placeIn(table, "distance_pc"), keyPathOf(i, "distance_pc"),
                     "expected distance_pc only with ra/dec or galactic_l_deg/galactic_b_deg");
            return false;
        }
        key.eye = onSky;
    } else if (afterOrbit) {
        key.eye = orbitEndEye(*previous);
    } else {
        key.eye = previous ? previous->eye : scene.camera.position;
    }

    // Where it looks.
    if (input.lookAt && !input.lookAtName.empty()) {
        v.report(placeIn(table, "look_at_name"), keyPathOf(i, "look_at_name"),
                 "expected one of look_at and look_at_name, got both");
        return false;
    }
    if (input.lookAt) {
        key.lookAt = *input.lookAt;
    } else if (!input.lookAtName.empty()) {
        const std::unique_ptr<NamedObject> target =
            names.find(table, "look_at_name", input.lookAtName, keyPathOf(i, "look_at_name"));
        if (!target) return false;
        key.lookAt = target->centre;
    } else if (nearObject) {
        key.lookAt = nearObject->centre;
    } else if (afterOrbit) {
        key.lookAt = previous->orbitCentre;
    } else {
        key.lookAt = previous ? previous->lookAt : scene.camera.lookAt;
    }
    key.up = input.up ? *input.up : previous ? previous->up : scene.camera.up;
    key.fovDegrees = input.fovDegrees ? *input.fovDegrees
                     : previous       ? previous->fovDegrees
                                      : scene.camera.fovDegrees;
    key.segment = segmentKindOf(input.segment);
    key.ease = easeOf(input.ease);

    const glm::dvec3 view = key.lookAt - key.eye;
    if (!(glm::length(view) > 0.0)) {
        v.report(placeOf(table), keyPathOf(i, ""),
                 "expected the eye to differ from the point looked at, got both at " +
                     formatVec3(key.eye));
        ok = false;
    } else if (!(glm::length(glm::cross(view, key.up)) >
                 1e-6 * glm::length(view) * glm::length(key.up))) {
        v.report(placeIn(table, "up"), keyPathOf(i, "up"),
                 "expected up not parallel to the view direction, got up " + formatVec3(key.up) +
                     " along look_at - eye = " + formatVec3(view));
        ok = false;
    }

    // The orbit this key starts.
    if (key.segment == FlightSegmentKind::Orbit) {
        if (!input.orbitAround.empty()) {
            const std::unique_ptr<NamedObject> around =
                names.find(table, "orbit_around", input.orbitAround, keyPathOf(i, "orbit_around"));
            if (!around) return false;
            key.orbitCentre = around->centre;
            if (!input.lookAt && input.lookAtName.empty()) key.lookAt = key.orbitCentre;
        } else {
            key.orbitCentre = key.lookAt;
        }
        key.orbitAxis = glm::normalize(key.orbitAxis);
        if (key.orbitDegrees == 0.0) {
            v.report(
                placeIn(table, "segment"), keyPathOf(i, "orbit_deg"),
                "expected a non-zero orbit_deg with segment = \"orbit\" (a zero-length segment)");
            ok = false;
        }
    } else {
        // Written out at their defaults they change nothing; otherwise segment = "orbit" was
        // most likely forgotten.
        const FlightKey defaults;
        const char* orbitOnly = !input.orbitAround.empty()                  ? "orbit_around"
                                : key.orbitDegrees != defaults.orbitDegrees ? "orbit_deg"
                                : key.orbitAxis != defaults.orbitAxis       ? "orbit_axis"
                                                                            : nullptr;
        if (orbitOnly) {
            v.report(placeIn(table, orbitOnly), keyPathOf(i, orbitOnly),
                     std::string("expected ") + orbitOnly +
                         " only with segment = \"orbit\", got segment = \"" + input.segment + "\"");
            ok = false;
        }
    }
    key.place = scene.sourcePath + ":" + std::to_string(placeOf(table).line) + ":" +
                std::to_string(placeOf(table).column);
    return ok;
}

// The keys as a whole: time order and zero-length segments.
bool checkKeySequence(SceneValidator& v, const std::vector<const toml::table*>& tables)
{
    const std::vector<FlightKey>& keys = v.scene().flight.keys;
    bool ok = true;
    for (size_t i = 1; i < keys.size(); ++i) {
        const FlightKey& a = keys[i - 1];
        const FlightKey& b = keys[i];
        if (!(b.timeSeconds > a.timeSeconds)) {
            v.report(placeIn(*tables[i], "time_s"), keyPathOf(i, "time_s"),
                     "expected a time after the previous key's " + formatNumber(a.timeSeconds) +
                         " s, got " + formatNumber(b.timeSeconds) + " s (keys in increasing time)");
            ok = false;
        } else if (a.segment != FlightSegmentKind::Orbit && a.eye == b.eye &&
                   a.lookAt == b.lookAt && a.fovDegrees == b.fovDegrees && a.up == b.up &&
                   a.rollDegrees == b.rollDegrees) {
            v.report(placeOf(*tables[i]), keyPathOf(i, ""),
                     "expected the camera to move, turn or zoom between key[" +
                         std::to_string(i - 1) +
                         "] and this key, got the same eye, look_at, up, roll and fov (a "
                         "zero-length segment)");
            ok = false;
        }
    }
    return ok;
}

// Where the camera comes closest to each star the scene draws: an eye exactly on a star is a
// division by zero in its sprite and its light. Sampled densely along the path (every 1/200 of
// each segment's time), which finds a path through a star's position, not a graze.
void checkPathMissesStars(SceneValidator& v, const FlightPath& path, const toml::table& flightTable)
{
    const Scene& scene = v.scene();
    const std::vector<std::pair<std::string, glm::dvec3>> stars = sceneStars(scene);
    if (stars.empty()) return;
    const std::vector<FlightKey>& keys = scene.flight.keys;
    for (size_t k = 0; k + 1 < keys.size(); ++k)
        for (int s = 0; s <= 200; ++s) {
            const double t =
                keys[k].timeSeconds + (keys[k + 1].timeSeconds - keys[k].timeSeconds) * s / 200.0;
            const glm::dvec3 eye = path.at(t).eye;
            for (const auto& [name, position] : stars)
                if (glm::length(eye - position) <= 1e-9 * std::max(1.0, glm::length(position))) {
                    v.report(placeOf(flightTable), "flight",
                             "expected the flight to pass beside star '" + name +
                                 "', got the eye on it at t = " + formatNumber(t) +
                                 " s (between key[" + std::to_string(k) + "] and key[" +
                                 std::to_string(k + 1) +
                                 "]); move the keys or give near_distance_pc");
                    return;
                }
        }
}

// [animation] frames: the flight's length by default; more is refused.
void resolveFrames(SceneValidator& v, const toml::table& root, double endSeconds)
{
    Scene& scene = v.scene();
    const double fps = scene.animation.framesPerSecond;
    const int flightFrames = int(std::floor(endSeconds * fps + 1e-9)) + 1;
    const toml::table* animation = root["animation"].as_table();
    const toml::node* frames = animation ? animation->get("frames") : nullptr;
    if (animation && animation->contains("orbit_deg") && scene.animation.orbitDegrees != 0.0)
        v.report(placeOf(*animation->get("orbit_deg")), "animation.orbit_deg",
                 "expected no orbit_deg with a [flight] (both would move the camera); use a flight "
                 "key with segment = \"orbit\"");
    if (!frames) {
        scene.animation.frames = flightFrames;
        return;
    }
    if (scene.animation.frames > flightFrames)
        v.report(placeOf(*frames), "animation.frames",
                 "expected at most " + std::to_string(flightFrames) +
                     " frames (the flight ends at " + formatNumber(endSeconds) + " s, frame " +
                     std::to_string(flightFrames - 1) + " at " + formatNumber(fps) +
                     " frames/s), got " + std::to_string(scene.animation.frames));
}

void resolveFlight(SceneValidator& v, const toml::table& root)
{
    const toml::table* flight = root["flight"].as_table();
    if (!flight) return;
    Scene& scene = v.scene();
    const toml::array* keyArray = flight->get("key") ? flight->get("key")->as_array() : nullptr;
    // A value refused while the tables were read has its message; resolving on would pile on.
    if (v.hasErrorUnder("flight")) return;
    if (!scene.flight.cameraFile.empty()) {
        if (keyArray) {
            v.report(placeOf(*flight->get("camera_file")), "flight.camera_file",
                     "expected either camera_file or [[flight.key]]s, got both");
            return;
        }
        const CameraPathReadResult read =
            readCameraPathFile(resolveScenePath(scene, scene.flight.cameraFile));
        if (!read.ok()) {
            v.report(placeOf(*flight->get("camera_file")), "flight.camera_file", read.error);
            return;
        }
        scene.flight.samples = read.samples;
        resolveFrames(v, root, scene.flight.samples.back().timeSeconds);
        return;
    }
    std::vector<const toml::table*> tables;
    if (keyArray)
        for (const toml::node& element : *keyArray) tables.push_back(element.as_table());
    if (tables.size() != scene.flight.keys.size()) return;  // an element that is no table: reported
    if (tables.size() < 2) {
        v.report(placeOf(*flight), "flight",
                 "expected at least 2 [[flight.key]]s (or a camera_file), got " +
                     std::to_string(tables.size()));
        return;
    }
    FlightNames names(v, root);
    for (size_t i = 0; i < tables.size(); ++i)
        if (!resolveKey(v, names, *tables[i], i)) return;  // later keys build on this one
    if (!checkKeySequence(v, tables)) return;
    try {
        const FlightPath path(scene.flight);
        checkPathMissesStars(v, path, *flight);
        resolveFrames(v, root, path.endSeconds());
    } catch (const std::invalid_argument& e) {
        v.report(placeOf(*flight), "flight", e.what());
    }
}

}  // namespace

std::vector<SectionLoader> flightSectionLoaders()
{
    SectionLoader key(SchemaSection::FlightKey);
    // Kept even when invalid, so that key[i] in messages is scene.flight.keys[i].
    key.beginTable = [](Scene& scene, NebulaSettings&) {
        scene.flight.keys.emplace_back();
        scene.flightKeyInputs.emplace_back();
    };
    SectionLoader flight(SchemaSection::Flight);
    flight.resolve = resolveFlight;
    return {key, flight};
}

}  // namespace nebula
