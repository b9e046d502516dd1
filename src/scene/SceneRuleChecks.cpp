// The checks that span keys: the schema's SchemaRules within a table, and nebula names unique
// across [[nebula]] (known only once catalogue names are filled in).

#include <algorithm>
#include <map>

#include "scene/SceneText.h"
#include "scene/SceneValidator.h"

namespace nebula {

void SceneValidator::checkRules(const toml::table& table, SchemaSection section,
                                const std::string& path, const NebulaSettings& nebula,
                                const std::set<std::string>& present,
                                const std::set<std::string>& failed)
{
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

void SceneValidator::noteNebulaName(std::string name, Place place, size_t index)
{
    _names.push_back({std::move(name), place, index});
}

void SceneValidator::checkUniqueNebulaNames()
{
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
                   " (already the name of nebula[" + std::to_string(earlier.index) + "] at line " +
                   std::to_string(earlier.place.line) + ")");
    }
}

}  // namespace nebula
