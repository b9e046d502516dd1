// [[nebula]] with its [nebula.generator] (the procedural volume) and [nebula.optics] (the
// emission_absorption model). The reflection model's tables are in SceneSchemaReflection.cpp.

#include "scene/SceneSchemaTable.h"
#include "scene/SceneText.h"

namespace nebula {

template <>
struct SchemaPart<NebulaSettings> {
    static constexpr SchemaSection section = SchemaSection::Nebula;
    static NebulaSettings& of(Scene&, NebulaSettings& nebula) { return nebula; }
};

template <>
struct SchemaPart<GeneratorParams> {
    static constexpr SchemaSection section = SchemaSection::Generator;
    static GeneratorParams& of(Scene&, NebulaSettings& nebula) { return nebula.generator; }
};

template <>
struct SchemaPart<EmissionAbsorption> {
    static constexpr SchemaSection section = SchemaSection::Optics;
    static EmissionAbsorption& of(Scene&, NebulaSettings& nebula) { return nebula.optics; }
};

void addNebulaKeys(KeyTable& t)
{
    using T = SchemaType;
    SchemaKey& name = t.add(&NebulaSettings::name, "name", T::String, "",
                            "names the nebula in messages and in the viewer; required unless "
                            "`catalog` is given (then it defaults to the catalogue name)");
    name.nonEmpty = true;
    name.unique = true;
    withoutDefault(name);
    t.add(&NebulaSettings::position, "position", T::Vec3, "pc",
          "centre of the volume cube (ICRS Cartesian from the Sun); exactly one of `position`, "
          "`catalog`, `ra`/`dec` and `galactic_l_deg`/`galactic_b_deg` may be given");
    SchemaKey& catalog =
        t.add(&NebulaSettings::catalog, "catalog", T::String, "",
              "place the nebula as the nebula catalogue ([catalogs]) says, by any of its ids "
              "(\"M42\", \"NGC 1976\", \"Orion Nebula\"): position from its RA/Dec and "
              "distance (or `distance_pc`, which overrides the catalogue's), `size_pc` (unless "
              "given) from its major angular size");
    catalog.nonEmpty = true;
    withoutDefault(catalog);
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
}

void addNebulaRules(std::vector<SchemaRule>& rules)
{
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
}

}  // namespace nebula
