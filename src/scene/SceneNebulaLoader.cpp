// [[nebula]] beyond its schema keys: placement on the sky or by catalogue, the catalogue's type
// and size, refusing the tables of the other optics model, and its [[nebula.star]] and
// [nebula.hii_region] and [nebula.photograph] tables.

#include <cmath>

#include "physics/reflection_optics.h"
#include "scene/CatalogMorphology.h"
#include "scene/NebulaPlacement.h"
#include "scene/SceneCatalogStars.h"
#include "scene/SceneText.h"
#include "scene/SceneValidator.h"

namespace nebula {

namespace {

// Tables of the other optics model would be silently ignored: refuse them instead.
void checkOpticsTables(SceneValidator& validator, const toml::table& table, const std::string& path,
                       OpticsModel model)
{
    const bool reflection = model == OpticsModel::ReflectionEmission;
    const char* const others[] = {"optics"};
    const char* const reflectionOnly[] = {"dust", "emission", "star"};
    auto refuse = [&](const char* key, const char* header) {
        const toml::node* node = table.get(key);
        if (!node) return;
        validator.report(
            placeOf(*node), joinPath(path, key),
            std::string("expected no ") + header + " with optics_model = \"" +
                opticsModelName(model) + "\" (it belongs to \"" +
                (reflection ? "emission_absorption" : "reflection_emission") + "\"), got one" +
                (reflection ? "; the reflection model reads [nebula.dust], "
                              "[nebula.emission] and [[nebula.star]]"
                            : "; set optics_model = \"reflection_emission\" to use it"));
    };
    if (reflection) {
        for (const char* key : others) refuse(key, "[nebula.optics]");
    } else {
        for (const char* key : reflectionOnly)
            refuse(key, std::string(key) == "star"   ? "[[nebula.star]]"
                        : std::string(key) == "dust" ? "[nebula.dust]"
                                                     : "[nebula.emission]");
    }
}

bool givenIn(const toml::table& nebula, const char* subtable, const char* key)
{
    const toml::table* t = nebula[subtable].as_table();
    return t && t->contains(key);
}

// A generated catalogue nebula takes its seed from its id and its shape from its type wherever
// the scene gives no value of its own (scene/CatalogMorphology.h); a nebula drawn from a file
// or an HII region keeps what it is.
void shapeFromCatalogue(NebulaSettings& nebula, const toml::table& table,
                        const CatalogNebula& found)
{
    if (table.contains("data") || table.contains("hii_region") || table.contains("photograph"))
        return;
    const CatalogMorphology shape = catalogMorphology(found.type);
    GeneratorParams& g = nebula.generator;
    // A scene that shapes the generator itself (any key but seed and resolution) keeps the
    // generator's defaults for the rest: it was tuned against them (the default scene's IC
    // 2118 gives its cavity and shell radii, and a reflection shape would fill its shell).
    static const char* const kShapeKeys[] = {"octaves",       "base_frequency",   "turbulence",
                                             "cavity_radius", "shell_radius",     "shell_thickness",
                                             "shell_density", "emission_strength"};
    bool shapedByScene = false;
    for (const char* key : kShapeKeys)
        shapedByScene = shapedByScene || givenIn(table, "generator", key);
    if (!shapedByScene) {
        const uint32_t seed = g.seed;
        const int resolution = g.resolution;
        g = shape.generator;
        g.seed = seed;
        g.resolution = resolution;
    }
    const bool ownSeed = givenIn(table, "generator", "seed");
    if (!ownSeed) g.seed = catalogSeed(found.name);
    if (!givenIn(table, "dust", "density_scale")) nebula.dust.densityScale = shape.dustDensityScale;
    if (!givenIn(table, "emission", "oiii_strength")) nebula.emission.o3Strength = shape.o3Strength;
    nebula.defaultStar = shape.litByStar;
    nebula.defaultStarOffsetEdges = shape.starOffsetEdges;
    nebula.defaultStarLuminosityLsun = defaultStarLuminosity(nebula.sizePc);
    const std::string article = found.type == NebulaType::Emission ? "an " : "a ";
    nebula.catalogShape =
        std::string(ownSeed ? "the scene's seed" : "seed from the catalogue's name") + ", " +
        (shapedByScene ? "the scene's generator shape"
                       : "the shape of " + article + nebulaTypeName(found.type) + " nebula") +
        ", the light of " + article + nebulaTypeName(found.type) +
        " nebula where the scene gives none";
}

// [nebula.photograph] replaces the volume's other sources and needs the catalogue's row.
void checkPhotographNebula(SceneValidator& validator, const toml::table& table,
                           const std::string& path, const NebulaSettings& nebula)
{
    const toml::node* photograph = table.get("photograph");
    if (!photograph) return;
    if (!table.contains("catalog"))
        validator.report(placeOf(*photograph), joinPath(path, "photograph"),
                         "expected `catalog` with [nebula.photograph] (the photograph is fitted "
                         "at the catalogue's sky position, distance and type), got none");
    for (const char* other : {"data", "hii_region", "generator"}) {
        const toml::node* node = table.get(other);
        if (!node) continue;
        validator.report(
            placeOf(*node), joinPath(path, other),
            std::string("expected no ") +
                (std::string(other) == "data" ? "`data`" : "[nebula." + std::string(other) + "]") +
                " with [nebula.photograph] (the photograph gives the volume), got one");
    }
    if (nebula.opticsModel != OpticsModel::ReflectionEmission)
        validator.report(placeOf(*photograph), joinPath(path, "photograph"),
                         "expected optics_model = \"reflection_emission\" with "
                         "[nebula.photograph] (the fit separates H-alpha, [OIII] and star light "
                         "scattered by dust), got \"" +
                             std::string(opticsModelName(nebula.opticsModel)) + "\"");
}

// A photograph's nebula, as `nebula reconstruct` writes its scene: facing the Sun, the cube
// size_factor times the catalogue's bright core, both lines fitted whatever the type (a
// reflection nebula's photograph is rarely free of H-alpha), the type's dust. Its star, when
// the scene gives none, is chosen at set-up with the fit (scene/PhotographCache.h).
void photographFromCatalogue(NebulaSettings& nebula, const toml::table& table,
                             const CatalogNebula& placed)
{
    PhotographSettings& photo = nebula.photograph;
    photo.entry = placed;
    photo.sizeGiven = table.contains("size_pc");
    if (!photo.sizeGiven) nebula.sizePc = placed.majorSizePc() * photo.sizeFactor;
    if (!table.contains("rotation_deg"))
        nebula.rotationDegrees = rotationFacingTheSun(placed.raDeg, placed.decDeg);
    const CatalogMorphology shape = catalogMorphology(placed.type);
    if (!givenIn(table, "dust", "density_scale")) nebula.dust.densityScale = shape.dustDensityScale;
    if (!givenIn(table, "emission", "halpha_strength")) {
        nebula.emission.haStrength = 1.0;
        nebula.emission.haStrengthDefault = "1: fitted to the photograph's red";
    }
    if (!givenIn(table, "emission", "oiii_strength"))
        nebula.emission.o3Strength = std::max(shape.o3Strength, 1.0);
    nebula.defaultStar = false;  // set-up gives it the fitted star, or none
    nebula.catalogShape = "reconstructed from its photograph at set-up (cached)";
}

// The nebula's place (position, sky or catalogue), its catalogue type and size, and the
// defaults that depend on them.
void resolveNebula(SceneValidator& validator, const toml::table& root, const toml::table& table,
                   size_t index)
{
    NebulaSettings& nebula = validator.scene().nebulae[index];
    const std::string path = "nebula[" + std::to_string(index) + "]";
    const bool hasName = table.contains("name");
    const bool hasCatalog = table.contains("catalog");
    if (!hasName && !hasCatalog)
        validator.report(placeOf(table), path, "missing required key 'name' in [[nebula]]");

    checkOpticsTables(validator, table, path, nebula.opticsModel);
    checkPhotographNebula(validator, table, path, nebula);
    const toml::table* emission = table["emission"].as_table();
    nebula.emission.haStrengthDefault =
        emission && emission->contains("halpha_strength") ? "" : "1: the default";
    if (const auto data = table.find("data"); data != table.end()) {
        const Place at = placeOf(data->first, data->second);
        nebula.dataLocation =
            SceneError{validator.scene().sourcePath, at.line, at.column, path + ".data", ""}
                .format();
        nebula.dataLocation.resize(nebula.dataLocation.size() - 2);  // format() ends in ": "
    }

    glm::dvec3 position{0.0};
    bool onSky = false;
    if (!validator.resolveSky(
            table, path, nebula.sky,
            {{"position"}, {"catalog"}, {"ra", "dec"}, {"galactic_l_deg", "galactic_b_deg"}},
            position, onSky))
        return;
    if (onSky) nebula.position = position;
    if (!hasCatalog || nebula.catalog.empty()) return;  // an empty one is reported already

    const CatalogNebula* found =
        validator.findInCatalog(root, table, "catalog", nebula.catalog, joinPath(path, "catalog"));
    if (!found) return;
    nebula.catalogType = nebulaTypeName(found->type);
    if (!nebula.emission.haStrengthDefault.empty() &&
        (found->type == NebulaType::Reflection || found->type == NebulaType::Dark)) {
        nebula.emission.haStrength = 0.0;
        nebula.emission.haStrengthDefault = std::string("0: the catalogue's ") +
                                            nebulaTypeName(found->type) +
                                            " nebula has no ionised gas";
    }
    CatalogNebula placed = *found;
    if (nebula.sky.distancePc) placed.distancePc = *nebula.sky.distancePc;  // an override
    nebula.position = placed.positionPc();
    // The cube's edge spans the major axis so that the whole nebula fits inside it.
    if (!table.contains("size_pc")) nebula.sizePc = placed.majorSizePc();
    // A distance_pc override can still shrink a valid row's size to nothing.
    if (!(nebula.sizePc >= kMinNebulaSizePc) || !std::isfinite(nebula.sizePc))
        validator.report(placeOf(*table.get("catalog")), joinPath(path, "catalog"),
                         "the nebula is " + formatNumber(nebula.sizePc) +
                             " pc across at this distance; expected a finite size >= 1e-06 pc");
    if (!hasName) {
        nebula.name = found->name;
        validator.noteNebulaName(nebula.name, placeOf(*table.get("catalog")), index);
    }
    if (nebula.photograph.present) photographFromCatalogue(nebula, table, placed);
    shapeFromCatalogue(nebula, table, *found);
}

void resolveNebulae(SceneValidator& validator, const toml::table& root)
{
    if (const toml::array* nebulae = root["nebula"].as_array()) {
        for (size_t i = 0; i < nebulae->size() && i < validator.scene().nebulae.size(); ++i) {
            const toml::table* table = nebulae->get(i)->as_table();
            if (table) resolveNebula(validator, root, *table, i);
        }
    }
    // After every placement: a nebula named by its catalogue entry gets its name there.
    validator.checkUniqueNebulaNames();
}

}  // namespace

std::vector<SectionLoader> nebulaSectionLoaders()
{
    SectionLoader nebula(SchemaSection::Nebula);
    nebula.resolve = resolveNebulae;

    SectionLoader star(SchemaSection::NebulaStar);
    // As [[star]]: the keys store into stars.back().
    star.beginTable = [](Scene&, NebulaSettings& nebula) { nebula.stars.emplace_back(); };
    star.afterElement = [](SceneValidator& validator, const toml::node& element,
                           const std::string& elementPath, size_t index, size_t count) {
        if (index == size_t(kMaxIlluminatingStars))
            validator.report(placeOf(element), elementPath,
                             "expected at most " + std::to_string(kMaxIlluminatingStars) +
                                 " [[nebula.star]] per nebula, got " + std::to_string(count));
    };

    // After every nebula is placed: catalogue stars need the cube they light.
    star.resolve = resolveCatalogStars;

    SectionLoader hiiRegion(SchemaSection::HiiRegion);
    hiiRegion.beginTable = [](Scene&, NebulaSettings& nebula) { nebula.hiiRegion.present = true; };
    SectionLoader photograph(SchemaSection::Photograph);
    photograph.beginTable = [](Scene&, NebulaSettings& nebula) {
        nebula.photograph.present = true;
    };
    return {nebula, star, hiiRegion, photograph};
}

}  // namespace nebula
