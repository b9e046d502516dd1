#include "app/ViewerPanelSync.h"

#include <sstream>

#include "data/InputError.h"
#include "physics/tone_mapping.h"
#include "scene/SceneSchema.h"
#include "scene/SceneText.h"

namespace nebula {

namespace {

int toneMapIndex(ToneMap op)
{
    for (size_t i = 0; i < toneMapChoices().size(); ++i) {
        ToneMap parsed = ToneMap::Aces;
        if (parseToneMap(toneMapChoices()[i], parsed) && parsed == op) return int(i);
    }
    return 0;
}

bool sameNebula(const NebulaPanelValues& a, const NebulaPanelValues& b)
{
    if (a.densityScale != b.densityScale || a.albedo != b.albedo || a.g != b.g || a.rV != b.rV ||
        a.multipleScattering != b.multipleScattering || a.haStrength != b.haStrength ||
        a.o3Strength != b.o3Strength || a.haColor != b.haColor || a.o3Color != b.o3Color ||
        a.bandExposure != b.bandExposure || a.stars.size() != b.stars.size())
        return false;
    for (size_t j = 0; j < a.stars.size(); ++j)
        if (a.stars[j].luminosityLsun != b.stars[j].luminosityLsun ||
            a.stars[j].temperatureK != b.stars[j].temperatureK ||
            a.stars[j].offsetPc != b.stars[j].offsetPc)
            return false;
    return true;
}

}  // namespace

void fillPanel(PanelValues& values, const LiveSceneEdits& edits)
{
    const Scene& scene = edits.edited();
    values.exposureStops = scene.render.exposure;
    values.toneMap = toneMapIndex(scene.render.toneMap);
    values.opacity = scene.render.opacity;
    values.bandExposure = scene.render.bandExposure;
    values.steps = scene.render.steps;
    values.resolutionScale = scene.render.resolutionScale;
    const std::vector<std::string> modes = histogramNormalizationChoices();
    for (size_t i = 0; i < modes.size(); ++i)
        if (modes[i] == histogramNormalizationName(scene.render.histogramNormalization))
            values.normalization = int(i);
    values.lowPercentile = scene.render.histogramLowPercentile;
    values.highPercentile = scene.render.histogramHighPercentile;
    values.histogramOverlay = scene.render.histogramOverlay;
    values.lod = scene.lod.present && scene.lod.enabled;
    values.impostorBelowPx = scene.lod.impostorBelowPx;
    values.fadePx = scene.lod.fadePx;
    values.impostorSize = scene.lod.impostorSize;
    values.refreshAngleDeg = scene.lod.refreshAngleDeg;
    values.refreshesPerFrame = scene.lod.refreshesPerFrame;
    values.budgetMib = scene.lod.fullResolutionBudgetMib;
    values.nebulaNames.clear();
    for (const NebulaSettings& n : scene.nebulae)
        values.nebulaNames.push_back(n.name.empty() ? n.catalog : n.name);
    NebulaPanelValues& p = values.nebula;
    const int index = p.index;
    p = NebulaPanelValues{};
    p.index = index;
    if (index < 0 || size_t(index) >= scene.nebulae.size()) {
        p.index = -1;
        return;
    }
    const NebulaSettings& n = scene.nebulae[size_t(index)];
    p.whyNotEditable = edits.whyNotEditable(size_t(index));
    p.densityScale = n.dust.densityScale;
    p.albedo = n.dust.albedo;
    p.g = n.dust.g;
    p.rV = n.dust.R_V;
    p.multipleScattering = n.dust.multipleScattering;
    p.haStrength = n.emission.haStrength;
    p.o3Strength = n.emission.o3Strength;
    p.haColor = n.emission.haColor;
    p.o3Color = n.emission.o3Color;
    p.bandExposure = n.bandExposure;
    const std::vector<NebulaStarSettings> stars = edits.editableStars(size_t(index));
    for (size_t j = 0; j < stars.size(); ++j) {
        StarPanelValues star;
        const NebulaStarSettings& s = stars[j];
        star.label = "star " + std::to_string(j);
        if (n.stars.empty())
            star.label = "default star";
        else if (!s.catalogStar.empty())
            star.label += " (" + s.catalogStar + ")";
        else if (!s.name.empty())
            star.label += " (" + s.name + ")";
        star.luminosityLsun = s.luminosityLsun;
        star.temperatureK = s.temperatureK;
        star.offsetPc = s.offsetPc;
        star.movable = edits.starMovable(size_t(index), j);
        p.stars.push_back(star);
    }
    if (stars.empty())
        p.starsNote = n.photograph.present ? "lit by the star its photograph's fit chose (give it "
                                             "[[nebula.star]] entries to edit the light)"
                                           : "no star lights it";
}

std::string applyPanel(const PanelValues& before, const PanelValues& after, LiveSceneEdits& edits)
{
    std::ostringstream what;
    if (after.exposureStops != before.exposureStops) {
        edits.setExposure(after.exposureStops);
        what << " exposure " << formatNumber(after.exposureStops) << " stops,";
    }
    if (after.toneMap != before.toneMap) {
        ToneMap op = edits.edited().render.toneMap;
        parseToneMap(toneMapChoices()[size_t(after.toneMap)], op);
        edits.setToneMap(op);
        what << " tone curve " << toneMapChoices()[size_t(after.toneMap)] << ",";
    }
    if (after.opacity != before.opacity) {
        edits.setOpacity(after.opacity);
        what << " opacity " << formatNumber(after.opacity) << ",";
    }
    if (after.bandExposure != before.bandExposure) {
        edits.setBandExposure(after.bandExposure);
        what << " band exposure " << formatVec3(after.bandExposure) << ",";
    }
    if (after.steps != before.steps) {
        edits.setSteps(after.steps);
        what << " steps " << after.steps << ",";
    }
    if (after.resolutionScale != before.resolutionScale) {
        edits.setResolutionScale(after.resolutionScale);
        what << " resolution scale " << formatNumber(after.resolutionScale) << ",";
    }
    if (after.normalization != before.normalization ||
        after.lowPercentile != before.lowPercentile ||
        after.highPercentile != before.highPercentile ||
        after.histogramOverlay != before.histogramOverlay) {
        HistogramNormalization mode = HistogramNormalization::Off;
        parseHistogramNormalization(histogramNormalizationChoices()[size_t(after.normalization)],
                                    mode);
        edits.setHistogram(mode, after.lowPercentile, after.highPercentile, after.histogramOverlay);
        what << " histogram " << histogramNormalizationName(mode) << " K_min "
             << formatNumber(after.lowPercentile) << " % K_max "
             << formatNumber(after.highPercentile) << " %"
             << (after.histogramOverlay ? " overlay" : "") << ",";
    }
    if (after.lod && (after.impostorBelowPx != before.impostorBelowPx ||
                      after.fadePx != before.fadePx || after.impostorSize != before.impostorSize ||
                      after.refreshAngleDeg != before.refreshAngleDeg ||
                      after.refreshesPerFrame != before.refreshesPerFrame ||
                      after.budgetMib != before.budgetMib)) {
        LodSettings lod = edits.edited().lod;
        lod.impostorBelowPx = after.impostorBelowPx;
        lod.fadePx = after.fadePx;
        lod.impostorSize = after.impostorSize;
        lod.refreshAngleDeg = after.refreshAngleDeg;
        lod.refreshesPerFrame = after.refreshesPerFrame;
        lod.fullResolutionBudgetMib = after.budgetMib;
        edits.setLod(lod);
        what << " lod: impostors below " << formatNumber(lod.impostorBelowPx) << " px, fade "
             << formatNumber(lod.fadePx) << " px, " << lod.impostorSize << "^2 texels, refresh "
             << formatNumber(lod.refreshAngleDeg) << " deg, " << lod.refreshesPerFrame
             << " a frame, budget " << formatNumber(lod.fullResolutionBudgetMib) << " MiB,";
    }
    if (after.measureAgain) {
        edits.measureHistogramAgain();
        what << " histogram measured again,";
    }
    const NebulaPanelValues& p = after.nebula;
    if (p.index >= 0 && p.index == before.nebula.index && p.whyNotEditable.empty() &&
        !sameNebula(p, before.nebula)) {
        NebulaSettings n = edits.edited().nebulae[size_t(p.index)];
        n.dust.densityScale = p.densityScale;
        n.dust.albedo = p.albedo;
        n.dust.g = p.g;
        n.dust.R_V = p.rV;
        n.dust.multipleScattering = p.multipleScattering;
        n.emission.haStrength = p.haStrength;
        n.emission.o3Strength = p.o3Strength;
        n.emission.haColor = p.haColor;
        n.emission.o3Color = p.o3Color;
        n.bandExposure = p.bandExposure;
        if (n.stars.empty()) n.stars = edits.editableStars(size_t(p.index));  // the default star
        for (size_t j = 0; j < n.stars.size() && j < p.stars.size(); ++j) {
            n.stars[j].luminosityLsun = p.stars[j].luminosityLsun;
            n.stars[j].temperatureK = p.stars[j].temperatureK;
            n.stars[j].offsetPc = p.stars[j].offsetPc;
        }
        const bool sweeping = edits.setNebula(size_t(p.index), n);
        what << " nebula " << quoteForMessage(after.nebulaNames[size_t(p.index)]) << ": albedo "
             << formatNumber(p.albedo) << ", g " << formatNumber(p.g) << ", R_V "
             << formatNumber(p.rV) << ", density " << formatNumber(p.densityScale)
             << (p.multipleScattering ? ", multiple scattering" : "")
             << (sweeping ? " (re-illuminating)" : " (at once)") << ",";
    }
    std::string line = what.str();
    if (!line.empty()) line.pop_back();  // the last comma
    return line;
}

void setPanelValue(PanelValues& values, const ViewScriptEvent& event, const std::string& scriptName)
{
    auto fail = [&](const std::string& why) {
        throw InputError(scriptName + ":" + std::to_string(event.line) + ": set " + event.name +
                         ": " + why);
    };
    const std::string& key = event.name;
    auto number = [&]() { return event.numbers.at(0); };
    auto vec3 = [&]() {
        return glm::dvec3(event.numbers.at(0), event.numbers.at(1), event.numbers.at(2));
    };
    if (key == "labels") {
        values.labels = event.text == "true";
        return;
    }
    if (key == "render.exposure") return void(values.exposureStops = number());
    if (key == "render.opacity") return void(values.opacity = number());
    if (key == "render.steps") return void(values.steps = int(number()));
    if (key == "render.resolution_scale") return void(values.resolutionScale = number());
    if (key == "render.band_exposure") return void(values.bandExposure = vec3());
    if (key == "render.histogram_low_percentile") return void(values.lowPercentile = number());
    if (key == "render.histogram_high_percentile") return void(values.highPercentile = number());
    if (key == "render.histogram_overlay")
        return void(values.histogramOverlay = event.text == "true");
    if (key == "render.histogram_normalization") {
        const std::vector<std::string> modes = histogramNormalizationChoices();
        for (size_t i = 0; i < modes.size(); ++i)
            if (modes[i] == event.text) values.normalization = int(i);
        return;
    }
    if (key.rfind("lod.", 0) == 0) {
        if (!values.lod) fail("the scene has no [lod] (or it is not enabled)");
        if (key == "lod.impostor_below_px") return void(values.impostorBelowPx = number());
        if (key == "lod.fade_px") return void(values.fadePx = number());
        if (key == "lod.impostor_size") return void(values.impostorSize = int(number()));
        if (key == "lod.refresh_angle_deg") return void(values.refreshAngleDeg = number());
        if (key == "lod.refreshes_per_frame") return void(values.refreshesPerFrame = int(number()));
        if (key == "lod.full_resolution_budget_mib") return void(values.budgetMib = number());
    }
    if (key == "render.tone_map") {
        for (size_t i = 0; i < toneMapChoices().size(); ++i)
            if (toneMapChoices()[i] == event.text) values.toneMap = int(i);
        return;
    }
    NebulaPanelValues& n = values.nebula;
    if (n.index < 0) fail("no nebula is selected (select NAME first)");
    if (!n.whyNotEditable.empty()) fail("not editable: " + n.whyNotEditable);
    if (key == "nebula.dust.density_scale") return void(n.densityScale = number());
    if (key == "nebula.dust.albedo") return void(n.albedo = number());
    if (key == "nebula.dust.g") return void(n.g = number());
    if (key == "nebula.dust.r_v") return void(n.rV = number());
    if (key == "nebula.dust.multiple_scattering")
        return void(n.multipleScattering = event.text == "true");
    if (key == "nebula.emission.halpha_strength") return void(n.haStrength = number());
    if (key == "nebula.emission.oiii_strength") return void(n.o3Strength = number());
    if (key == "nebula.emission.halpha_color") return void(n.haColor = vec3());
    if (key == "nebula.emission.oiii_color") return void(n.o3Color = vec3());
    if (key == "nebula.band_exposure") return void(n.bandExposure = vec3());
    if (event.starIndex < 0 || size_t(event.starIndex) >= n.stars.size())
        fail("the nebula has " + std::to_string(n.stars.size()) +
             " [[nebula.star]] entries, no star " + std::to_string(event.starIndex));
    StarPanelValues& star = n.stars[size_t(event.starIndex)];
    if (key == "nebula.star.luminosity_lsun") return void(star.luminosityLsun = number());
    if (key == "nebula.star.temperature_k") return void(star.temperatureK = number());
    if (key == "nebula.star.offset_pc") {
        if (!star.movable) fail("a catalogue star stays at its catalogue position");
        return void(star.offsetPc = vec3());
    }
    fail("not on the panel");
}

}  // namespace nebula
