#include "scene/PhotoNebula.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "data/InputError.h"
#include "data/PhotoStarRemoval.h"
#include "data/PngImage.h"
#include "data/ScatteringTableCache.h"
#include "data/StarCatalog.h"
#include "physics/constants.h"
#include "physics/coordinates.h"
#include "physics/extinction.h"
#include "scene/CatalogMorphology.h"
#include "scene/NebulaOptics.h"
#include "scene/NebulaPlacement.h"

namespace nebula {

namespace {

std::string number(double v)
{
    std::ostringstream s;
    s << std::setprecision(10) << v;
    return s.str();
}

std::string percent(double fraction) { return number(std::round(fraction * 1000.0) / 10.0); }

std::string errorText(const glm::dvec3& e)
{
    return "R " + percent(e.x) + " %, G " + percent(e.y) + " %, B " + percent(e.z) + " %";
}

}  // namespace

const Photograph& choosePhotograph(const PhotoNebulaInputs& in, const NebulaPhotographs& set,
                                   const std::function<void(const std::string&)>& log)
{
    if (!in.image.empty()) {
        const Photograph* named = set.find(in.image);
        if (!named) throw InputError(in.photographsPath + ": no photograph " + in.image);
        return *named;
    }
    const NebulaPhotographMatch match = photographsOf(in.nebula, set, textureMappings(set));
    if (match.photographs.empty())
        throw InputError("no photograph of " + in.nebula.name + " in " + in.photographsPath);
    const Photograph& p = set.photographs[match.photographs.front()];
    if (log)
        log("photograph " + p.imageFile + " (" + photographMatchKindName(match.kind) +
            "), credit: " + (p.credit.text.empty() ? "-" : p.credit.text));
    return p;
}

namespace {

RgbImage withoutCatalogueStars(const PhotoNebulaInputs& in, const RgbImage& image,
                               const PhotographMapping& mapping, int& removedCount,
                               const std::function<void(const std::string&)>& log)
{
    removedCount = 0;
    if (in.starsPath.empty()) return image;
    const StarCatalogLoad stars = loadStarCatalog(in.starsPath);
    if (!stars.ok) throw InputError(stars.error);
    StarRemovalOptions removal;
    removal.magLimit = in.magLimit;
    removal.maxRadiusPx = in.maxStarRadiusPx;
    StarRemovalReport removed;
    RgbImage out = removeCatalogueStars(image, mapping, stars.catalog.stars(), removal, &removed);
    removedCount = removed.starsMasked;
    log("stars removed: " + std::to_string(removed.starsMasked) + " of V < " + number(in.magLimit) +
        " in the photograph (" + std::to_string(removed.starsRefined) +
        " found as peaks, median offset " + number(std::round(removed.medianOffsetPx * 100) / 100) +
        " px), " + std::to_string(removed.pixelsInpainted) + " pixels inpainted");
    return out;
}

}  // namespace

std::vector<NebulaStarSettings> inventedPhotoStar(const CatalogNebula& nebula, double sizePc,
                                                  double luminosity)
{
    const CatalogMorphology shape = catalogMorphology(nebula.type);
    if (!shape.litByStar) return {};
    NebulaStarSettings star;
    star.name = nebula.name + " illuminating star";
    star.offsetPc = shape.starOffsetEdges * sizePc;
    star.temperatureK = 20000.0;
    star.luminosityLsun = luminosity;
    star.visible = false;
    return {star};
}

std::string PhotoNebulaFit::provenance() const
{
    return imagePath + " (Stellarium's deep-sky photographs; credit: " +
           (photograph.credit.text.empty() ? "-" : photograph.credit.text) +
           (photograph.credit.infoUrl.empty() ? "" : ", " + photograph.credit.infoUrl) +
           "; licence: the stellarium-data copyright file)";
}

PhotoNebulaFit reconstructFromPhotograph(const PhotoNebulaInputs& in)
{
    const auto log = [&](const std::string& line) {
        if (in.log) in.log(line);
    };
    const CatalogNebula& nebula = in.nebula;
    if (!(nebula.distancePc > 0.0) || !std::isfinite(nebula.distancePc))
        throw InputError(nebula.name + ": the catalogue gives no distance to place the photograph");

    const NebulaPhotographsLoad photos = loadNebulaPhotographs(in.photographsPath);
    if (!photos.ok) throw InputError(photos.error);
    PhotoNebulaFit fit;
    fit.photograph = choosePhotograph(in, photos.set, log);
    fit.imagePath = photos.set.imagePath(fit.photograph);
    const RgbImageLoad image = readPngRgb8(fit.imagePath);
    if (!image.ok) throw InputError(image.error);
    PhotographMapping mapping;
    std::string problem;
    if (!mapping.build(fit.photograph, image.image.width, image.image.height, problem))
        throw InputError(in.photographsPath + ": " + fit.photograph.imageFile + ": " + problem);

    // Stars out first (data/PhotoStarRemoval.h): the catalogue says where each one is.
    const RgbImage photo = withoutCatalogueStars(in, image.image, mapping, fit.starsRemoved, log);

    // The cube: given, or the catalogue's major axis (the bright core) times sizeFactor, no
    // wider than the photograph, so its face is covered.
    const double photoPc =
        2.0 * nebula.distancePc * std::tan(0.5 * mapping.extentDeg() * kPi / 180.0);
    fit.sizePc = in.sizePc > 0.0 ? in.sizePc : nebula.majorSizePc() * in.sizeFactor;
    if (in.sizePc <= 0.0 && fit.sizePc > 0.95 * photoPc) fit.sizePc = 0.95 * photoPc;
    if (!(fit.sizePc > 0.0) || !std::isfinite(fit.sizePc))
        throw InputError(nebula.name + ": no usable size (" + number(fit.sizePc) + " pc)");
    fit.rotationDeg = rotationFacingTheSun(nebula.raDeg, nebula.decDeg);
    fit.north = skyBasis(nebula.raDeg, nebula.decDeg).north;
    fit.fieldDeg = 2.0 * std::atan(0.5 * fit.sizePc / nebula.distancePc) * 180.0 / kPi;

    PhotoFieldOptions fieldOptions;
    fieldOptions.size = in.resolution;
    fieldOptions.brightness = in.brightness;
    fieldOptions.edgeFade = in.edgeFade;
    fieldOptions.roundFade = in.roundFade;
    fit.field = photoField(photo, mapping, nebula.raDeg, nebula.decDeg, fit.sizePc,
                           nebula.distancePc, fieldOptions);
    log("field " + number(fit.fieldDeg) + " deg (" + number(fit.sizePc) + " pc at " +
        number(nebula.distancePc) + " pc), " + std::to_string(fit.field.size) + "^2 px, " +
        percent(fit.field.coverage) + " % inside the photograph");
    if (fit.field.coverage < 0.5)
        throw InputError(fit.photograph.imageFile + " covers only " +
                         number(fit.field.coverage * 100.0) + " % of " + nebula.name +
                         "'s field: give a smaller size or another photograph");

    NebulaSettings settings = in.settings;
    settings.sizePc = fit.sizePc;
    settings.defaultStar = false;
    ScatteringTableCache cache(!in.log);
    const auto table = cache.table(settings.dust.albedo, settings.dust.g, "");
    const BandScatteringTable band =
        makeBandScatteringTable(*table, relativeExtinctionRgb(settings.dust.R_V));

    // The stars: the scene's, or the invented one at 1, 10 and 100 times the type's default
    // (it is a free parameter of the look; the fit caps the dust at tau_V = 8, so a star too
    // faint leaves reflection nebulae too dark), keeping the best.
    std::vector<std::vector<NebulaStarSettings>> trials;
    if (!settings.stars.empty())
        trials.push_back(settings.stars);
    else
        for (const double factor : {1.0, 10.0, 100.0})
            trials.push_back(
                inventedPhotoStar(nebula, fit.sizePc, defaultStarLuminosity(fit.sizePc) * factor));
    double bestError = 1e300;
    for (const std::vector<NebulaStarSettings>& stars : trials) {
        settings.stars = stars;
        ReconstructionInput input;
        input.width = input.height = fit.field.size;
        input.radiance = fit.field.radiance;
        input.type = nebula.type;
        input.optics = reflectionOptics(settings);
        input.stars = illuminatingStars(settings);
        input.tables = {table.get(), &band};
        input.sizePc = fit.sizePc;
        input.resolution = in.resolution;
        input.seed = catalogSeed(nebula.name);
        input.iterations = in.iterations;
        input.depth = in.depth;
        // The render looks from the Sun in perspective, the field being the cube's mid-plane at
        // the nebula's distance (as fieldDeg and the field above): the volume is warped for it.
        input.viewDistancePc = nebula.distancePc;
        input.progress = [&](int it, int total, const glm::dvec3& e) {
            log("  " +
                (it == 0 ? std::string("first fit")
                         : "iteration " + std::to_string(it) + "/" + std::to_string(total)) +
                ": front-view error " + errorText(e));
        };
        log("fitting " + std::to_string(in.resolution) + "^3 (" + nebulaTypeName(nebula.type) +
            ", " +
            (stars.empty() ? std::string("no star")
                           : std::to_string(stars.size()) + " star(s), the first of " +
                                 number(stars.front().luminosityLsun) + " L_sun") +
            ", " + std::to_string(in.iterations) + " iterations)");
        ReconstructionReport report;
        NebulaVolume volume = reconstructNebula(input, &report);
        const glm::dvec3 e = report.frontError.at(size_t(report.bestIteration));
        const double worst = std::max({e.x, e.y, e.z});
        if (worst < bestError) {
            bestError = worst;
            fit.stars = stars;
            fit.volume = std::move(volume);
            fit.report = std::move(report);
        }
        if (stars.empty() || worst < 0.1) break;
    }
    log("kept iteration " + std::to_string(fit.report.bestIteration) + ": front-view error " +
        errorText(fit.report.frontError.at(size_t(fit.report.bestIteration))));
    return fit;
}

}  // namespace nebula
