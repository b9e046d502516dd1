// Names looked up in the nebula catalogue ([[nebula]] catalog, [camera] look_at_catalog): the
// catalogue found and read once per scene, unknown ids answered with the closest id.

#include <cctype>
#include <filesystem>

#include "scene/ScenePaths.h"
#include "scene/SceneText.h"
#include "scene/SceneValidator.h"

namespace nebula {

const NebulaCatalog* SceneValidator::nebulaCatalogIfAny(const toml::table& root)
{
    const toml::node* named = root.at_path("catalogs.nebulae").node();
    return nebulaCatalog(root, named ? placeOf(*named) : placeOf(root), "catalogs.nebulae", true);
}

const NebulaCatalog* SceneValidator::nebulaCatalog(const toml::table& root, Place usedAt,
                                                   const std::string& usedPath, bool quietIfNone)
{
    if (_catalogTried) return _catalog ? &_catalog->catalog : nullptr;
    namespace fs = std::filesystem;
    const Scene& scene = _result.scene;
    std::string path;
    std::error_code ec;
    if (!scene.catalogs.nebulae.empty()) {
        _catalogTried = true;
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
        path = findInFolderOrAbove(scene.baseDirectory, "catalogs/nebulae.csv", PathKind::File);
        if (path.empty()) {
            if (quietIfNone) return nullptr;  // a later use that needs it reports it
            _catalogTried = true;
            report(usedAt, usedPath,
                   "no nebula catalogue found: expected catalogs/nebulae.csv in " +
                       quoteForMessage(searchStart(scene.baseDirectory), 120) +
                       " or a folder above it (or name one in [catalogs] nebulae)");
            return nullptr;
        }
    }
    _catalogTried = true;
    _catalog = std::make_unique<NebulaCatalogLoad>(loadNebulaCatalog(path));
    if (!_catalog->ok) {
        report(usedAt, usedPath, "cannot read the nebula catalogue: " + _catalog->error);
        _catalog.reset();
        return nullptr;
    }
    return &_catalog->catalog;
}

const CatalogNebula* SceneValidator::findInCatalog(const toml::table& root,
                                                   const toml::table& table, const std::string& key,
                                                   const std::string& id,
                                                   const std::string& keyPath)
{
    const Place at = placeOf(*table.get(key));
    const NebulaCatalog* catalog = nebulaCatalog(root, at, keyPath);
    if (!catalog) return nullptr;
    if (const CatalogNebula* found = catalog->find(id)) return found;
    if (const std::string why = catalog->rejection(id); !why.empty()) {
        report(at, keyPath,
               "the nebula catalogue's row for " + quoteForMessage(id) + " was rejected: " + why);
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

}  // namespace nebula
