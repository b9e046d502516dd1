#pragma once
// Internal to the scene library (no header outside src/scene includes it): the machinery
// SceneLoader reads a parsed TOML file with. SceneValidator walks the tables against the schema
// (SceneSchema.h), stores every valid value, and collects every problem with its place. What a
// section needs beyond its schema keys is a SectionLoader (below), registered in
// SceneSectionLoaders.cpp.
//
// The class is one object per load, its methods spread over files by job:
//   SceneValidator.cpp       walking the tables, unknown keys, error collection
//   SceneValueReader.cpp     typed values against a SchemaKey (numbers with bounds, angles, ...)
//   SceneRuleChecks.cpp      cross-key SchemaRules, names unique among [[nebula]]
//   SceneSkyPlacement.cpp    `position` or ra/dec or l/b + distance_pc into one position
//   SceneCatalogLookup.cpp   names looked up in the nebula catalogue, with did-you-mean
// and the sections' own work in SceneNebulaLoader.cpp, SceneCameraLoader.cpp and the registry
// SceneSectionLoaders.cpp.
//
// Adding a section (say [flight] with [[flight.key]]): its schema in SceneSchemaFlight.cpp
// (SceneSchemaTable.h says how), and, where its keys need more than storing (a position from
// the sky or by a name, a key appended per element), a SceneFlightLoader.cpp returning its
// SectionLoaders, declared below and listed in sceneSectionLoaders().

#include <toml++/toml.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "data/NebulaCatalog.h"
#include "scene/SceneLoader.h"
#include "scene/SceneSchema.h"

namespace nebula {

// A place in the scene file, 1-based; {0, 0} for file-level problems.
struct Place {
    int line = 0;
    int column = 0;
};

Place placeOf(const toml::source_region& region);
Place placeOf(const toml::node& node);
// Implicit tables (from [a.b]) may have no place of their own; their key always has one.
Place placeOf(const toml::key& key, const toml::node& node);

// What was found, for "expected X, got Y" when the type is wrong: "a string (\"x\")".
std::string describeFound(const toml::node& node);

// "camera" + "ra" -> "camera.ra"; "" + "format" -> "format".
std::string joinPath(const std::string& prefix, const std::string& name);

class SceneValidator;

// What the loader does for one section beyond reading its keys by the schema. Every hook may be
// empty.
struct SectionLoader {
    explicit SectionLoader(SchemaSection forSection) : section(forSection) {}

    SchemaSection section;
    // Before a table of the section is read (each element of an array of tables, even one that
    // is not a table, so that element i stays element i): make what its keys store into, e.g.
    // append to scene.starList, or mark an optional table present.
    std::function<void(Scene& scene, NebulaSettings& nebula)> beginTable;
    // After each element of an array of tables: checks on the array as a whole.
    std::function<void(SceneValidator& validator, const toml::node& element,
                       const std::string& elementPath, size_t index, size_t count)>
        afterElement;
    // True when the table's rules can only be checked once `resolve` has placed it (the camera
    // placed on the sky); `resolve` then calls checkRules itself.
    std::function<bool(const toml::table& table)> rulesWaitForResolve;
    // Once every table is read, in registry order: what needs other tables (positions from the
    // sky or the catalogue, look-at by name).
    std::function<void(SceneValidator& validator, const toml::table& root)> resolve;
};

// Every SectionLoader, in the order their `resolve` runs (SceneSectionLoaders.cpp).
const std::vector<SectionLoader>& sceneSectionLoaders();
// The loader of each section file, collected by sceneSectionLoaders().
std::vector<SectionLoader> nebulaSectionLoaders();  // SceneNebulaLoader.cpp
std::vector<SectionLoader> cameraSectionLoaders();  // SceneCameraLoader.cpp
std::vector<SectionLoader> flightSectionLoaders();  // SceneFlightLoader.cpp

class SceneValidator {
public:
    explicit SceneValidator(SceneLoadResult& result) : _result(result) {}

    // Reads every table, then runs every SectionLoader::resolve.
    void validate(const toml::table& root);
    // Errors in file order; file-level ones (no line) last; at most a hundred.
    void finish();

    Scene& scene() { return _result.scene; }
    void report(Place at, std::string keyPath, std::string message);
    size_t errorCount() const { return _result.errors.size(); }
    // Whether a problem was reported at `keyPath` or inside it ("flight": flight.key[2].near too).
    bool hasErrorUnder(const std::string& keyPath) const
    {
        for (const SceneError& e : _result.errors)
            if (e.keyPath.compare(0, keyPath.size(), keyPath) == 0 &&
                (e.keyPath.size() == keyPath.size() || e.keyPath[keyPath.size()] == '.'))
                return true;
        return false;
    }

    // ---- typed values (SceneValueReader.cpp) ------------------------------------------------
    // Reads `node` as `key` says (type, bounds, choices); false, with the problem reported at
    // the node, when it does not fit.
    bool readValue(const toml::node& node, const SchemaKey& key, const std::string& path,
                   SchemaValue& out);

    // ---- rules (SceneRuleChecks.cpp) -----------------------------------------------------
    // Checks the section's SchemaRules on the values read; a rule naming a key in `failed`
    // (refused already) is skipped. The error goes to the first key of the rule in `present`.
    void checkRules(const toml::table& table, SchemaSection section, const std::string& path,
                    const NebulaSettings& nebula, const std::set<std::string>& present,
                    const std::set<std::string>& failed);
    // A nebula name, for "expected a name not used by another nebula" once all are known.
    void noteNebulaName(std::string name, Place place, size_t index);
    void checkUniqueNebulaNames();

    // ---- placement (SceneSkyPlacement.cpp, SceneCatalogLookup.cpp) -------------------------
    // Checks which alternatives of `position` the table gives and turns the sky ones into a
    // position. False when something was wrong (and reported). `positionOut` is only written
    // for ra/dec or galactic placement; `groups` names the alternatives of which at most one
    // may be present, the first key of each group leading.
    bool resolveSky(const toml::table& table, const std::string& path, const SkyPlacement& sky,
                    const std::vector<std::vector<std::string>>& groups, glm::dvec3& positionOut,
                    bool& placedOnSky);
    static bool hasSkyOrCatalogKeys(const toml::table& table);
    // The nebula of the catalogue ([catalogs] nebulae) with id `id`, given as `table`'s `key`;
    // null, with the problem reported there (unknown id with a did-you-mean, rejected row,
    // catalogue missing), otherwise.
    const CatalogNebula* findInCatalog(const toml::table& root, const toml::table& table,
                                       const std::string& key, const std::string& id,
                                       const std::string& keyPath);
    // The nebula catalogue if the scene names one ([catalogs] nebulae: its problems reported)
    // or the repository's is found by the default search; null, and nothing reported, when the
    // default search finds none (for uses that are optional: nebula members of the stars).
    const NebulaCatalog* nebulaCatalogIfAny(const toml::table& root);

private:
    struct NameSeen {
        std::string name;
        Place place;
        size_t index;
    };

    void trimErrors(size_t keep);
    void readTable(const toml::table& table, SchemaSection section, const std::string& path,
                   NebulaSettings& nebula);
    void readChild(const toml::key& key, const toml::node& node, const SchemaSectionInfo& child,
                   const std::string& keyPath, NebulaSettings& nebula);
    void readArrayElement(const toml::node& element, const SchemaSectionInfo& child,
                          const std::string& elementPath, NebulaSettings& nebula);
    void reportUnknown(const toml::key& key, const toml::node& node, SchemaSection section,
                       const std::string& path);
    bool readVec3(const toml::node& node, const SchemaKey& key, const std::string& path,
                  SchemaValue& out);
    const NebulaCatalog* nebulaCatalog(const toml::table& root, Place usedAt,
                                       const std::string& usedPath, bool quietIfNone = false);

    SceneLoadResult& _result;
    std::unique_ptr<NebulaCatalogLoad> _catalog;
    bool _catalogTried = false;
    std::vector<NameSeen> _names;  // nebula names in file order, with where they were written
    size_t _dropped = 0;
};

}  // namespace nebula
