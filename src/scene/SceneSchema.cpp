// The registry of the scene schema: every table in the order the reference lists them, and the
// order in which the section files (SceneSchemaTable.h) add their keys and rules. That order is
// part of the behaviour: a misplaced key's "it belongs in [...]" names the first section, in key
// order, that has a key of its name, and within a section the reference and the rules follow it.

#include "scene/SceneSchema.h"

#include <stdexcept>

#include "scene/SceneSchemaTable.h"

namespace nebula {

namespace {

std::vector<SchemaKey> makeKeys()
{
    using T = SchemaType;
    KeyTable t;

    // The format key has no struct member: it only gates which files this build accepts.
    SchemaKey format;
    format.section = SchemaSection::Top;
    format.name = "format";
    format.type = T::Int;
    format.min = SchemaBound{double(kSceneFormat), false};
    format.max = SchemaBound{double(kSceneFormat), false};
    format.expectationOverride = std::to_string(kSceneFormat) + " (this build reads scene format " +
                                 std::to_string(kSceneFormat) + ")";
    format.description = "scene file format version; optional, this build reads format " +
                         std::to_string(kSceneFormat);
    format.defaultValue = int64_t{kSceneFormat};
    format.store = [](Scene&, NebulaSettings&, const SchemaValue&) {};
    t.addUnbound(std::move(format));

    addRenderKeys(t);
    addCameraKeys(t);
    addAnimationKeys(t);
    addClockKeys(t);
    addNebulaKeys(t);
    addReflectionKeys(t);
    addStarKeys(t);
    addMilkyWayKeys(t);
    addLodKeys(t);
    addHiiRegionKeys(t);
    addPhotographKeys(t);
    addCatalogKeys(t);
    addOverlayKeys(t);
    // Last: a misplaced key's "it belongs in [...]" keeps naming the sections it always did.
    addFlightKeys(t);

    std::vector<SchemaKey> keys = t.take();
    for (SchemaKey& key : keys) {
        // Colours are radiances or ratios: never negative.
        if (key.type == T::Colour && !key.min) key.min = SchemaBound{0.0, false};
    }
    return keys;
}

std::vector<SchemaRule> makeRules()
{
    std::vector<SchemaRule> rules;
    addCameraRules(rules);
    addRenderRules(rules);
    addClockRules(rules);
    addHiiRegionRules(rules);
    addNebulaRules(rules);
    addStarRules(rules);
    addMilkyWayRules(rules);
    return rules;
}

}  // namespace

const std::vector<SchemaSectionInfo>& sceneSchemaSections()
{
    using S = SchemaSection;
    static const std::vector<SchemaSectionInfo> sections = {
        {S::Top, S::Top, "", "top level", false, true, "keys outside any table"},
        {S::Render, S::Top, "render", "[render]", false, false, "the image and how it is made"},
        {S::Camera, S::Top, "camera", "[camera]", false, true,
         "where the camera is and where it looks; required (it may be empty)"},
        {S::Animation, S::Top, "animation", "[animation]", false, false,
         "frames of a camera orbit"},
        {S::Clock, S::Top, "clock", "[clock]", false, false,
         "the scene clock of time-evolving nebulae (files with several time steps): nebula "
         "time in Myr as start_myr + rate_myr_per_s * (frame / frames_per_second), kept in the "
         "range played; between two time steps a nebula is blended linearly (thesis eq. 3.2); "
         "without this table the clock stands at the earliest time step"},
        {S::Nebula, S::Top, "nebula", "[[nebula]]", true, false,
         "one table per nebula, zero or more; a procedural volume placed in the scene"},
        {S::Generator, S::Nebula, "generator", "[nebula.generator]", false, false,
         "parameters of the procedural nebula generator"},
        {S::Optics, S::Nebula, "optics", "[nebula.optics]", false, false,
         "optics of the emission_absorption model (`optics_model`)"},
        {S::Dust, S::Nebula, "dust", "[nebula.dust]", false, false,
         "dust of the reflection_emission model: how it scatters and dims star light"},
        {S::Emission, S::Nebula, "emission", "[nebula.emission]", false, false,
         "ionised-gas lines of the reflection_emission model"},
        {S::NebulaStar, S::Nebula, "star", "[[nebula.star]]", true, false,
         "stars that light the nebula (reflection_emission), at most 4; a generated nebula "
         "with none is lit by one star of 20000 K and 10^4 L_sun at its centre"},
        {S::Stars, S::Top, "stars", "[stars]", false, false,
         "the star catalogue, drawn as point sprites dimmed and reddened by the nebulae in "
         "front of each star"},
        {S::Catalogs, S::Top, "catalogs", "[catalogs]", false, false,
         "catalogue files that names in the scene (`catalog`, `look_at_catalog`) are looked "
         "up in"},
        {S::MilkyWay, S::Top, "milky_way", "[milky_way]", false, false,
         "an all-sky Milky Way panorama drawn dim behind everything, as HDR radiance that the "
         "nebulae in front dim and redden"},
        {S::Lod, S::Top, "lod", "[lod]", false, false,
         "level of detail: small nebulae are drawn as impostors (a small HDR image of a coarse "
         "level with its per-band transmittance, on a camera-facing quad), re-made as the camera "
         "moves; without this table every nebula is ray-cast in full"},
        {S::HiiRegion, S::Nebula, "hii_region", "[nebula.hii_region]", false, false,
         "the nebula is a time-evolving HII region (an ionisation front expanding in a turbulent "
         "cloud, `nebula gen --time-steps`), generated from these once, cached as a nebula file, "
         "and played on the [clock] like `data`; its size is the nebula's `size_pc`"},
        {S::Photograph, S::Nebula, "photograph", "[nebula.photograph]", false, false,
         "the nebula is reconstructed from its photograph (Stellarium's deep-sky images, "
         "tools/fetch-stellarium-data) as `nebula reconstruct` does, once at set-up, and cached "
         "as a nebula file; seen from the Sun at exposure 0 with the linear tone curve its "
         "render gives the photograph back (docs/reconstruction.md). It needs `catalog` (the "
         "sky position, distance and type); `rotation_deg` defaults to facing the Sun, north "
         "up; `size_pc` to `size_factor` times the catalogue's major axis, at most the "
         "photograph's field; without [[nebula.star]], a nebula its type has a star for is lit "
         "by the invented star `nebula reconstruct` gives it, as bright as the fit found best"},
        {S::Overlay, S::Top, "overlay", "[overlay]", false, false,
         "constellation figures and names of stars, nebulae and constellations drawn over the "
         "display image after tone mapping, so they never touch the HDR (EXR) radiance; seen "
         "from afar the figures join the same stars in 3D and stop being constellations"},
        {S::Star, S::Top, "star", "[[star]]", true, false,
         "one table per star given directly in the scene, zero or more (drawn whether or not "
         "[stars] names a catalogue)"},
        {S::Flight, S::Top, "flight", "[flight]", false, false,
         "a scripted camera flight replacing the [animation] orbit: [[flight.key]]s (at least 2) "
         "or a per-frame camera_file; [animation] frames defaults to the flight's length "
         "(its last key's time * frames_per_second + 1)"},
        {S::FlightKey, S::Flight, "key", "[[flight.key]]", true, false,
         "one camera key of the flight: when (time_s), where (position, on the sky, or near a "
         "named nebula or star), where it looks, and how the camera travels on to the next key "
         "(segment, ease)"},
    };
    return sections;
}

const std::vector<SchemaKey>& sceneSchemaKeys()
{
    static const std::vector<SchemaKey> keys = makeKeys();
    return keys;
}

const std::vector<SchemaRule>& sceneSchemaRules()
{
    static const std::vector<SchemaRule> rules = makeRules();
    return rules;
}

const SchemaSectionInfo& schemaSectionInfo(SchemaSection section)
{
    for (const SchemaSectionInfo& info : sceneSchemaSections())
        if (info.section == section) return info;
    throw std::logic_error("schemaSectionInfo: section missing from the schema table");
}

std::string schemaSectionPath(SchemaSection section)
{
    const SchemaSectionInfo& info = schemaSectionInfo(section);
    if (section == SchemaSection::Top) return {};
    const std::string parent = schemaSectionPath(info.parent);
    return parent.empty() ? info.name : parent + "." + info.name;
}

}  // namespace nebula
