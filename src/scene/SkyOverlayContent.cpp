#include "scene/SkyOverlayContent.h"

#include <filesystem>
#include <glm/geometric.hpp>
#include <map>

#include "data/SkyCulture.h"
#include "physics/photometry_stars.h"
#include "scene/ScenePaths.h"
#include "scene/SceneStarCatalog.h"
#include "scene/SceneText.h"

namespace nebula {
namespace {

constexpr const char* kDefaultSkyCulture = "catalogs/stellarium/skycultures/western";

}  // namespace

std::string findSkyCulture(const Scene& scene, std::string& error)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!scene.overlay.skyCulture.empty()) {
        const std::string path = resolveScenePath(scene, scene.overlay.skyCulture);
        if (fs::is_directory(path, ec)) return path;
        error = "overlay.sky_culture: expected an existing folder, got " +
                quoteForMessage(scene.overlay.skyCulture) + " (looked for " +
                quoteForMessage(path, 200) + ")";
        return "";
    }
    const std::string found =
        findInFolderOrAbove(scene.baseDirectory, kDefaultSkyCulture, PathKind::Folder);
    if (!found.empty()) return found;
    error = std::string("overlay: no sky culture found: expected ") + kDefaultSkyCulture +
            " (tools/fetch-stellarium-data) in " +
            quoteForMessage(searchStart(scene.baseDirectory), 120) +
            " or a folder above it, or [overlay] sky_culture";
    return "";
}

SkyOverlayLoad skyOverlayContent(const Scene& scene)
{
    SkyOverlayLoad r;
    const OverlaySettings& o = scene.overlay;
    r.content.starNamesMagLimit = o.starNamesMagLimit;
    if (o.nebulaNames)
        for (const NebulaSettings& nebula : scene.nebulae)
            r.content.labels.push_back(
                {OverlayLabelKind::Nebula, nebula.name.empty() ? nebula.catalog : nebula.name,
                 nebula.position, std::numeric_limits<double>::quiet_NaN(), 0.25 * nebula.sizePc});
    const bool needsStars = o.constellations || o.constellationNames || o.starNames;
    if (!needsStars) {
        r.ok = true;
        return r;
    }
    const std::string starPath = sceneStarCatalogPath(scene);
    if (starPath.empty()) {
        r.error = "overlay: constellations and star names need a [stars] catalog";
        return r;
    }
    const std::shared_ptr<const StarCatalogLoad> load = sharedStarCatalog(starPath);
    if (!load->ok) {
        r.error = "stars.catalog: " + load->error;
        return r;
    }
    const std::vector<Star>& stars = load->catalog.stars();

    if (o.starNames)
        for (size_t i = 0; i < stars.size(); ++i) {
            if (stars[i].name.empty()) continue;
            // Named while bright enough from the camera (SkyOverlay), so not cut at mag_limit;
            // a hidden placed star is not named.
            const DrawnCatalogStar d = drawnCatalogStar(scene, stars[i], i);
            if ((!d.placed || d.drawn) && std::isfinite(d.absMag))
                r.content.labels.push_back(
                    {OverlayLabelKind::Star, stars[i].name, d.positionPc, d.absMag});
        }
    if (!o.constellations && !o.constellationNames) {
        r.ok = true;
        return r;
    }
    std::string error;
    const std::string culturePath = findSkyCulture(scene, error);
    if (culturePath.empty()) {
        r.error = error;
        return r;
    }
    const SkyCultureLoad culture = loadSkyCulture(culturePath);
    if (!culture.ok) {
        r.error = "overlay.sky_culture: " + culture.error;
        return r;
    }
    std::map<int, size_t> byHip;
    for (size_t i = 0; i < stars.size(); ++i)
        if (stars[i].hip > 0) byHip.emplace(stars[i].hip, i);
    if (byHip.empty()) {
        r.error =
            "overlay: constellations need a star catalogue with Hipparcos numbers (the "
            "Stellarium catalogue, catalogs/stellarium/stars); " +
            quoteForMessage(starPath, 200) + " has none";
        return r;
    }
    for (const Constellation& c : culture.culture.constellations) {
        glm::dvec3 sum(0.0);
        int count = 0;
        for (const auto& [ha, hb] : c.segments) {
            const auto a = byHip.find(ha), b = byHip.find(hb);
            if (a == byHip.end() || b == byHip.end()) continue;  // fainter than the catalogue
            // Where the stars are drawn (or would be: a figure's faint end may be past mag_limit).
            const DrawnCatalogStar da = drawnCatalogStar(scene, stars[a->second], a->second);
            const DrawnCatalogStar db = drawnCatalogStar(scene, stars[b->second], b->second);
            if (o.constellations) r.content.segments.push_back({da.positionPc, db.positionPc});
            sum += da.positionPc + db.positionPc;
            count += 2;
        }
        if (o.constellationNames && count > 0)
            r.content.labels.push_back({OverlayLabelKind::Constellation,
                                        c.name.empty() ? c.abbreviation : c.name,
                                        sum / double(count)});
    }
    r.ok = true;
    return r;
}

}  // namespace nebula
