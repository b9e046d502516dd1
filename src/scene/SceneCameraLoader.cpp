// [camera] beyond its schema keys: placement on the sky, look_at_catalog, the orthographic
// height, and its rules once the position is known.

#include "scene/SceneValidator.h"

namespace nebula {

namespace {

void resolveCamera(SceneValidator& validator, const toml::table& root, const toml::table& table)
{
    CameraSettings& camera = validator.scene().camera;
    if (camera.orthographic() && !table.contains("ortho_height_pc"))
        validator.report(placeOf(*table.get("projection")), "camera.projection",
                         "expected ortho_height_pc (the view's height in pc) with projection = "
                         "\"orthographic\", got none");
    const toml::node* orthoHeight = table.get("ortho_height_pc");
    if (!camera.orthographic() && orthoHeight && orthoHeight->is_number())
        validator.report(placeOf(*table.get("ortho_height_pc")), "camera.ortho_height_pc",
                         "expected projection = \"orthographic\" with ortho_height_pc, got a "
                         "perspective camera");
    glm::dvec3 position{0.0};
    bool onSky = false;
    bool ok = validator.resolveSky(
        table, "camera", camera.sky,
        {{"position"}, {"ra", "dec"}, {"galactic_l_deg", "galactic_b_deg"}}, position, onSky);
    if (ok && onSky) camera.position = position;
    if (table.contains("look_at_catalog")) {
        if (table.contains("look_at")) {
            validator.report(placeOf(*table.get("look_at_catalog")), "camera.look_at_catalog",
                             "expected only one of 'look_at' and 'look_at_catalog', got both");
            ok = false;
        } else if (camera.lookAtCatalog.empty()) {
            ok = false;  // refused already
        } else if (const CatalogNebula* found =
                       validator.findInCatalog(root, table, "look_at_catalog", camera.lookAtCatalog,
                                               "camera.look_at_catalog")) {
            camera.lookAt = found->positionPc();
        } else {
            ok = false;
        }
    }
    if (ok && SceneValidator::hasSkyOrCatalogKeys(table)) {
        std::set<std::string> present;
        for (auto&& [key, node] : table) present.insert(std::string(key.str()));
        NebulaSettings unused;
        validator.checkRules(table, SchemaSection::Camera, "camera", unused, present, {});
    }
}

}  // namespace

std::vector<SectionLoader> cameraSectionLoaders()
{
    SectionLoader camera(SchemaSection::Camera);
    // A camera placed on the sky or by catalogue has its real position only in resolve.
    camera.rulesWaitForResolve = SceneValidator::hasSkyOrCatalogKeys;
    camera.resolve = [](SceneValidator& validator, const toml::table& root) {
        if (const toml::table* table = root["camera"].as_table())
            resolveCamera(validator, root, *table);
    };
    return {camera};
}

}  // namespace nebula
