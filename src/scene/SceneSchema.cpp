#include "scene/SceneSchema.h"

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "physics/photometry_stars.h"
#include "scene/MilkyWayImagePath.h"
#include "scene/ScenePaths.h"
#include "scene/SceneText.h"

namespace nebula {

namespace {

// ---- which struct a key's member lives in -------------------------------------------------

template <class Part>
Part& partOf(Scene& scene, NebulaSettings& nebula);
template <>
RenderSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.render;
}
template <>
CameraSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.camera;
}
template <>
AnimationSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.animation;
}
template <>
NebulaSettings& partOf(Scene&, NebulaSettings& nebula) {
    return nebula;
}
template <>
GeneratorParams& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.generator;
}
template <>
EmissionAbsorption& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.optics;
}

template <>
DustSettings& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.dust;
}
template <>
EmissionLineSettings& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.emission;
}
template <>
NebulaStarSettings& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.stars.back();
}

template <>
CatalogSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.catalogs;
}

template <>
StarFieldSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.stars;
}
template <>
StarSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.starList.back();
}

template <class Part>
constexpr SchemaSection sectionOf();
template <>
constexpr SchemaSection sectionOf<CatalogSettings>() {
    return SchemaSection::Catalogs;
}

template <>
constexpr SchemaSection sectionOf<StarFieldSettings>() {
    return SchemaSection::Stars;
}
template <>
constexpr SchemaSection sectionOf<StarSettings>() {
    return SchemaSection::Star;
}
template <>
constexpr SchemaSection sectionOf<RenderSettings>() {
    return SchemaSection::Render;
}
template <>
constexpr SchemaSection sectionOf<CameraSettings>() {
    return SchemaSection::Camera;
}
template <>
constexpr SchemaSection sectionOf<AnimationSettings>() {
    return SchemaSection::Animation;
}
template <>
constexpr SchemaSection sectionOf<NebulaSettings>() {
    return SchemaSection::Nebula;
}
template <>
constexpr SchemaSection sectionOf<GeneratorParams>() {
    return SchemaSection::Generator;
}
template <>
constexpr SchemaSection sectionOf<EmissionAbsorption>() {
    return SchemaSection::Optics;
}
template <>
constexpr SchemaSection sectionOf<DustSettings>() {
    return SchemaSection::Dust;
}
template <>
constexpr SchemaSection sectionOf<EmissionLineSettings>() {
    return SchemaSection::Emission;
}
template <>
constexpr SchemaSection sectionOf<NebulaStarSettings>() {
    return SchemaSection::NebulaStar;
}

// [milky_way]
template <>
MilkyWaySettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.milkyWay;
}
template <>
constexpr SchemaSection sectionOf<MilkyWaySettings>() {
    return SchemaSection::MilkyWay;
}

// [nebula.hii_region]
template <>
HiiRegionSettings& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.hiiRegion;
}
template <>
HiiRegionParams& partOf(Scene&, NebulaSettings& nebula) {
    return nebula.hiiRegion.params;
}
template <>
constexpr SchemaSection sectionOf<HiiRegionSettings>() {
    return SchemaSection::HiiRegion;
}
template <>
constexpr SchemaSection sectionOf<HiiRegionParams>() {
    return SchemaSection::HiiRegion;
}

// [lod]
template <>
LodSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.lod;
}
template <>
constexpr SchemaSection sectionOf<LodSettings>() {
    return SchemaSection::Lod;
}

// [clock]
template <>
ClockSettings& partOf(Scene& scene, NebulaSettings&) {
    return scene.clock;
}
template <>
constexpr SchemaSection sectionOf<ClockSettings>() {
    return SchemaSection::Clock;
}

// ---- member <-> SchemaValue -----------------------------------------------------------------

// Every tone curve, in enum order; physics owns the names (parseToneMap/toneMapName).
constexpr ToneMap kToneMaps[] = {ToneMap::Linear, ToneMap::Reinhard, ToneMap::Aces};
constexpr OpticsModel kOpticsModels[] = {OpticsModel::ReflectionEmission,
                                         OpticsModel::EmissionAbsorption};
constexpr ClockMode kClockModes[] = {ClockMode::Loop, ClockMode::Once, ClockMode::Bounce};

SchemaValue toSchemaValue(int v) { return int64_t{v}; }
SchemaValue toSchemaValue(uint32_t v) { return int64_t{v}; }
SchemaValue toSchemaValue(double v) { return v; }
SchemaValue toSchemaValue(bool v) { return v; }
SchemaValue toSchemaValue(const std::string& v) { return v; }
SchemaValue toSchemaValue(const glm::dvec3& v) { return v; }
SchemaValue toSchemaValue(ToneMap v) { return std::string(toneMapName(v)); }
SchemaValue toSchemaValue(const std::optional<glm::dvec3>& v) { return v.value_or(glm::dvec3(0.0)); }
SchemaValue toSchemaValue(OpticsModel v) { return std::string(opticsModelName(v)); }
SchemaValue toSchemaValue(ClockMode v) { return std::string(clockModeName(v)); }
// Only for keys without a default (noDefault): the value is never shown.
SchemaValue toSchemaValue(const std::optional<double>& v) { return v.value_or(0.0); }
SchemaValue toSchemaValue(HistogramNormalization v) {
    return std::string(histogramNormalizationName(v));
}


// The loader has checked type and range, so the narrowing conversions below cannot lose data.
void fromSchemaValue(const SchemaValue& v, int& out) {
    out = static_cast<int>(std::get<int64_t>(v));
}
void fromSchemaValue(const SchemaValue& v, uint32_t& out) {
    out = static_cast<uint32_t>(std::get<int64_t>(v));
}
void fromSchemaValue(const SchemaValue& v, double& out) { out = std::get<double>(v); }
void fromSchemaValue(const SchemaValue& v, bool& out) { out = std::get<bool>(v); }
void fromSchemaValue(const SchemaValue& v, std::string& out) { out = std::get<std::string>(v); }
void fromSchemaValue(const SchemaValue& v, glm::dvec3& out) { out = std::get<glm::dvec3>(v); }
void fromSchemaValue(const SchemaValue& v, std::optional<double>& out) {
    out = std::get<double>(v);
}
void fromSchemaValue(const SchemaValue& v, std::optional<glm::dvec3>& out) {
    out = std::get<glm::dvec3>(v);
}
void fromSchemaValue(const SchemaValue& v, OpticsModel& out) {
    for (OpticsModel model : kOpticsModels)
        if (std::get<std::string>(v) == opticsModelName(model)) out = model;
}
void fromSchemaValue(const SchemaValue& v, ClockMode& out) {
    for (ClockMode mode : kClockModes)
        if (std::get<std::string>(v) == clockModeName(mode)) out = mode;
}
void fromSchemaValue(const SchemaValue& v, ToneMap& out) {
    parseToneMap(std::get<std::string>(v), out);
}
void fromSchemaValue(const SchemaValue& v, HistogramNormalization& out) {
    parseHistogramNormalization(std::get<std::string>(v), out);
}

// The accepted values of `histogram_normalization`; physics owns the names.
std::vector<std::string> histogramNormalizationChoices() {
    std::vector<std::string> out;
    for (HistogramNormalization mode : {HistogramNormalization::Off,
                                        HistogramNormalization::Luminance,
                                        HistogramNormalization::PerBand})
        out.emplace_back(histogramNormalizationName(mode));
    return out;
}


// ---- building the table ---------------------------------------------------------------------

class KeyTable {
public:
    template <class Part, class Member>
    SchemaKey& add(Member Part::*member, std::string name, SchemaType type, std::string unit,
                   std::string description) {
        SchemaKey key;
        key.section = sectionOf<Part>();
        key.name = std::move(name);
        key.type = type;
        key.unit = std::move(unit);
        key.description = std::move(description);
        key.defaultValue = toSchemaValue(partOf<Part>(_defaultScene, _defaultNebula).*member);
        key.store = [member](Scene& scene, NebulaSettings& nebula, const SchemaValue& value) {
            fromSchemaValue(value, partOf<Part>(scene, nebula).*member);
        };
        _keys.push_back(std::move(key));
        return _keys.back();
    }

    SchemaKey& addUnbound(SchemaKey key) {
        _keys.push_back(std::move(key));
        return _keys.back();
    }

    std::vector<SchemaKey> take() { return std::move(_keys); }

private:
    // One default [[star]], so that its keys' defaults can be read like any other's.
    static Scene defaultScene() {
        Scene scene;
        scene.starList.emplace_back();
        return scene;
    }

    // One default [[nebula.star]] likewise.
    static NebulaSettings defaultNebula() {
        NebulaSettings nebula;
        nebula.stars.emplace_back();
        return nebula;
    }

    Scene _defaultScene = defaultScene();
    NebulaSettings _defaultNebula = defaultNebula();
    std::vector<SchemaKey> _keys;
};

SchemaKey& between(SchemaKey& key, double lo, double hi) {
    key.min = SchemaBound{lo, false};
    key.max = SchemaBound{hi, false};
    return key;
}

SchemaKey& positive(SchemaKey& key, double hi) {
    key.min = SchemaBound{0.0, true};
    key.max = SchemaBound{hi, false};
    return key;
}

// The sky-placement keys, shared by [camera] and [[nebula]] (their SkyPlacement lives in
// different structs, hence the accessor). `what` names the thing placed in the descriptions.
template <class SkyOf>
void addSkyKeys(KeyTable& t, SchemaSection section, SkyOf skyOf, const std::string& what) {
    auto add = [&](std::string name, SchemaType type, std::string unit, std::string description,
                   std::optional<double> SkyPlacement::*member) -> SchemaKey& {
        SchemaKey key;
        key.section = section;
        key.name = std::move(name);
        key.type = type;
        key.unit = std::move(unit);
        key.description = std::move(description);
        key.noDefault = true;
        key.store = [skyOf, member](Scene& scene, NebulaSettings& nebula, const SchemaValue& v) {
            fromSchemaValue(v, skyOf(scene, nebula).*member);
        };
        return t.addUnbound(std::move(key));
    };
    SchemaKey& ra = add("ra", SchemaType::Angle, "deg",
                        "right ascension (ICRS J2000) of the " + what +
                            ": text such as \"05h35m17.3s\" or \"05:35:17.3\" (hours), or a "
                            "number in degrees; with `dec` and `distance_pc`, instead of "
                            "`position`",
                        &SkyPlacement::raDeg);
    ra.angleKind = AngleKind::RightAscension;
    between(ra, 0, 360);
    SchemaKey& dec = add("dec", SchemaType::Angle, "deg",
                         "declination (ICRS J2000) of the " + what +
                             ": text such as \"-05d23m28s\" or \"-5:23:28\", or a number in "
                             "degrees; goes with `ra`",
                         &SkyPlacement::decDeg);
    dec.angleKind = AngleKind::Declination;
    between(dec, -90, 90);
    between(add("galactic_l_deg", SchemaType::Number, "deg",
                "galactic longitude (IAU) of the " + what +
                    "; with `galactic_b_deg` and `distance_pc`, instead of `position`",
                &SkyPlacement::lDeg),
            0, 360);
    between(add("galactic_b_deg", SchemaType::Number, "deg",
                "galactic latitude (IAU) of the " + what + "; goes with `galactic_l_deg`",
                &SkyPlacement::bDeg),
            -90, 90);
    positive(add("distance_pc", SchemaType::Number, "pc",
                 "distance of the " + what +
                     " from the Sun; required with `ra`/`dec` or the galactic pair" +
                     (section == SchemaSection::Nebula
                          ? "; with `catalog`, replaces the catalogue's distance"
                          : ""),
                 &SkyPlacement::distancePc),
             1e6);
}

// [render] post-processing (thesis 3.4.3): src/physics/histogram.h, src/render/core/PostGrading.h.
void addPostProcessingKeys(KeyTable& t) {
    using T = SchemaType;
    between(t.add(&RenderSettings::opacity, "opacity", T::Number, "",
                  "opacity control (thesis 3.4.3): the dust every view ray (and the star light "
                  "reaching the eye) passes through is this many times as dense, while the light "
                  "of the illuminating stars is left as swept; instant, not physical except at 1"),
            0, 100);
    between(t.add(&RenderSettings::bandExposure, "band_exposure", T::Vec3, "stops",
                  "per-band exposure (R, V, B) of the whole frame: each band is scaled by "
                  "2^stops before normalisation, on top of `exposure`; reaches the EXR too"),
            -20, 20);
    t.add(&RenderSettings::histogramNormalization, "histogram_normalization", T::String, "",
          "thesis eq. 3.1, K_out = (K - K_min) / (K_max - K_min), with K_min and K_max the "
          "percentiles below: \"luminance\" stretches each pixel's luminance and keeps its "
          "colour; \"per_band\" stretches each band on its own (a white balance: colours "
          "shift); measured on the first frame and kept until asked again; reaches the EXR too")
        .choices = histogramNormalizationChoices();
    between(t.add(&RenderSettings::histogramLowPercentile, "histogram_low_percentile", T::Number,
                  "%", "K_min: this percentage of the non-black pixels is darker"),
            0, 100);
    between(t.add(&RenderSettings::histogramHighPercentile, "histogram_high_percentile",
                  T::Number, "%", "K_max: this percentage of the non-black pixels is darker"),
            0, 100);
    t.add(&RenderSettings::histogramOverlay, "histogram_overlay", T::Bool, "",
          "draw the luminance histogram (log counts over log radiance, K_min and K_max marked) "
          "in the bottom-left corner of the PNG; never in the EXR");
}

// [nebula.dust], [nebula.emission] and [[nebula.star]]: the reflection/emission model.
void addReflectionKeys(KeyTable& t) {
    using T = SchemaType;
    between(t.add(&DustSettings::densityScale, "density_scale", T::Number, "",
                  "V-band scattering depth of one cube edge at density 1 (the extinction depth "
                  "is this / albedo)"),
            0, 1e4);
    between(t.add(&DustSettings::albedo, "albedo", T::Number, "",
                  "single-scattering albedo of the dust"),
            0.01, 1);
    between(t.add(&DustSettings::g, "g", T::Number, "",
                  "Henyey-Greenstein asymmetry of the dust (0 isotropic, toward 1 forward), "
                  "every band"),
            -0.95, 0.95);
    SchemaKey& gPerBand = between(
        t.add(&DustSettings::gPerBand, "g_per_band", T::Vec3, "",
              "asymmetry per band (R, V, B) instead of `g`: real grains scatter blue light more "
              "forward than red (Draine 2003, ApJ 598, 1017)"),
        -0.95, 0.95);
    gPerBand.noDefault = true;
    gPerBand.defaultValue.reset();
    between(t.add(&DustSettings::R_V, "r_v", T::Number, "",
                  "ratio of total to selective extinction; sets the extinction per band through "
                  "Cardelli, Clayton & Mathis 1989 (3.1: diffuse medium, 5: dense clouds)"),
            2, 6);
    t.add(&DustSettings::multipleScattering, "multiple_scattering", T::Bool, "",
          "add the light scattered two or more times: a discrete-ordinates transport solve on "
          "a 32^3 grid (docs/optics.md; within 10 % of the path tracer)");
    t.add(&DustSettings::scatteringTable, "scattering_table", T::String, "path",
          "scattering table EXR written by `nebula table` (its albedo and g must match); \"\" "
          "computes it once per albedo and g and caches it");

    t.add(&EmissionLineSettings::haColor, "halpha_color", T::Colour, "linear RGB",
          "colour of the H-alpha line (656 nm)");
    between(t.add(&EmissionLineSettings::haStrength, "halpha_strength", T::Number, "",
                  "brightness of H-alpha per unit of the emission channel; by default 1, but 0 "
                  "for a catalogue nebula of type reflection or dark and for a data file whose "
                  "emission channel nebula prep derived from the density (nebula info says "
                  "which)"),
            0, 1e6);
    t.add(&EmissionLineSettings::o3Color, "oiii_color", T::Colour, "linear RGB",
          "colour of the [OIII] lines (496, 501 nm)");
    between(t.add(&EmissionLineSettings::o3Strength, "oiii_strength", T::Number, "",
                  "brightness of [OIII] per unit of the [OIII] channel (the emission channel "
                  "where the data have none)"),
            0, 1e6);

    t.add(&NebulaStarSettings::name, "name", T::String, "", "names the star in messages");
    t.add(&NebulaStarSettings::offsetPc, "offset_pc", T::Vec3, "pc",
          "position from the nebula's centre along its own axes (rotated with it)");
    between(t.add(&NebulaStarSettings::temperatureK, "temperature_k", T::Number, "K",
                  "surface temperature: the colour of its light (blackbody)"),
            1000, 100000);
    positive(t.add(&NebulaStarSettings::luminosityLsun, "luminosity_lsun", T::Number, "L_sun",
                   "V-band luminosity in solar luminosities"),
             1e8);
    t.add(&NebulaStarSettings::visible, "visible", T::Bool, "",
          "also draw the star as a sprite at its position");
}

void addMilkyWayKeys(KeyTable& t) {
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

// [lod]: ImpostorPolicy.h says how the keys act together.
void addLodKeys(KeyTable& t) {
    using T = SchemaType;
    t.add(&LodSettings::enabled, "enabled", T::Bool, "",
          "false ray-casts every nebula in full, as without [lod]");
    positive(t.add(&LodSettings::impostorBelowPx, "impostor_below_px", T::Number, "px",
                   "a nebula whose projected diameter (of the sphere holding its non-zero "
                   "voxels) shrinks below this is drawn as an impostor only"),
             16384);
    between(t.add(&LodSettings::fadePx, "fade_px", T::Number, "px",
                  "above `impostor_below_px` the impostor cross-fades into the full ray cast "
                  "over this range of sizes (0: a hard switch)"),
            0, 16384);
    between(t.add(&LodSettings::hysteresisPx, "hysteresis_px", T::Number, "px",
                  "a growing nebula follows the same fade this many pixels later, so a size "
                  "jittering by less changes nothing"),
            0, 16384);
    between(t.add(&LodSettings::impostorSize, "impostor_size", T::Int, "px",
                  "texels per edge of an impostor's images (radiance and transmittance)"),
            8, 1024)
        .powerOfTwo = true;
    between(t.add(&LodSettings::impostorLevel, "impostor_level", T::Int, "voxels",
                  "the impostor ray-casts the nebula's finest level of at most this many voxels "
                  "per edge (16 when the volume has none that small)"),
            16, 512)
        .powerOfTwo = true;
    positive(t.add(&LodSettings::refreshAngleDeg, "refresh_angle_deg", T::Number, "deg",
                   "an impostor is re-made when the direction from the camera to the nebula "
                   "has turned by more than this since it was made"),
             180);
    positive(t.add(&LodSettings::refreshDistanceFraction, "refresh_distance_fraction",
                   T::Number, "",
                   "an impostor is re-made when the camera's distance to the nebula changed by "
                   "more than this fraction since it was made"),
             10);
    between(t.add(&LodSettings::refreshesPerFrame, "refreshes_per_frame", T::Int, "",
                  "at most this many impostors are re-made per frame, those made longest ago "
                  "first (a nebula without an impostor always gets one)"),
            0, 1000000);
    between(t.add(&LodSettings::fullResolutionBudgetMib, "full_resolution_budget_mib",
                  T::Number, "MiB",
                  "GPU memory for the full-resolution textures of all nebulae together; a "
                  "nebula far away holds only its impostor level, and what no longer fits is "
                  "dropped, least recently needed first (0: every nebula ray-casts its impostor "
                  "level)"),
            0, 1048576);
    between(t.add(&LodSettings::preloadPx, "preload_px", T::Number, "px",
                  "a nebula's full-resolution data is prepared in the background once its "
                  "projected size comes within this many pixels of `impostor_below_px`, so that "
                  "it is resident before the fade begins"),
            0, 16384);
}

// [nebula.hii_region]: data/HiiRegionGenerator.h (the physics), ranges as checkHiiRegionParams.
void addHiiRegionKeys(KeyTable& t) {
    using T = SchemaType;
    between(t.add(&HiiRegionParams::seed, "seed", T::Int, "",
                  "seed of the turbulent cloud; the same seed gives the same region everywhere"),
            0, 4294967295.0);
    between(t.add(&HiiRegionParams::resolution, "resolution", T::Int, "voxels",
                  "finest level; a mip pyramid down to 16^3 is built"),
            16, 512)
        .powerOfTwo = true;
    between(t.add(&HiiRegionParams::ionizingPhotonRate, "photon_rate_per_s", T::Number, "1/s",
                  "the star's ionising photon rate Q (1e49: about an O6.5 V star)"),
            1e40, 1e54);
    between(t.add(&HiiRegionParams::cloudDensity, "cloud_density_cm3", T::Number, "cm^-3",
                  "mean hydrogen density n0 of the cloud"),
            1e-3, 1e8);
    between(t.add(&HiiRegionParams::mach, "mach", T::Number, "",
                  "sonic Mach number of the cloud's turbulence (the log-normal's width; 0: uniform)"),
            0, 100);
    between(t.add(&HiiRegionParams::spectralSlope, "spectral_slope", T::Number, "",
                  "beta of the log-density power spectrum P(k) ~ k^-beta (11/3: Kolmogorov)"),
            2, 6);
    positive(t.add(&HiiRegionParams::soundSpeedKms, "sound_speed_kms", T::Number, "km/s",
                   "sound speed of the ionised gas, which drives the front's expansion"),
             1000);
    positive(t.add(&HiiRegionParams::shellSoundSpeedKms, "shell_sound_speed_kms", T::Number, "km/s",
                   "sound speed of the swept-up shell (thermal and turbulent), at most "
                   "`sound_speed_kms`"),
             1000);
    positive(t.add(&HiiRegionParams::cloudRadius, "cloud_radius", T::Number, "cube edges",
                   "the cloud's outer edge"),
             1);
    between(t.add(&HiiRegionParams::oiiiFraction, "oiii_fraction", T::Number, "",
                  "1/e radius of the [OIII] zone as a fraction of the front's radius"),
            0, 10);
    between(t.add(&HiiRegionParams::emissionStrength, "emission_strength", T::Number, "",
                  "scale of the ionised-gas channels"),
            0, 999999);
    between(t.add(&HiiRegionSettings::timeSteps, "time_steps", T::Int, "",
                  "number of time steps written (and streamed when playing)"),
            1, 100000);
    between(t.add(&HiiRegionSettings::startMyr, "start_myr", T::Number, "Myr",
                  "time of the first step after the star switched on"),
            0, 1000);
    between(t.add(&HiiRegionSettings::timeSpanMyr, "time_span_myr", T::Number, "Myr",
                  "time from the first step to the last (> 0 with more than one step)"),
            0, 1000);
}

// [clock]: SceneClock.h says how the keys act together.
void addClockKeys(KeyTable& t) {
    using T = SchemaType;
    // Optional keys whose absence means "from the data", which no number can stand for.
    auto noDefault = [](SchemaKey& key) {
        key.noDefault = true;
        key.defaultValue.reset();
    };
    noDefault(t.add(&ClockSettings::startMyr, "start_myr", T::Number, "Myr",
                    "nebula time at frame 0 (it may lie outside the range: `loop` and `bounce` "
                    "fold it in, `once` clamps it); not given: `begin_myr`"));
    t.add(&ClockSettings::rateMyrPerSecond, "rate_myr_per_s", T::Number, "Myr/s",
          "nebula time that passes per second of animation (frame / `frames_per_second` of "
          "[animation]); 0 holds the nebulae at `start_myr`, < 0 plays backward (with "
          "`mode = \"once\"` give `start_myr`, or it stays at `begin_myr`)");
    t.add(&ClockSettings::mode, "mode", T::String, "",
          "past the end of the range: \"loop\" jumps back to the other end, \"once\" stops "
          "at the end reached, \"bounce\" turns round (begin, end, begin, ...)")
        .choices = clockModeChoices();
    noDefault(t.add(&ClockSettings::beginMyr, "begin_myr", T::Number, "Myr",
                    "start of the range played; not given: the earliest time step of the "
                    "nebulae (their files' `/time_myr`, else step k at k Myr)"));
    noDefault(t.add(&ClockSettings::endMyr, "end_myr", T::Number, "Myr",
                    "end of the range played; not given: the latest time step of the nebulae; "
                    "where only one of `begin_myr` and `end_myr` is given and the data's other "
                    "end lies on its wrong side, the range shrinks to the time given"));
}

std::vector<SchemaKey> makeKeys() {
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

    between(t.add(&RenderSettings::width, "width", T::Int, "px", "image width"), 16, 16384);
    between(t.add(&RenderSettings::height, "height", T::Int, "px", "image height"), 16, 16384);
    between(t.add(&RenderSettings::steps, "steps", T::Int, "",
                  "ray segments per cube edge of each nebula (quality against time)"),
            1, 4096);
    between(t.add(&RenderSettings::resolutionScale, "resolution_scale", T::Number, "",
                  "the scene is rendered at this fraction of width and height, then "
                  "up-sampled (quality against time)"),
            0.125, 1);
    between(t.add(&RenderSettings::exposure, "exposure", T::Number, "stops",
                  "HDR radiance is scaled by 2^exposure before tone mapping"),
            -20, 20);
    t.add(&RenderSettings::toneMap, "tone_map", T::String, "", "tone curve from HDR to display")
        .choices = toneMapChoices();
    t.add(&RenderSettings::jitter, "jitter", T::Bool, "",
          "offset each pixel's ray start to hide wood-grain banding");
    between(t.add(&RenderSettings::jitterSeed, "jitter_seed", T::Int, "",
                  "seed of the jitter pattern; a fixed seed gives identical frames"),
            0, 4294967295.0);
    t.add(&RenderSettings::background, "background", T::Colour, "linear RGB",
          "radiance behind everything");
    addPostProcessingKeys(t);

    t.add(&CameraSettings::position, "position", T::Vec3, "pc",
          "camera position (ICRS Cartesian from the Sun: x toward RA 0 Dec 0, z toward the "
          "north celestial pole); or give `ra`/`dec` or `galactic_l_deg`/`galactic_b_deg` "
          "with `distance_pc` instead");
    addSkyKeys(
        t, SchemaSection::Camera,
        [](Scene& scene, NebulaSettings&) -> SkyPlacement& { return scene.camera.sky; },
        "camera");
    t.add(&CameraSettings::lookAt, "look_at", T::Vec3, "pc", "the point the camera looks at");
    SchemaKey& lookAtCatalog = t.add(
        &CameraSettings::lookAtCatalog, "look_at_catalog", T::String, "",
          "instead of `look_at`: look at this nebula of the nebula catalogue ([catalogs]), "
          "by any of its ids (\"M42\", \"NGC 2024\", \"Horsehead Nebula\")");
    lookAtCatalog.nonEmpty = true;
    lookAtCatalog.noDefault = true;
    lookAtCatalog.defaultValue.reset();
    t.add(&CameraSettings::up, "up", T::Vec3, "",
          "up direction of the image (need not be unit length)")
        .nonZero = true;
    between(t.add(&CameraSettings::fovDegrees, "fov_deg", T::Number, "deg",
                  "vertical field of view (the Horsehead is 0.13 deg across from Earth)"),
            0.01, 179);
    t.add(&CameraSettings::projection, "projection", T::String, "",
          "\"perspective\", or \"orthographic\": parallel rays along the view direction, a "
          "view ortho_height_pc tall")
        .choices = {"perspective", "orthographic"};
    SchemaKey& orthoHeight =
        positive(t.add(&CameraSettings::orthoHeightPc, "ortho_height_pc", T::Number, "pc",
                       "height of the orthographic view (required with projection = "
                       "\"orthographic\", refused without)"),
                 1e6);
    orthoHeight.noDefault = true;
    orthoHeight.defaultValue.reset();

    between(t.add(&AnimationSettings::frames, "frames", T::Int, "", "number of frames rendered"), 1,
            100000);
    t.add(&AnimationSettings::orbitDegrees, "orbit_deg", T::Number, "deg",
          "the camera orbits look_at about up by this angle over all frames");
    positive(t.add(&AnimationSettings::framesPerSecond, "frames_per_second", T::Number, "1/s",
                   "frame f is at f / frames_per_second seconds of animation, the time [clock] "
                   "runs on"),
             1000);
    addClockKeys(t);

    SchemaKey& name = t.add(&NebulaSettings::name, "name", T::String, "",
                            "names the nebula in messages and in the viewer; required unless "
                            "`catalog` is given (then it defaults to the catalogue name)");
    name.nonEmpty = true;
    name.unique = true;
    name.noDefault = true;
    name.defaultValue.reset();
    t.add(&NebulaSettings::position, "position", T::Vec3, "pc",
          "centre of the volume cube (ICRS Cartesian from the Sun); exactly one of `position`, "
          "`catalog`, `ra`/`dec` and `galactic_l_deg`/`galactic_b_deg` may be given");
    SchemaKey& catalog = t.add(&NebulaSettings::catalog, "catalog", T::String, "",
          "place the nebula as the nebula catalogue ([catalogs]) says, by any of its ids "
          "(\"M42\", \"NGC 1976\", \"Orion Nebula\"): position from its RA/Dec and "
          "distance (or `distance_pc`, which overrides the catalogue's), `size_pc` (unless "
          "given) from its major angular size");
    catalog.nonEmpty = true;
    catalog.noDefault = true;
    catalog.defaultValue.reset();
    addSkyKeys(
        t, SchemaSection::Nebula,
        [](Scene&, NebulaSettings& nebula) -> SkyPlacement& { return nebula.sky; }, "nebula");
    t.add(&NebulaSettings::rotationDegrees, "rotation_deg", T::Vec3, "deg",
          "rotations about world x, then world y, then world z");
    positive(t.add(&NebulaSettings::sizePc, "size_pc", T::Number, "pc",
                   "edge length of the volume cube"),
             1e5);

    t.add(&NebulaSettings::dataFile, "data", T::String, "path",
          "nebula file (HDF5, docs/nebula-file.md: `nebula gen`, `nebula prep`) relative to the "
          "scene file's folder, drawn instead of [nebula.generator] at the nebula's time ([clock] "
          "plus `time_offset_myr`; between two time steps, blended); \"\" generates the volume");
    t.add(&NebulaSettings::opticsModel, "optics_model", T::String, "",
          "how the nebula's light is computed: \"reflection_emission\" (star light scattered by "
          "dust, ionised-gas lines, extinction per band: [nebula.dust], [nebula.emission], "
          "[[nebula.star]]) or \"emission_absorption\" (a glow per unit density, no stars: "
          "[nebula.optics])")
        .choices = opticsModelChoices();
    between(t.add(&NebulaSettings::bandExposure, "band_exposure", T::Vec3, "stops",
                  "per-band exposure (R, V, B) of this nebula's light, on top of [render] "
                  "exposure"),
            -20, 20);
    t.add(&NebulaSettings::timeOffsetMyr, "time_offset_myr", T::Number, "Myr",
          "this nebula's time is the [clock] time plus this (two nebulae from one file at "
          "different ages); a time outside the file's steps shows its first or last step");

    between(t.add(&GeneratorParams::seed, "seed", T::Int, "",
                  "noise seed; the same seed gives the same nebula on every machine"),
            0, 4294967295.0);
    between(t.add(&GeneratorParams::resolution, "resolution", T::Int, "voxels",
                  "voxels per cube edge of the finest level"),
            16, 512)
        .powerOfTwo = true;
    between(t.add(&GeneratorParams::octaves, "octaves", T::Int, "", "fBm noise octaves"), 1, 12);
    positive(t.add(&GeneratorParams::baseFrequency, "base_frequency", T::Number, "cycles/edge",
                   "noise cycles across the cube at the first octave"),
             64);
    between(t.add(&GeneratorParams::turbulence, "turbulence", T::Number, "",
                  "0 smooth .. 1 strongly warped and ridged"),
            0, 1);
    between(t.add(&GeneratorParams::cavityRadius, "cavity_radius", T::Number, "cube edges",
                  "radius of the bubble blown by the central star"),
            0, 0.5);
    between(t.add(&GeneratorParams::shellRadius, "shell_radius", T::Number, "cube edges",
                  "radius of the centre of the swept-up shell"),
            0, 0.5);
    between(t.add(&GeneratorParams::shellThickness, "shell_thickness", T::Number, "cube edges",
                  "thickness of the shell"),
            0, 0.5);
    between(t.add(&GeneratorParams::shellDensity, "shell_density", T::Number, "",
                  "shell density relative to the ambient cloud"),
            0, 100);
    between(t.add(&GeneratorParams::emissionStrength, "emission_strength", T::Number, "",
                  "scale of the generated ionised-gas channel"),
            0, 1e3);

    between(t.add(&EmissionAbsorption::densityScale, "density_scale", T::Number, "",
                  "optical depth across one cube edge at density 1"),
            0, 1e4);
    t.add(&EmissionAbsorption::extinctionRatio, "extinction_ratio", T::Colour, "",
          "relative extinction per band (R, G, B)")
        .min = SchemaBound{0.0, true};
    t.add(&EmissionAbsorption::dustColor, "dust_color", T::Colour, "linear RGB",
          "faint glow of the dust, per unit density");
    t.add(&EmissionAbsorption::emissionColor, "emission_color", T::Colour, "linear RGB",
          "colour of the ionised gas");
    between(t.add(&EmissionAbsorption::emissionStrength, "emission_strength", T::Number, "",
                  "brightness of the ionised gas"),
            0, 1e6);

    addReflectionKeys(t);

    t.add(&StarFieldSettings::catalog, "catalog", T::String, "path",
          "star catalogue (KStars stars.dat or the CSV format of catalogs/stars/README.md), "
          "relative to the scene file's folder; \"\" draws only the [[star]] entries");
    between(t.add(&StarFieldSettings::magLimit, "mag_limit", T::Number, "mag",
                  "catalogue stars fainter than this apparent V magnitude (seen from the Sun) "
                  "are left out"),
            -30, 30);
    between(t.add(&StarFieldSettings::brightness, "brightness", T::Number, "stops",
                  "every star's flux (catalogue and [[star]]) is scaled by 2^brightness"),
            -20, 20);
    t.add(&StarFieldSettings::enabled, "enabled", T::Bool, "",
          "false hides the catalogue and every [[star]]");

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

    addMilkyWayKeys(t);
    addLodKeys(t);
    addHiiRegionKeys(t);

    t.add(&CatalogSettings::nebulae, "nebulae", T::String, "path",
          "nebula catalogue (CSV, see catalogs/README.md), relative to the scene file's folder; "
          "\"\" looks for catalogs/nebulae.csv in the scene file's folder and then in each "
          "folder above it");

    std::vector<SchemaKey> keys = t.take();
    for (SchemaKey& key : keys) {
        // Colours are radiances or ratios: never negative.
        if (key.type == T::Colour && !key.min) key.min = SchemaBound{0.0, false};
    }
    return keys;
}

std::vector<SchemaRule> makeRules() {
    std::vector<SchemaRule> rules;
    rules.push_back({SchemaSection::Camera,
                     {"look_at", "position"},
                     "`look_at` differs from `position`",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const CameraSettings& c = scene.camera;
                         if (c.lookAt != c.position) return {};
                         return "expected look_at to differ from position, got both " +
                                formatVec3(c.position);
                     }});
    rules.push_back({SchemaSection::Camera,
                     {"up", "look_at", "position"},
                     "`up` is not parallel to the view direction `look_at - position`",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const CameraSettings& c = scene.camera;
                         const glm::dvec3 view = c.lookAt - c.position;
                         const double lengths = glm::length(view) * glm::length(c.up);
                         // Zero view or up is reported by its own check; not finite (positions
                         // near 1e308) cannot be judged and is left to the renderer.
                         if (!(lengths > 0.0) || !std::isfinite(lengths)) return {};
                         const double sine = glm::length(glm::cross(view, c.up)) / lengths;
                         if (sine > 1e-6) return {};
                         return "expected up not parallel to the view direction, got up " +
                                formatVec3(c.up) +
                                " along look_at - position = " + formatVec3(view);
                     }});
    rules.push_back({SchemaSection::Render,
                     {"histogram_low_percentile", "histogram_high_percentile"},
                     "`histogram_low_percentile` < `histogram_high_percentile`",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const RenderSettings& r = scene.render;
                         if (r.histogramLowPercentile < r.histogramHighPercentile) return {};
                         return "expected histogram_low_percentile < histogram_high_percentile, "
                                "got " + formatNumber(r.histogramLowPercentile) + " >= " +
                                formatNumber(r.histogramHighPercentile);
                     }});
    rules.push_back({SchemaSection::Clock,
                     {"begin_myr", "end_myr"},
                     "`begin_myr` < `end_myr` when both are given",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const ClockSettings& c = scene.clock;
                         if (!c.beginMyr || !c.endMyr || *c.beginMyr < *c.endMyr) return {};
                         return "expected begin_myr < end_myr, got " + formatNumber(*c.beginMyr) +
                                " >= " + formatNumber(*c.endMyr);
                     }});
    rules.push_back({SchemaSection::HiiRegion,
                     {"time_steps", "time_span_myr"},
                     "`time_span_myr` > 0 with more than one time step",
                     [](const Scene&, const NebulaSettings& nebula) -> std::string {
                         const HiiRegionSettings& h = nebula.hiiRegion;
                         if (h.timeSteps <= 1 || h.timeSpanMyr > 0.0) return {};
                         return "expected time_span_myr > 0 for " + std::to_string(h.timeSteps) +
                                " time steps, got " + formatNumber(h.timeSpanMyr);
                     }});
    rules.push_back({SchemaSection::HiiRegion,
                     {"shell_sound_speed_kms", "sound_speed_kms"},
                     "`shell_sound_speed_kms` <= `sound_speed_kms`",
                     [](const Scene&, const NebulaSettings& nebula) -> std::string {
                         const HiiRegionParams& p = nebula.hiiRegion.params;
                         if (p.shellSoundSpeedKms <= p.soundSpeedKms) return {};
                         return "expected shell_sound_speed_kms <= sound_speed_kms, got " +
                                formatNumber(p.shellSoundSpeedKms) + " > " +
                                formatNumber(p.soundSpeedKms);
                     }});
    rules.push_back({SchemaSection::Nebula,
                     {"data"},
                     "`data` and [nebula.hii_region] exclude each other",
                     [](const Scene&, const NebulaSettings& nebula) -> std::string {
                         if (nebula.dataFile.empty() || !nebula.hiiRegion.present) return {};
                         return "expected either `data` or [nebula.hii_region], got both (data = " +
                                quoteForMessage(nebula.dataFile) + ")";
                     }});
    rules.push_back({SchemaSection::Generator,
                     {"cavity_radius", "shell_radius"},
                     "`cavity_radius` < `shell_radius` (the cavity lies inside the shell)",
                     [](const Scene&, const NebulaSettings& nebula) -> std::string {
                         const GeneratorParams& g = nebula.generator;
                         if (g.cavityRadius < g.shellRadius) return {};
                         return "expected cavity_radius < shell_radius, got " +
                                formatNumber(g.cavityRadius) + " >= " + formatNumber(g.shellRadius);
                     }});
    rules.push_back({SchemaSection::Stars,
                     {"catalog"},
                     "`catalog`, when not empty, names an existing file (relative paths from "
                     "the scene file's folder)",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const std::string& catalog = scene.stars.catalog;
                         if (catalog.empty()) return {};
                         const std::string path = resolveScenePath(scene, catalog);
                         std::error_code ec;
                         if (std::filesystem::is_regular_file(path, ec)) return {};
                         return "expected an existing star catalogue file, got " +
                                quoteForMessage(catalog) + " (looked for " +
                                quoteForMessage(path) + ")";
                     }});
    rules.push_back({SchemaSection::MilkyWay,
                     {"image", "enabled"},
                     "`image` names an existing file (relative paths from the scene file's "
                     "folder; when \"\", catalogs/sky/milkyway.png is found in the scene file's "
                     "folder or a folder above it)",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         if (!scene.milkyWay.enabled) return {};
                         return findMilkyWayImage(scene).error;
                     }});
    return rules;
}

std::string describeBounds(const SchemaKey& key) {
    // Bounds read as plain numbers ("> 0"), whichever type the key has.
    auto number = [](double v) {
        return v == std::floor(v) && std::fabs(v) < 1e15 ? std::to_string(static_cast<int64_t>(v))
                                                         : formatNumber(v);
    };
    if (key.min && key.max && !key.min->exclusive && !key.max->exclusive)
        return "from " + number(key.min->value) + " to " + number(key.max->value);
    std::string text;
    if (key.min) text += (key.min->exclusive ? "> " : ">= ") + number(key.min->value);
    if (key.max) {
        if (!text.empty()) text += " and ";
        text += (key.max->exclusive ? "< " : "<= ") + number(key.max->value);
    }
    return text;
}

}  // namespace

const std::vector<std::string>& toneMapChoices() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (ToneMap op : kToneMaps) out.emplace_back(toneMapName(op));
        return out;
    }();
    return names;
}

const std::vector<std::string>& opticsModelChoices() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (OpticsModel model : kOpticsModels) out.emplace_back(opticsModelName(model));
        return out;
    }();
    return names;
}

const char* opticsModelName(OpticsModel model) {
    return model == OpticsModel::EmissionAbsorption ? "emission_absorption"
                                                    : "reflection_emission";
}

const std::vector<std::string>& clockModeChoices() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (ClockMode mode : kClockModes) out.emplace_back(clockModeName(mode));
        return out;
    }();
    return names;
}

const char* clockModeName(ClockMode mode) {
    switch (mode) {
        case ClockMode::Loop:
            return "loop";
        case ClockMode::Once:
            return "once";
        case ClockMode::Bounce:
            return "bounce";
    }
    return "loop";
}

const std::vector<SchemaSectionInfo>& sceneSchemaSections() {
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
        {S::Star, S::Top, "star", "[[star]]", true, false,
         "one table per star given directly in the scene, zero or more (drawn whether or not "
         "[stars] names a catalogue)"},
    };
    return sections;
}

const std::vector<SchemaKey>& sceneSchemaKeys() {
    static const std::vector<SchemaKey> keys = makeKeys();
    return keys;
}

const std::vector<SchemaRule>& sceneSchemaRules() {
    static const std::vector<SchemaRule> rules = makeRules();
    return rules;
}

const SchemaSectionInfo& schemaSectionInfo(SchemaSection section) {
    for (const SchemaSectionInfo& info : sceneSchemaSections())
        if (info.section == section) return info;
    throw std::logic_error("schemaSectionInfo: section missing from the schema table");
}

std::string schemaSectionPath(SchemaSection section) {
    const SchemaSectionInfo& info = schemaSectionInfo(section);
    if (section == SchemaSection::Top) return {};
    const std::string parent = schemaSectionPath(info.parent);
    return parent.empty() ? info.name : parent + "." + info.name;
}

std::string describeExpectation(const SchemaKey& key) {
    if (!key.expectationOverride.empty()) return key.expectationOverride;
    switch (key.type) {
        case SchemaType::Int: {
            const std::string bounds = describeBounds(key);
            std::string text = key.powerOfTwo ? "a power of two" : "an integer";
            return bounds.empty() ? text : text + " " + bounds;
        }
        case SchemaType::Number: {
            const std::string bounds = describeBounds(key);
            return bounds.empty() ? "a finite number" : "a number " + bounds;
        }
        case SchemaType::Bool:
            return "true or false";
        case SchemaType::Angle:
            return std::string(key.angleKind == AngleKind::RightAscension
                                   ? "a right ascension (\"05h35m17.3s\" or degrees"
                                   : "a declination (\"-05d23m28s\" or degrees") +
                   (describeBounds(key).empty() ? "" : " " + describeBounds(key)) + ")";
        case SchemaType::String: {
            if (key.choices.empty()) return key.nonEmpty ? "a non-empty string" : "a string";
            std::string text = "one of ";
            for (size_t i = 0; i < key.choices.size(); ++i)
                text += (i ? ", " : "") + quoteForMessage(key.choices[i]);
            return text;
        }
        case SchemaType::Vec3:
        case SchemaType::Colour: {
            std::string text = "an array of 3 numbers";
            const std::string bounds = describeBounds(key);
            if (!bounds.empty()) text += ", each " + bounds;
            if (key.nonZero) text += ", not all zero";
            return text;
        }
    }
    return "a value";
}

std::string formatSchemaValue(const SchemaValue& value) {
    struct Formatter {
        std::string operator()(int64_t v) const { return std::to_string(v); }
        std::string operator()(double v) const { return formatNumber(v); }
        std::string operator()(bool v) const { return v ? "true" : "false"; }
        std::string operator()(const std::string& v) const { return quoteForMessage(v, 200); }
        std::string operator()(const glm::dvec3& v) const { return formatVec3(v); }
    };
    return std::visit(Formatter{}, value);
}

std::string minimalSceneExample() {
    return "format = 1\n"
           "\n"
           "[render]\n"
           "width = 256\n"
           "height = 256\n"
           "tone_map = \"aces\"\n"
           "\n"
           "[camera]\n"
           "position = [0.0, -30.0, 5.0]\n"
           "look_at = [0.0, 0.0, 0.0]\n"
           "\n"
           "[[nebula]]\n"
           "name = \"bubble\"\n"
           "size_pc = 12.0\n"
           "\n"
           "[nebula.generator]\n"
           "seed = 7\n"
           "resolution = 64\n"
           "\n"
           "[nebula.dust]\n"
           "density_scale = 6.0\n"
           "\n"
           "[[nebula.star]]\n"
           "temperature_k = 25000.0\n"
           "luminosity_lsun = 20000.0\n";
}

}  // namespace nebula
