#include "scene/SceneSaving.h"

#include <filesystem>
#include <functional>

#include "data/InputError.h"
#include "physics/tone_mapping.h"
#include "scene/SceneSchema.h"
#include "scene/TomlText.h"

namespace nebula {

namespace {

namespace fs = std::filesystem;

toml::array vec3Array(const glm::dvec3& v)
{
    toml::array a;
    a.push_back(v.x);
    a.push_back(v.y);
    a.push_back(v.z);
    return a;
}

// The table at `key` of `parent`, made when absent.
toml::table& tableAt(toml::table& parent, const char* key)
{
    if (toml::table* existing = parent[key].as_table()) return *existing;
    parent.insert_or_assign(key, toml::table{});
    return *parent[key].as_table();
}

void setNumber(toml::table& table, const char* key, double was, double now)
{
    if (was != now) table.insert_or_assign(key, now);
}

void setVec3(toml::table& table, const char* key, const glm::dvec3& was, const glm::dvec3& now)
{
    if (was != now) table.insert_or_assign(key, vec3Array(now));
}

void saveRender(toml::table& root, const RenderSettings& was, const RenderSettings& now)
{
    toml::table& render = tableAt(root, "render");
    setNumber(render, "exposure", was.exposure, now.exposure);
    if (was.toneMap != now.toneMap)
        render.insert_or_assign("tone_map", std::string(toneMapName(now.toneMap)));
    setNumber(render, "opacity", was.opacity, now.opacity);
    setNumber(render, "resolution_scale", was.resolutionScale, now.resolutionScale);
    setVec3(render, "band_exposure", was.bandExposure, now.bandExposure);
    if (was.histogramNormalization != now.histogramNormalization)
        render.insert_or_assign(
            "histogram_normalization",
            std::string(histogramNormalizationName(now.histogramNormalization)));
    setNumber(render, "histogram_low_percentile", was.histogramLowPercentile,
              now.histogramLowPercentile);
    setNumber(render, "histogram_high_percentile", was.histogramHighPercentile,
              now.histogramHighPercentile);
    if (was.histogramOverlay != now.histogramOverlay)
        render.insert_or_assign("histogram_overlay", now.histogramOverlay);
    if (was.steps != now.steps) render.insert_or_assign("steps", int64_t(now.steps));
    if (was.width != now.width) render.insert_or_assign("width", int64_t(now.width));
    if (was.height != now.height) render.insert_or_assign("height", int64_t(now.height));
}

void saveLod(toml::table& root, const LodSettings& was, const LodSettings& now)
{
    if (!now.present) return;
    toml::table& lod = tableAt(root, "lod");
    setNumber(lod, "impostor_below_px", was.impostorBelowPx, now.impostorBelowPx);
    setNumber(lod, "fade_px", was.fadePx, now.fadePx);
    if (was.impostorSize != now.impostorSize)
        lod.insert_or_assign("impostor_size", int64_t(now.impostorSize));
    setNumber(lod, "refresh_angle_deg", was.refreshAngleDeg, now.refreshAngleDeg);
    if (was.refreshesPerFrame != now.refreshesPerFrame)
        lod.insert_or_assign("refreshes_per_frame", int64_t(now.refreshesPerFrame));
    setNumber(lod, "full_resolution_budget_mib", was.fullResolutionBudgetMib,
              now.fullResolutionBudgetMib);
}

// The window's camera, still: the sky placement keys and look_at_catalog would replace
// position and look_at, a flight or an orbit would move it.
void saveCamera(toml::table& root, const SavedView& view)
{
    toml::table& camera = tableAt(root, "camera");
    for (const char* key :
         {"ra", "dec", "galactic_l_deg", "galactic_b_deg", "distance_pc", "look_at_catalog"})
        camera.erase(key);
    camera.insert_or_assign("position", vec3Array(view.pose.eye));
    camera.insert_or_assign("look_at", vec3Array(view.pose.lookAt));
    camera.insert_or_assign("up", vec3Array(view.pose.up));
    camera.insert_or_assign("fov_deg", view.fovDegrees);
    root.erase("flight");
    if (toml::table* animation = root["animation"].as_table()) animation->erase("orbit_deg");
}

void saveNebula(toml::table& entry, const NebulaSettings& was, const NebulaSettings& now)
{
    const DustSettings &d0 = was.dust, &d1 = now.dust;
    if (d0.densityScale != d1.densityScale || d0.albedo != d1.albedo || d0.g != d1.g ||
        d0.R_V != d1.R_V || d0.multipleScattering != d1.multipleScattering) {
        toml::table& dust = tableAt(entry, "dust");
        setNumber(dust, "density_scale", d0.densityScale, d1.densityScale);
        setNumber(dust, "albedo", d0.albedo, d1.albedo);
        if (d0.g != d1.g) {
            dust.insert_or_assign("g", d1.g);
            dust.erase("g_per_band");  // one g for every band now
        }
        setNumber(dust, "r_v", d0.R_V, d1.R_V);
        if (d0.multipleScattering != d1.multipleScattering)
            dust.insert_or_assign("multiple_scattering", d1.multipleScattering);
    }
    const EmissionLineSettings &e0 = was.emission, &e1 = now.emission;
    if (e0.haStrength != e1.haStrength || e0.o3Strength != e1.o3Strength ||
        e0.haColor != e1.haColor || e0.o3Color != e1.o3Color) {
        toml::table& emission = tableAt(entry, "emission");
        setNumber(emission, "halpha_strength", e0.haStrength, e1.haStrength);
        setNumber(emission, "oiii_strength", e0.o3Strength, e1.o3Strength);
        setVec3(emission, "halpha_color", e0.haColor, e1.haColor);
        setVec3(emission, "oiii_color", e0.o3Color, e1.o3Color);
    }
    setVec3(entry, "band_exposure", was.bandExposure, now.bandExposure);
    if (was.stars.empty() && !now.stars.empty() && !entry.contains("star")) {
        // The default star, edited: written whole, as the [[nebula.star]] it has become.
        toml::array written;
        for (const NebulaStarSettings& star : now.stars) {
            toml::table t;
            if (!star.name.empty()) t.insert_or_assign("name", star.name);
            t.insert_or_assign("offset_pc", vec3Array(star.offsetPc));
            t.insert_or_assign("luminosity_lsun", star.luminosityLsun);
            t.insert_or_assign("temperature_k", star.temperatureK);
            if (!star.visible) t.insert_or_assign("visible", false);
            written.push_back(std::move(t));
        }
        entry.insert_or_assign("star", std::move(written));
    }
    toml::array* stars = entry["star"].as_array();
    for (size_t j = 0; stars && j < now.stars.size() && j < was.stars.size() && j < stars->size();
         ++j) {
        toml::table* star = (*stars)[j].as_table();
        if (!star) continue;
        const NebulaStarSettings &s0 = was.stars[j], &s1 = now.stars[j];
        setNumber(*star, "luminosity_lsun", s0.luminosityLsun, s1.luminosityLsun);
        setNumber(*star, "temperature_k", s0.temperatureK, s1.temperatureK);
        setVec3(*star, "offset_pc", s0.offsetPc, s1.offsetPc);
    }
}

// Calls `visit` with every table the section path names ("nebula.photograph": each [[nebula]]'s
// [nebula.photograph]).
void forEachTable(toml::table& table, const std::string& path,
                  const std::function<void(toml::table&)>& visit)
{
    if (path.empty()) return visit(table);
    const size_t dot = path.find('.');
    const std::string head = path.substr(0, dot),
                      rest = dot == std::string::npos ? "" : path.substr(dot + 1);
    toml::node* node = table.get(head);
    if (!node) return;
    if (toml::table* sub = node->as_table()) return forEachTable(*sub, rest, visit);
    if (toml::array* array = node->as_array())
        for (toml::node& element : *array)
            if (toml::table* sub = element.as_table()) forEachTable(*sub, rest, visit);
}

// Relative paths resolve against the file's folder: saved elsewhere, they are made absolute.
void absolutePaths(toml::table& root, const std::string& baseDirectory)
{
    for (const SchemaKey& key : sceneSchemaKeys()) {
        if (key.unit != "path") continue;
        forEachTable(root, schemaSectionPath(key.section), [&](toml::table& table) {
            toml::node* node = table.get(key.name);
            const std::string* text =
                node && node->is_string() ? &node->as_string()->get() : nullptr;
            if (!text || text->empty() || fs::path(*text).is_absolute()) return;
            table.insert_or_assign(
                key.name,
                (fs::absolute(fs::path(baseDirectory)) / *text).lexically_normal().string());
        });
    }
}

bool sameFolder(const std::string& a, const std::string& b)
{
    std::error_code ec;
    const bool same =
        fs::equivalent(fs::path(a.empty() ? "." : a), fs::path(b.empty() ? "." : b), ec);
    return !ec && same;
}

}  // namespace

std::string savedSceneText(const std::string& sourceText, const Scene& original,
                           const Scene& edited, const SavedView& view,
                           const std::string& targetFolder)
{
    toml::table root;
    try {
        root = toml::parse(std::string_view(sourceText), std::string_view(original.sourcePath));
    } catch (const toml::parse_error& e) {
        throw InputError(original.sourcePath + ": no longer TOML: " + std::string(e.description()));
    }
    saveRender(root, original.render, edited.render);
    saveCamera(root, view);
    saveLod(root, original.lod, edited.lod);
    if (toml::array* nebulae = root["nebula"].as_array())
        for (size_t i = 0;
             i < nebulae->size() && i < original.nebulae.size() && i < edited.nebulae.size(); ++i)
            if (toml::table* entry = (*nebulae)[i].as_table())
                saveNebula(*entry, original.nebulae[i], edited.nebulae[i]);
    if (!sameFolder(original.baseDirectory, targetFolder))
        absolutePaths(root, original.baseDirectory);
    std::string header = "# Saved by nebula view from " + original.sourcePath + ".\n";
    if (!view.note.empty()) header += "# " + view.note + "\n";
    return header + tomlText(root);
}

}  // namespace nebula
