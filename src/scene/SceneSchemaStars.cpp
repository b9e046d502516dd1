// What is drawn behind and among the nebulae: [stars] (a catalogue), [[star]] (stars given in the
// scene), [milky_way] (the panorama), and [catalogs] (the files names are looked up in).

#include <filesystem>

#include "scene/MilkyWayImagePath.h"
#include "scene/ScenePaths.h"
#include "scene/SceneSchemaTable.h"
#include "scene/SceneText.h"

namespace nebula {

template <>
struct SchemaPart<StarFieldSettings> {
    static constexpr SchemaSection section = SchemaSection::Stars;
    static StarFieldSettings& of(Scene& scene, NebulaSettings&) { return scene.stars; }
};

// The loader appends the [[star]] before reading its table.
template <>
struct SchemaPart<StarSettings> {
    static constexpr SchemaSection section = SchemaSection::Star;
    static StarSettings& of(Scene& scene, NebulaSettings&) { return scene.starList.back(); }
};

template <>
struct SchemaPart<MilkyWaySettings> {
    static constexpr SchemaSection section = SchemaSection::MilkyWay;
    static MilkyWaySettings& of(Scene& scene, NebulaSettings&) { return scene.milkyWay; }
};

template <>
struct SchemaPart<OverlaySettings> {
    static constexpr SchemaSection section = SchemaSection::Overlay;
    static OverlaySettings& of(Scene& scene, NebulaSettings&) { return scene.overlay; }
};

template <>
struct SchemaPart<CatalogSettings> {
    static constexpr SchemaSection section = SchemaSection::Catalogs;
    static CatalogSettings& of(Scene& scene, NebulaSettings&) { return scene.catalogs; }
};

void addStarKeys(KeyTable& t)
{
    using T = SchemaType;
    t.add(&StarFieldSettings::catalog, "catalog", T::String, "path",
          "star catalogue (a folder of Stellarium's catalogues such as catalogs/stellarium/stars, "
          "KStars stars.dat, the CSV format of catalogs/stars/README.md, or a star octree "
          "written by `nebula stars octree` or `nebula stars galaxy`, streamed from disk, whose "
          "named stars are looked up as a flat catalogue's: docs/stars-octree.md), relative to "
          "the scene file's folder; \"\" draws only the [[star]] entries");
    between(t.add(&StarFieldSettings::magLimit, "mag_limit", T::Number, "mag",
                  "catalogue stars fainter than this apparent V magnitude (seen from the Sun) "
                  "are left out; for a star octree, seen from the camera; at the field of view "
                  "mag_limit_fov_deg, deeper in a narrower one"),
            -30, 30);
    between(t.add(&StarFieldSettings::magLimitFovDeg, "mag_limit_fov_deg", T::Number, "deg",
                  "mag_limit holds at this vertical field of view and deepens by "
                  "5 log10(mag_limit_fov_deg / fov) as a perspective view's field narrows "
                  "(shallower as it widens; a flight's zoom moves it frame by frame), as "
                  "Stellarium's does: a star at the limit keeps its brightness on screen, since a "
                  "sprite's radiance is its flux over the pixel's solid angle. A dome, 360 or "
                  "orthographic view keeps mag_limit; 0 keeps it whatever the field"),
            0, 360);
    between(t.add(&StarFieldSettings::brightness, "brightness", T::Number, "stops",
                  "every star's flux (catalogue and [[star]]) is scaled by 2^brightness"),
            -20, 20);
    between(t.add(&StarFieldSettings::memoryBudgetMib, "memory_budget_mib", T::Number, "MiB",
                  "a star octree's nodes held at once (80 bytes a star: its vertex arrays in "
                  "memory and on the GPU); the brightest nodes the camera needs are kept, the "
                  "least recently needed dropped; flat catalogues ignore it"),
            0.01, 1048576);
    t.add(&StarFieldSettings::cullToView, "cull_to_view", T::Bool, "",
          "a star octree's nodes wholly outside the frame's view (a cone about the view "
          "direction: a perspective view's half diagonal, a dome's half field, widened by the "
          "largest sprite and 2 degrees) are neither read nor drawn; false: every node the "
          "limit admits, whatever the direction (a 360 or orthographic view never culls)");
    t.add(&StarFieldSettings::enabled, "enabled", T::Bool, "",
          "false hides the catalogue and every [[star]]");
    t.add(&StarFieldSettings::bloom, "bloom", T::Bool, "",
          "a planetarium's look: stars brighter than V = 3 (on screen, after `brightness`) get a "
          "wider halo, growing as the fourth root of their flux, so Sirius looks bigger than "
          "Rigel and Rigel than a V = 3 star; every star's flux in the HDR (EXR) image is "
          "unchanged");
    between(t.add(&StarFieldSettings::epoch, "epoch", T::Number, "Julian year",
                  "the date the sky is drawn at: each catalogue star with a proper motion (a "
                  "flat catalogue's or a star octree's) is moved from J2000.0 along its straight "
                  "line through space (its radial velocity where known, else 0, as the "
                  "catalogues give none; physics/proper_motion.h); members of nebulae and the "
                  "stars [[nebula.star]] names stay at their J2000 directions"),
            -100000, 100000);

    t.add(&StarSettings::name, "name", T::String, "", "names the star in messages");
    SchemaKey& starPosition =
        t.add(&StarSettings::position, "position", T::Vec3, "pc", "position of the star");
    starPosition.required = true;
    starPosition.defaultValue.reset();
    SchemaKey& absMag = between(t.add(&StarSettings::absMag, "abs_mag", T::Number, "mag",
                                      "absolute V magnitude (the Sun: 4.83)"),
                                -30, 30);
    absMag.required = true;
    absMag.defaultValue.reset();
    between(t.add(&StarSettings::bv, "bv", T::Number, "mag",
                  "B-V colour index; sets the colour through a blackbody"),
            kBvMin, kBvMax);
}

void addMilkyWayKeys(KeyTable& t)
{
    using T = SchemaType;
    t.add(&MilkyWaySettings::image, "image", T::String, "path",
          "all-sky panorama (PNG or JPEG), equatorial equirectangular: column 0 at RA 90 deg, "
          "RA falling to the right, top row at Dec +90 (Stellarium's milkyway.png; "
          "catalogs/sky/README.md); relative to the scene file's folder; \"\" uses "
          "catalogs/sky/milkyway.png (tools/fetch-milky-way) from the scene file's folder or a "
          "folder above it");
    between(t.add(&MilkyWaySettings::brightness, "brightness", T::Number, "stops",
                  "the image's linear radiance (sRGB decoded) is scaled by 2^brightness; the "
                  "default is a dim night sky under exposures near 0"),
            -30, 10);
    t.add(&MilkyWaySettings::enabled, "enabled", T::Bool, "", "false draws no background");
}

void addOverlayKeys(KeyTable& t)
{
    using T = SchemaType;
    t.add(&OverlaySettings::constellations, "constellations", T::Bool, "",
          "draw the sky culture's constellation figures, lines between the [stars] catalogue's "
          "stars where they are drawn (needs Hipparcos numbers: the Stellarium catalogue)");
    t.add(&OverlaySettings::constellationNames, "constellation_names", T::Bool, "",
          "name each figure at the mean direction of its stars");
    t.add(&OverlaySettings::starNames, "star_names", T::Bool, "",
          "name the catalogue's named stars brighter than `star_names_mag_limit`");
    between(t.add(&OverlaySettings::starNamesMagLimit, "star_names_mag_limit", T::Number, "mag",
                  "apparent V, seen from the camera, of the faintest star named"),
            -30, 30);
    t.add(&OverlaySettings::nebulaNames, "nebula_names", T::Bool, "",
          "name the scene's nebulae at their centres");
    t.add(&OverlaySettings::skyCulture, "sky_culture", T::String, "path",
          "folder of Stellarium's sky-culture files (constellationship.fab, "
          "constellation_names.eng.fab, star_names.fab), relative to the scene file's folder; "
          "\"\" uses catalogs/stellarium/skycultures/western (tools/fetch-stellarium-data) from "
          "the scene file's folder or a folder above it");
}

void addCatalogKeys(KeyTable& t)
{
    using T = SchemaType;
    t.add(&CatalogSettings::nebulae, "nebulae", T::String, "path",
          "nebula catalogue (CSV, see catalogs/README.md), relative to the scene file's folder; "
          "\"\" looks for catalogs/nebulae.csv in the scene file's folder and then in each "
          "folder above it");
}

void addStarRules(std::vector<SchemaRule>& rules)
{
    rules.push_back({SchemaSection::Stars,
                     {"catalog"},
                     "`catalog`, when not empty, names an existing file (relative paths from "
                     "the scene file's folder)",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const std::string& catalog = scene.stars.catalog;
                         if (catalog.empty()) return {};
                         const std::string path = resolveScenePath(scene, catalog);
                         std::error_code ec;
                         if (std::filesystem::is_regular_file(path, ec) ||
                             std::filesystem::is_directory(path, ec))
                             return {};
                         return "expected an existing star catalogue file (or a folder of "
                                "Stellarium catalogues), got " +
                                quoteForMessage(catalog) + " (looked for " + quoteForMessage(path) +
                                ")";
                     }});
}

void addMilkyWayRules(std::vector<SchemaRule>& rules)
{
    rules.push_back({SchemaSection::MilkyWay,
                     {"image", "enabled"},
                     "`image` names an existing file (relative paths from the scene file's "
                     "folder; when \"\", catalogs/sky/milkyway.png is found in the scene file's "
                     "folder or a folder above it)",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         if (!scene.milkyWay.enabled) return {};
                         return findMilkyWayImage(scene).error;
                     }});
}

}  // namespace nebula
