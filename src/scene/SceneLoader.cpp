#include "scene/SceneLoader.h"

#include "physics/reflection_optics.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <new>
#include <set>
#include <stdexcept>

#include "data/NebulaCatalog.h"
#include "data/InputFile.h"
#include "physics/coordinates.h"
#include "scene/SceneSchema.h"
#include "scene/ScenePaths.h"
#include "scene/SceneText.h"
#include "scene/TomlNestingGuard.h"

namespace nebula {

namespace {

// A scene file is a few kilobytes; anything this big is a wrong path, and parsing it would cost
// far more memory than its size.
constexpr std::uintmax_t kMaxSceneFileBytes = 16u << 20;
// A hostile file can hold millions of errors; nobody reads past the first hundred.
constexpr size_t kMaxReportedErrors = 100;

struct Place {
    int line = 0;
    int column = 0;
};

Place placeOf(const toml::source_region& region) {
    return {static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

Place placeOf(const toml::node& node) { return placeOf(node.source()); }

Place placeOf(const toml::key& key, const toml::node& node) {
    // Implicit tables (from [a.b]) may have no place of their own; their key always has one.
    return key.source().begin.line ? placeOf(key.source()) : placeOf(node);
}

// What was found, for "expected X, got Y" when the type is wrong.
std::string describeFound(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::integer:
            return "an integer (" + std::to_string(**node.as_integer()) + ")";
        case toml::node_type::floating_point:
            return "a number (" + formatNumber(**node.as_floating_point()) + ")";
        case toml::node_type::boolean:
            return std::string("a boolean (") + (**node.as_boolean() ? "true" : "false") + ")";
        case toml::node_type::string:
            return "a string (" + quoteForMessage(**node.as_string()) + ")";
        case toml::node_type::array: {
            const size_t n = node.as_array()->size();
            return n == 1 ? "an array of 1 value" : "an array of " + std::to_string(n) + " values";
        }
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        case toml::node_type::none:
            break;
    }
    return "nothing";
}

std::string keyForMessage(std::string_view key) { return "'" + escapeForMessage(key) + "'"; }

bool withinBounds(const SchemaKey& key, double v) {
    if (key.min && (key.min->exclusive ? !(v > key.min->value) : !(v >= key.min->value)))
        return false;
    if (key.max && (key.max->exclusive ? !(v < key.max->value) : !(v <= key.max->value)))
        return false;
    return true;
}

// Accepts integers where a number is expected; `text` is the value as the user wrote it.
bool readNumber(const toml::node& node, double& out, std::string& text) {
    if (const auto* i = node.as_integer()) {
        out = static_cast<double>(i->get());
        text = std::to_string(i->get());
        return true;
    }
    if (const auto* f = node.as_floating_point()) {
        out = f->get();
        text = formatNumber(out);
        return true;
    }
    return false;
}

std::string joinPath(const std::string& prefix, const std::string& name) {
    return prefix.empty() ? name : prefix + "." + name;
}

class SceneValidator {
public:
    explicit SceneValidator(SceneLoadResult& result) : _result(result) {}

    void validate(const toml::table& root) {
        NebulaSettings unused;
        readTable(root, SchemaSection::Top, "", unused);
        // After every table is read: toml++ visits [camera] before [catalogs] (key order).
        resolvePlacements(root);
        checkUniqueNames();
    }

    // Errors in file order; file-level ones (no line) last. Keeps at most kMaxReportedErrors.
    void finish() {
        trimErrors(kMaxReportedErrors);
        if (_dropped > 0)
            _result.errors.push_back({_result.scene.sourcePath, 0, 0, "",
                                      std::to_string(_dropped) + " more errors not shown"});
    }

private:
    struct NameSeen {
        std::string name;
        Place place;
        size_t index;
    };

    void report(Place at, std::string keyPath, std::string message) {
        _result.errors.push_back(
            {_result.scene.sourcePath, at.line, at.column, std::move(keyPath), std::move(message)});
        // toml++ iterates tables in key order, not file order, so the first errors in the file
        // are only known at the end; sorting and trimming now and then bounds the memory.
        if (_result.errors.size() >= 4 * kMaxReportedErrors) trimErrors(kMaxReportedErrors);
    }

    void trimErrors(size_t keep) {
        auto order = [](const SceneError& e) {
            return std::make_pair(e.line > 0 ? e.line : INT_MAX, e.column);
        };
        std::stable_sort(
            _result.errors.begin(), _result.errors.end(),
            [&](const SceneError& a, const SceneError& b) { return order(a) < order(b); });
        if (_result.errors.size() > keep) {
            _dropped += _result.errors.size() - keep;
            _result.errors.resize(keep);
        }
    }

    static const SchemaKey* findKey(SchemaSection section, std::string_view name) {
        for (const SchemaKey& key : sceneSchemaKeys())
            if (key.section == section && key.name == name) return &key;
        return nullptr;
    }

    static const SchemaSectionInfo* findChild(SchemaSection section, std::string_view name) {
        for (const SchemaSectionInfo& info : sceneSchemaSections())
            if (info.section != SchemaSection::Top && info.parent == section && info.name == name)
                return &info;
        return nullptr;
    }

    void readTable(const toml::table& table, SchemaSection section, const std::string& path,
                   NebulaSettings& nebula) {
        std::set<std::string> present, failed;
        for (auto&& [key, node] : table) {
            const std::string name(key.str());
            // Key names come from the file: the path that goes into messages must be printable.
            const std::string keyPath = joinPath(path, escapeForMessage(name, 64));
            present.insert(name);
            if (const SchemaKey* spec = findKey(section, name)) {
                SchemaValue value;
                if (readValue(node, *spec, keyPath, value)) {
                    spec->store(_result.scene, nebula, value);
                    if (spec->unique)
                        _names.push_back({std::get<std::string>(value), placeOf(node),
                                          _result.scene.nebulae.size()});
                } else {
                    failed.insert(name);
                }
            } else if (const SchemaSectionInfo* child = findChild(section, name)) {
                readChild(key, node, *child, keyPath, nebula);
            } else {
                reportUnknown(key, node, section, path);
            }
        }

        const Place tablePlace = section == SchemaSection::Top ? Place{} : placeOf(table);
        const SchemaSectionInfo& info = schemaSectionInfo(section);
        for (const SchemaKey& key : sceneSchemaKeys())
            if (key.section == section && key.required && !present.count(key.name))
                report(tablePlace, path,
                       "missing required key '" + key.name + "' in " + info.header);
        for (const SchemaSectionInfo& child : sceneSchemaSections())
            if (child.section != section && child.parent == section && child.required &&
                !present.count(child.name))
                report(tablePlace, path, "missing required table " + child.header);

        checkRules(table, section, path, nebula, present, failed);
    }

    void readChild(const toml::key& key, const toml::node& node, const SchemaSectionInfo& child,
                   const std::string& keyPath, NebulaSettings& nebula) {
        if (!child.array) {
            if (const toml::table* t = node.as_table()) {
                if (child.section == SchemaSection::Stars) _result.scene.stars.present = true;
                if (child.section == SchemaSection::MilkyWay) _result.scene.milkyWay.present = true;
                if (child.section == SchemaSection::Lod) _result.scene.lod.present = true;
                if (child.section == SchemaSection::Clock) _result.scene.clock.present = true;
                if (child.section == SchemaSection::HiiRegion) nebula.hiiRegion.present = true;
                readTable(*t, child.section, keyPath, nebula);
            }
            else
                report(placeOf(key, node), keyPath,
                       "expected a table " + child.header + ", got " + describeFound(node));
            return;
        }
        const toml::array* array = node.as_array();
        if (!array) {
            std::string message =
                "expected an array of tables " + child.header + ", got " + describeFound(node);
            if (node.is_table())
                message += " (write " + child.header + " for each one, not [" + child.name + "])";
            report(placeOf(key, node), keyPath, message);
            return;
        }
        for (size_t i = 0; i < array->size(); ++i) {
            const toml::node& element = *array->get(i);
            const std::string elementPath = keyPath + "[" + std::to_string(i) + "]";
            if (child.section == SchemaSection::Star) {
                // Appended first: the keys store into starList.back(); kept even when invalid,
                // so that star[i] in messages is scene.starList[i].
                _result.scene.starList.emplace_back();
                if (const toml::table* t = element.as_table())
                    readTable(*t, child.section, elementPath, nebula);
                else
                    report(placeOf(element), elementPath,
                           "expected a table, got " + describeFound(element));
                continue;
            }
            if (child.section == SchemaSection::NebulaStar) {
                nebula.stars.emplace_back();  // as [[star]]: keys store into stars.back()
                if (const toml::table* t = element.as_table())
                    readTable(*t, child.section, elementPath, nebula);
                else
                    report(placeOf(element), elementPath,
                           "expected a table, got " + describeFound(element));
                if (i == size_t(kMaxIlluminatingStars))
                    report(placeOf(element), elementPath,
                           "expected at most " + std::to_string(kMaxIlluminatingStars) +
                               " [[nebula.star]] per nebula, got " +
                               std::to_string(array->size()));
                continue;
            }
            NebulaSettings settings;
            if (const toml::table* t = element.as_table())
                readTable(*t, child.section, elementPath, settings);
            else
                report(placeOf(element), elementPath,
                       "expected a table, got " + describeFound(element));
            // Kept even when invalid, so that nebula[i] in messages is scene.nebulae[i].
            _result.scene.nebulae.push_back(std::move(settings));
        }
    }

    void reportUnknown(const toml::key& key, const toml::node& node, SchemaSection section,
                       const std::string& path) {
        const SchemaSectionInfo& info = schemaSectionInfo(section);
        const std::string name(key.str());
        const std::string sectionPath = schemaSectionPath(section);
        auto headerOf = [&](const std::string& child) {
            return "[" + joinPath(sectionPath, child) + "]";
        };

        std::vector<std::string> keyNames, childNames;
        for (const SchemaKey& k : sceneSchemaKeys())
            if (k.section == section) keyNames.push_back(k.name);
        for (const SchemaSectionInfo& c : sceneSchemaSections())
            if (c.section != SchemaSection::Top && c.parent == section)
                childNames.push_back(c.name);

        const bool isTable = node.is_table() || node.is_array_of_tables();
        std::string message = isTable ? "unknown table " + headerOf(escapeForMessage(name))
                                      : "unknown key " + keyForMessage(name);
        message += section == SchemaSection::Top ? " at top level" : " in " + info.header;

        std::vector<std::string> all = keyNames;
        all.insert(all.end(), childNames.begin(), childNames.end());
        const std::string guess = closestName(name, all);
        if (!guess.empty()) {
            const bool guessIsTable =
                std::find(childNames.begin(), childNames.end(), guess) != childNames.end();
            message +=
                "; did you mean " + (guessIsTable ? headerOf(guess) : "'" + guess + "'") + "?";
        } else if (!isTable) {
            // `steps = 64` above every table header lands at the top level, not in [render].
            for (const SchemaKey& k : sceneSchemaKeys())
                if (k.name == name && k.section != section) {
                    message += k.section == SchemaSection::Top
                                   ? "; it belongs at the top level, before any table"
                                   : "; it belongs in " + schemaSectionInfo(k.section).header;
                    break;
                }
        }
        report(placeOf(key, node), joinPath(path, escapeForMessage(name, 64)), message);
    }

    bool readValue(const toml::node& node, const SchemaKey& key, const std::string& path,
                   SchemaValue& out) {
        const Place at = placeOf(node);
        auto fail = [&](const std::string& found) {
            report(at, path, "expected " + describeExpectation(key) + ", got " + found);
            return false;
        };

        switch (key.type) {
            case SchemaType::Int: {
                if (const auto* f = node.as_floating_point()) {
                    const double v = f->get();
                    std::string found = formatNumber(v);
                    if (std::isfinite(v) && v == std::floor(v))
                        found += " (write an integer without a decimal point)";
                    return fail(found);
                }
                const auto* i = node.as_integer();
                if (!i) return fail(describeFound(node));
                const int64_t v = i->get();
                const bool powerOk = !key.powerOfTwo || (v > 0 && (v & (v - 1)) == 0);
                if (!withinBounds(key, static_cast<double>(v)) || !powerOk)
                    return fail(std::to_string(v));
                out = v;
                return true;
            }
            case SchemaType::Number: {
                double v = 0.0;
                std::string text;
                if (!readNumber(node, v, text)) return fail(describeFound(node));
                if (!std::isfinite(v) || !withinBounds(key, v)) return fail(text);
                out = v;
                return true;
            }
            case SchemaType::Bool: {
                const auto* b = node.as_boolean();
                if (!b) return fail(describeFound(node));
                out = b->get();
                return true;
            }
            case SchemaType::String: {
                const auto* s = node.as_string();
                if (!s) return fail(describeFound(node));
                const std::string& v = s->get();
                if (key.nonEmpty && v.empty()) return fail("\"\"");
                if (!key.choices.empty() &&
                    std::find(key.choices.begin(), key.choices.end(), v) == key.choices.end()) {
                    const std::string guess = closestName(v, key.choices);
                    return fail(quoteForMessage(v) +
                                (guess.empty() ? "" : "; did you mean \"" + guess + "\"?"));
                }
                out = v;
                return true;
            }
            case SchemaType::Vec3:
            case SchemaType::Colour:
                return readVec3(node, key, path, out);
            case SchemaType::Angle: {
                double v = 0.0;
                std::string text;
                if (readNumber(node, v, text)) {
                    if (!std::isfinite(v) || !withinBounds(key, v)) return fail(text);
                    out = v;
                    return true;
                }
                const auto* s = node.as_string();
                if (!s) return fail(describeFound(node));
                // coordinates.h's message names the text and what is wrong with it.
                const AngleParse angle = key.angleKind == AngleKind::RightAscension
                                             ? parseRightAscension(s->get())
                                             : parseDeclination(s->get());
                if (!angle.ok) return fail(quoteForMessage(s->get()) + " (" + angle.error + ")");
                out = angle.value;
                return true;
            }
        }
        return false;
    }

    bool readVec3(const toml::node& node, const SchemaKey& key, const std::string& path,
                  SchemaValue& out) {
        const toml::array* array = node.as_array();
        if (!array || array->size() != 3) {
            report(placeOf(node), path,
                   "expected " + describeExpectation(key) + ", got " + describeFound(node));
            return false;
        }
        // Each component is checked on its own so the message points at the bad one.
        SchemaKey component = key;
        component.type = SchemaType::Number;
        component.nonZero = false;
        component.expectationOverride.clear();
        glm::dvec3 v{0.0};
        bool ok = true;
        for (size_t i = 0; i < 3; ++i) {
            SchemaValue c;
            if (readValue(*array->get(i), component, path + "[" + std::to_string(i) + "]", c))
                v[static_cast<glm::length_t>(i)] = std::get<double>(c);
            else
                ok = false;
        }
        if (!ok) return false;
        if (key.nonZero && v == glm::dvec3(0.0)) {
            report(placeOf(node), path,
                   "expected " + describeExpectation(key) + ", got " + formatVec3(v));
            return false;
        }
        out = v;
        return true;
    }

    void checkRules(const toml::table& table, SchemaSection section, const std::string& path,
                    const NebulaSettings& nebula, const std::set<std::string>& present,
                    const std::set<std::string>& failed) {
        // A camera placed on the sky or by catalogue has its real position only after
        // resolvePlacements(); its rules are checked there.
        if (section == SchemaSection::Camera && !_cameraRulesNow && hasSkyOrCatalogKeys(table))
            return;
        for (const SchemaRule& rule : sceneSchemaRules()) {
            if (rule.section != section) continue;
            // A key that was wrong already has its message; the rule would only repeat it.
            const bool anyFailed =
                std::any_of(rule.keys.begin(), rule.keys.end(),
                            [&](const std::string& k) { return failed.count(k) > 0; });
            if (anyFailed) continue;
            const std::string problem = rule.check(_result.scene, nebula);
            if (problem.empty()) continue;

            Place at = placeOf(table);
            std::string keyPath = path;
            for (const std::string& k : rule.keys)
                if (present.count(k)) {
                    at = placeOf(*table.get(k));
                    keyPath = joinPath(path, k);
                    break;
                }
            report(at, keyPath, problem);
        }
    }

    void checkUniqueNames() {
        // Names from the catalogue are added after the file's own; "already the name of" must
        // still point at the earlier nebula.
        std::stable_sort(_names.begin(), _names.end(),
                         [](const NameSeen& a, const NameSeen& b) { return a.index < b.index; });
        std::map<std::string, const NameSeen*> first;
        for (const NameSeen& seen : _names) {
            auto [it, inserted] = first.emplace(seen.name, &seen);
            if (inserted) continue;
            const NameSeen& earlier = *it->second;
            report(seen.place, "nebula[" + std::to_string(seen.index) + "].name",
                   "expected a name not used by another nebula, got " + quoteForMessage(seen.name) +
                       " (already the name of nebula[" + std::to_string(earlier.index) +
                       "] at line " + std::to_string(earlier.place.line) + ")");
        }
    }

    static bool hasSkyOrCatalogKeys(const toml::table& table) {
        for (const char* k : {"ra", "dec", "galactic_l_deg", "galactic_b_deg", "distance_pc",
                              "look_at_catalog"})
            if (table.contains(k)) return true;
        return false;
    }

    // ---- placement on the sky and by catalogue ----------------------------------------------

    // The nebula catalogue, loaded on first use; null (with the error reported once) when it
    // cannot be found or read.
    const NebulaCatalog* nebulaCatalog(const toml::table& root, Place usedAt,
                                       const std::string& usedPath) {
        if (_catalogTried) return _catalog ? &_catalog->catalog : nullptr;
        _catalogTried = true;
        namespace fs = std::filesystem;
        const Scene& scene = _result.scene;
        std::string path;
        std::error_code ec;
        if (!scene.catalogs.nebulae.empty()) {
            path = resolveScenePath(scene, scene.catalogs.nebulae);
            if (!fs::is_regular_file(path, ec)) {
                const toml::node* node = root.at_path("catalogs.nebulae").node();
                report(node ? placeOf(*node) : usedAt, "catalogs.nebulae",
                       "expected an existing nebula catalogue file, got " +
                           quoteForMessage(scene.catalogs.nebulae) + " (looked for " +
                           quoteForMessage(path, 200) + ")");
                return nullptr;
            }
        } else {
            // The repository's catalogue from scenes/, tests/scenes/ or any folder below the
            // root, without the user having to write a path.
            const fs::path start =
                fs::absolute(scene.baseDirectory.empty() ? "." : scene.baseDirectory, ec);
            for (fs::path dir = start.lexically_normal(); !dir.empty(); dir = dir.parent_path()) {
                const fs::path candidate = dir / "catalogs" / "nebulae.csv";
                if (fs::is_regular_file(candidate, ec)) {
                    path = candidate.string();
                    break;
                }
                if (dir == dir.parent_path()) break;
            }
            if (path.empty()) {
                report(usedAt, usedPath,
                       "no nebula catalogue found: expected catalogs/nebulae.csv in " +
                           quoteForMessage(start.string(), 120) +
                           " or a folder above it (or name one in [catalogs] nebulae)");
                return nullptr;
            }
        }
        _catalog = std::make_unique<NebulaCatalogLoad>(loadNebulaCatalog(path));
        if (!_catalog->ok) {
            report(usedAt, usedPath, "cannot read the nebula catalogue: " + _catalog->error);
            _catalog.reset();
            return nullptr;
        }
        return &_catalog->catalog;
    }

    const CatalogNebula* findInCatalog(const toml::table& root, const toml::table& table,
                                       const std::string& key, const std::string& id,
                                       const std::string& keyPath) {
        const Place at = placeOf(*table.get(key));
        const NebulaCatalog* catalog = nebulaCatalog(root, at, keyPath);
        if (!catalog) return nullptr;
        if (const CatalogNebula* found = catalog->find(id)) return found;
        if (const std::string why = catalog->rejection(id); !why.empty()) {
            report(at, keyPath, "the nebula catalogue's row for " + quoteForMessage(id) +
                                    " was rejected: " + why);
            return nullptr;
        }
        // Compared as the catalogue looks them up (no case, no spaces), shown as written.
        auto squash = [](std::string_view text) {
            std::string out;
            for (unsigned char c : text)
                if (!std::isspace(c)) out += static_cast<char>(std::tolower(c));
            return out;
        };
        std::vector<std::string> keys, written;
        for (const CatalogNebula& n : catalog->nebulae())
            for (const std::string& k : n.ids) {
                keys.push_back(squash(k));
                written.push_back(k);
            }
        const std::string guessKey = closestName(squash(id), keys);
        std::string guess;
        for (size_t i = 0; i < keys.size() && !guessKey.empty(); ++i)
            if (keys[i] == guessKey) {
                guess = written[i];
                break;
            }
        report(at, keyPath,
               "expected an id of the nebula catalogue, got " + quoteForMessage(id) +
                   (guess.empty() ? " (see " + quoteForMessage(catalog->source(), 120) + ")"
                                  : "; did you mean \"" + guess + "\"?"));
        return nullptr;
    }

    // Checks which alternatives of `position` the table gives and turns the sky ones into a
    // position. False when something was wrong (and reported). `positionOut` is only written
    // for ra/dec or galactic placement; `alternatives` names the groups of which exactly one
    // (or none, where a default exists) may be present, the first key of each group leading.
    bool resolveSky(const toml::table& table, const std::string& path, const SkyPlacement& sky,
                    const std::vector<std::vector<std::string>>& groups, glm::dvec3& positionOut,
                    bool& placedOnSky) {
        placedOnSky = false;
        // Keys given but refused already have their message; do not pile on.
        auto given = [&](const char* k) { return table.contains(k); };
        for (const char* k : {"ra", "dec", "galactic_l_deg", "galactic_b_deg", "distance_pc"})
            if (given(k)) {
                const bool stored = (std::string(k) == "ra" && sky.raDeg) ||
                                    (std::string(k) == "dec" && sky.decDeg) ||
                                    (std::string(k) == "galactic_l_deg" && sky.lDeg) ||
                                    (std::string(k) == "galactic_b_deg" && sky.bDeg) ||
                                    (std::string(k) == "distance_pc" && sky.distancePc);
                if (!stored) return false;
            }

        const std::vector<std::string>* first = nullptr;
        std::string firstKey;
        for (const auto& group : groups) {
            std::string present;
            for (const std::string& k : group)
                if (given(k.c_str())) {
                    present = k;
                    break;
                }
            if (present.empty()) continue;
            if (!first) {
                first = &group;
                firstKey = present;
                continue;
            }
            // Report at whichever of the two comes later in the file.
            const Place a = placeOf(*table.get(firstKey)), b = placeOf(*table.get(present));
            const bool bLater = std::make_pair(b.line, b.column) > std::make_pair(a.line, a.column);
            const std::string& laterKey = bLater ? present : firstKey;
            const std::string& earlierKey = bLater ? firstKey : present;
            const Place earlier = bLater ? a : b;
            report(bLater ? b : a, joinPath(path, laterKey),
                   "expected only one way of placing it, got both '" + earlierKey + "' (line " +
                       std::to_string(earlier.line) + ") and '" + laterKey +
                       "'; give one of 'position', 'catalog', 'ra'/'dec' or "
                       "'galactic_l_deg'/'galactic_b_deg'");
            return false;
        }

        const Place tablePlace = placeOf(table);
        const bool equatorial = given("ra") || given("dec");
        const bool galactic = given("galactic_l_deg") || given("galactic_b_deg");
        if (!equatorial && !galactic) {
            // With `catalog`, distance_pc overrides the catalogue's distance (resolveNebula).
            if (given("distance_pc") && !table.contains("catalog")) {
                report(placeOf(*table.get("distance_pc")), joinPath(path, "distance_pc"),
                       "expected 'distance_pc' only with 'ra'/'dec' or "
                       "'galactic_l_deg'/'galactic_b_deg', got it without either");
                return false;
            }
            return true;
        }
        auto need = [&](const char* k, const char* partner) {
            if (given(k)) return true;
            report(tablePlace, path,
                   std::string("missing key '") + k + "' (it goes with '" + partner + "')");
            return false;
        };
        bool ok = true;
        if (equatorial) ok = need("ra", "dec") && need("dec", "ra");
        if (galactic)
            ok = need("galactic_l_deg", "galactic_b_deg") &&
                 need("galactic_b_deg", "galactic_l_deg");
        if (ok && !given("distance_pc")) {
            report(tablePlace, path,
                   std::string("missing key 'distance_pc' (a position on the sky needs a "
                               "distance; it goes with '") +
                       (equatorial ? "ra'/'dec'" : "galactic_l_deg'/'galactic_b_deg'") + ")");
            ok = false;
        }
        if (!ok) return false;
        if (equatorial)
            positionOut = positionPcFromRaDec(*sky.raDeg, *sky.decDeg, *sky.distancePc);
        else
            positionOut =
                galacticToIcrs(unitVectorFromLonLat(*sky.lDeg, *sky.bDeg) * *sky.distancePc);
        placedOnSky = true;
        return true;
    }

    void resolvePlacements(const toml::table& root) {
        if (const toml::array* nebulae = root["nebula"].as_array()) {
            for (size_t i = 0; i < nebulae->size() && i < _result.scene.nebulae.size(); ++i) {
                const toml::table* table = nebulae->get(i)->as_table();
                if (table) resolveNebula(root, *table, i);
            }
        }
        if (const toml::table* camera = root["camera"].as_table()) resolveCamera(root, *camera);
    }

    // Tables of the other optics model would be silently ignored: refuse them instead.
    void checkOpticsTables(const toml::table& table, const std::string& path, OpticsModel model) {
        const bool reflection = model == OpticsModel::ReflectionEmission;
        const char* const others[] = {"optics"};
        const char* const reflectionOnly[] = {"dust", "emission", "star"};
        auto refuse = [&](const char* key, const char* header) {
            const toml::node* node = table.get(key);
            if (!node) return;
            report(placeOf(*node), joinPath(path, key),
                   std::string("expected no ") + header + " with optics_model = \"" +
                       opticsModelName(model) + "\" (it belongs to \"" +
                       (reflection ? "emission_absorption" : "reflection_emission") +
                       "\"), got one" +
                       (reflection ? "; the reflection model reads [nebula.dust], "
                                     "[nebula.emission] and [[nebula.star]]"
                                   : "; set optics_model = \"reflection_emission\" to use it"));
        };
        if (reflection) {
            for (const char* key : others) refuse(key, "[nebula.optics]");
        } else {
            for (const char* key : reflectionOnly)
                refuse(key, std::string(key) == "star" ? "[[nebula.star]]"
                            : std::string(key) == "dust" ? "[nebula.dust]" : "[nebula.emission]");
        }
    }

    void resolveNebula(const toml::table& root, const toml::table& table, size_t index) {
        NebulaSettings& nebula = _result.scene.nebulae[index];
        const std::string path = "nebula[" + std::to_string(index) + "]";
        const bool hasName = table.contains("name");
        const bool hasCatalog = table.contains("catalog");
        if (!hasName && !hasCatalog)
            report(placeOf(table), path, "missing required key 'name' in [[nebula]]");

        checkOpticsTables(table, path, nebula.opticsModel);
        const toml::table* emission = table["emission"].as_table();
        nebula.emission.haStrengthDefault =
            emission && emission->contains("halpha_strength") ? "" : "1: the default";
        if (const auto data = table.find("data"); data != table.end()) {
            const Place at = placeOf(data->first, data->second);
            nebula.dataLocation =
                SceneError{_result.scene.sourcePath, at.line, at.column, path + ".data", ""}.format();
            nebula.dataLocation.resize(nebula.dataLocation.size() - 2);  // format() ends in ": "
        }

        glm::dvec3 position{0.0};
        bool onSky = false;
        if (!resolveSky(table, path, nebula.sky,
                        {{"position"}, {"catalog"}, {"ra", "dec"},
                         {"galactic_l_deg", "galactic_b_deg"}},
                        position, onSky))
            return;
        if (onSky) nebula.position = position;
        if (!hasCatalog || nebula.catalog.empty()) return;  // an empty one is reported already

        const CatalogNebula* found =
            findInCatalog(root, table, "catalog", nebula.catalog, joinPath(path, "catalog"));
        if (!found) return;
        nebula.catalogType = nebulaTypeName(found->type);
        if (!nebula.emission.haStrengthDefault.empty() &&
            (found->type == NebulaType::Reflection || found->type == NebulaType::Dark)) {
            nebula.emission.haStrength = 0.0;
            nebula.emission.haStrengthDefault =
                std::string("0: the catalogue's ") + nebulaTypeName(found->type) + " nebula has no ionised gas";
        }
        CatalogNebula placed = *found;
        if (nebula.sky.distancePc) placed.distancePc = *nebula.sky.distancePc;  // an override
        nebula.position = placed.positionPc();
        // The cube's edge spans the major axis so that the whole nebula fits inside it.
        if (!table.contains("size_pc")) nebula.sizePc = placed.majorSizePc();
        // A distance_pc override can still shrink a valid row's size to nothing.
        if (!(nebula.sizePc >= kMinNebulaSizePc) || !std::isfinite(nebula.sizePc))
            report(placeOf(*table.get("catalog")), joinPath(path, "catalog"),
                   "the nebula is " + formatNumber(nebula.sizePc) +
                       " pc across at this distance; expected a finite size >= 1e-06 pc");
        if (!hasName) {
            nebula.name = found->name;
            _names.push_back({nebula.name, placeOf(*table.get("catalog")), index});
        }
    }

    void resolveCamera(const toml::table& root, const toml::table& table) {
        CameraSettings& camera = _result.scene.camera;
        if (camera.orthographic() && !table.contains("ortho_height_pc"))
            report(placeOf(*table.get("projection")), "camera.projection",
                   "expected ortho_height_pc (the view's height in pc) with projection = "
                   "\"orthographic\", got none");
        const toml::node* orthoHeight = table.get("ortho_height_pc");
        if (!camera.orthographic() && orthoHeight && orthoHeight->is_number())
            report(placeOf(*table.get("ortho_height_pc")), "camera.ortho_height_pc",
                   "expected projection = \"orthographic\" with ortho_height_pc, got a "
                   "perspective camera");
        glm::dvec3 position{0.0};
        bool onSky = false;
        bool ok = resolveSky(table, "camera", camera.sky,
                             {{"position"}, {"ra", "dec"}, {"galactic_l_deg", "galactic_b_deg"}},
                             position, onSky);
        if (ok && onSky) camera.position = position;
        if (table.contains("look_at_catalog")) {
            if (table.contains("look_at")) {
                report(placeOf(*table.get("look_at_catalog")), "camera.look_at_catalog",
                       "expected only one of 'look_at' and 'look_at_catalog', got both");
                ok = false;
            } else if (camera.lookAtCatalog.empty()) {
                ok = false;  // refused already
            } else if (const CatalogNebula* found =
                           findInCatalog(root, table, "look_at_catalog", camera.lookAtCatalog,
                                         "camera.look_at_catalog")) {
                camera.lookAt = found->positionPc();
            } else {
                ok = false;
            }
        }
        if (ok && hasSkyOrCatalogKeys(table)) {
            std::set<std::string> present;
            for (auto&& [key, node] : table) present.insert(std::string(key.str()));
            _cameraRulesNow = true;
            NebulaSettings unused;
            checkRules(table, SchemaSection::Camera, "camera", unused, present, {});
            _cameraRulesNow = false;
        }
    }

    SceneLoadResult& _result;
    std::unique_ptr<NebulaCatalogLoad> _catalog;
    bool _catalogTried = false;
    bool _cameraRulesNow = false;
    std::vector<NameSeen> _names;  // nebula names in file order, with where they were written
    size_t _dropped = 0;
};

SceneLoadResult fileLevelError(const std::string& path, std::string message) {
    SceneLoadResult result;
    result.scene.sourcePath = path;
    result.errors.push_back({path, 0, 0, "", std::move(message)});
    return result;
}

// `bytes` is 0 when the input has no known size (a pipe, /dev/zero) and reading was cut off.
std::string tooLargeMessage(std::uintmax_t bytes) {
    const std::string size = bytes ? std::to_string(bytes) + " bytes" : std::string("endless");
    return "scene file is too large (" + size + "; the limit is " +
           std::to_string(kMaxSceneFileBytes >> 20) + " MiB): is this really a scene file?";
}

}  // namespace

std::string SceneError::format() const {
    std::string out = file;
    if (line > 0) {
        out += ":" + std::to_string(line);
        if (column > 0) out += ":" + std::to_string(column);
    }
    out += ": ";
    if (!keyPath.empty()) out += keyPath + ": ";
    return out + message;
}

SceneLoadResult loadSceneString(const std::string& text, const std::string& sourceName,
                                const std::string& baseDirectory) {
    SceneLoadResult result;
    result.scene.sourcePath = sourceName;
    result.scene.baseDirectory = baseDirectory;
    auto fail = [&](int line, int column, std::string message) {
        result.errors.push_back({sourceName, line, column, "", std::move(message)});
        return result;
    };

    if (text.size() > kMaxSceneFileBytes) return fail(0, 0, tooLargeMessage(text.size()));
    if (const size_t line = findOverNestedLine(text))
        return fail(static_cast<int>(line), 0,
                    "keys nested too deeply (more than " + std::to_string(kMaxKeyDotsPerLine) +
                        " dotted parts on one line); refusing to parse");

    try {
        toml::table root = toml::parse(std::string_view(text), std::string_view(sourceName));
        if (root.empty()) return fail(0, 0, "empty scene file: expected at least a [camera] table");
        SceneValidator validator(result);
        validator.validate(root);
        validator.finish();
    } catch (const toml::parse_error& e) {
        const Place at = placeOf(e.source());
        std::string message = "invalid TOML: " + std::string(e.description());
        // toml++ names only the first bad byte; say what the likelier mistake is.
        if (text.find('\0') != std::string::npos)
            message += " (the file contains NUL bytes: is it a text file?)";
        return fail(at.line, at.column, message);
    } catch (const std::bad_alloc&) {
        return fail(0, 0, "out of memory while reading the scene file");
    } catch (const std::exception& e) {
        // Only a bug in the loader gets here; a message still beats a crash in `nebula view`.
        return fail(0, 0, std::string("internal error while reading the scene file: ") + e.what());
    }
    return result;
}

SceneLoadResult loadSceneFile(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec))
        return fileLevelError(path,
                              "cannot open scene file: " + std::string(std::strerror(EISDIR)));
    // stat before fopen: opening a FIFO blocks until a writer comes, perhaps never.
    if (const std::string special = nonRegularFileProblem(path); !special.empty())
        return fileLevelError(path, "cannot open scene file: " + special);

    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                         &std::fclose);
    if (!file)
        return fileLevelError(path, "cannot open scene file: " + std::string(std::strerror(errno)));

    // Refuse before reading where the size is known; the capped read below also stops endless
    // inputs such as /dev/zero or a pipe.
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxSceneFileBytes) return fileLevelError(path, tooLargeMessage(size));

    std::string text;
    char buffer[1 << 16];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, file.get())) {
        text.append(buffer, n);
        if (text.size() > kMaxSceneFileBytes)
            return fileLevelError(path, tooLargeMessage(ec ? 0 : text.size()));
    }
    if (std::ferror(file.get()))
        return fileLevelError(path, "cannot read scene file: " + std::string(std::strerror(errno)));

    std::string baseDirectory = fs::path(path).parent_path().string();
    if (baseDirectory.empty()) baseDirectory = ".";
    return loadSceneString(text, path, baseDirectory);
}

}  // namespace nebula
