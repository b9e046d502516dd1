// [nebula.hii_region]: data/HiiRegionGenerator.h (the physics), ranges as checkHiiRegionParams.

#include "scene/SceneSchemaTable.h"
#include "scene/SceneText.h"

namespace nebula {

template <>
struct SchemaPart<HiiRegionSettings> {
    static constexpr SchemaSection section = SchemaSection::HiiRegion;
    static HiiRegionSettings& of(Scene&, NebulaSettings& nebula) { return nebula.hiiRegion; }
};

template <>
struct SchemaPart<HiiRegionParams> {
    static constexpr SchemaSection section = SchemaSection::HiiRegion;
    static HiiRegionParams& of(Scene&, NebulaSettings& nebula) { return nebula.hiiRegion.params; }
};

void addHiiRegionKeys(KeyTable& t)
{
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
    between(
        t.add(&HiiRegionParams::mach, "mach", T::Number, "",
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

void addHiiRegionRules(std::vector<SchemaRule>& rules)
{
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
}

}  // namespace nebula
