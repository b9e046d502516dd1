#pragma once
// The scene file schema as a table in code (OpenSpace's habit): every key with its type, allowed
// values, default, unit and a one-line description. SceneLoader validates against it and
// sceneSchemaMarkdown() turns the same table into docs/scene-reference.md, so the reference can
// never disagree with what the loader accepts. Defaults are read from default-constructed
// structs (Scene.h, GeneratorParams, EmissionAbsorption), not written down twice. Each table's
// keys and rules are declared in its own SceneSchema<Section>.cpp; SceneSchemaTable.h says how.

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "scene/Scene.h"

namespace nebula {

// The scene format this build reads (top-level key `format`).
constexpr int kSceneFormat = 1;

enum class SchemaType {
    Int,     // TOML integer; 128.0 is refused
    Number,  // TOML float or integer, finite
    Bool,
    String,
    Vec3,    // array of 3 finite numbers
    Colour,  // array of 3 finite numbers >= 0 (linear RGB)
    Angle,   // a sky angle: text such as "05h35m17.3s" / "-05d23m28s", or a number in degrees
};

// Which parser of physics/coordinates.h reads an Angle key's text.
enum class AngleKind { RightAscension, Declination };

// Which table a key lives in; Nebula, Generator and Optics repeat once per [[nebula]].
// Stars is [stars]; Star repeats once per [[star]].
enum class SchemaSection {
    Top,
    Render,
    Camera,
    Animation,
    Nebula,
    Generator,
    Optics,
    Dust,
    Emission,
    NebulaStar,
    Stars,
    Star,
    Catalogs,
    MilkyWay,    // [milky_way]
    Lod,         // [lod]
    Clock,       // [clock]
    HiiRegion,   // [nebula.hii_region]
    Flight,      // [flight]
    FlightKey,   // [[flight.key]]
    Overlay,     // [overlay]
    Photograph,  // [nebula.photograph]
};

struct SchemaSectionInfo {
    SchemaSection section;
    SchemaSection parent;   // Top for the top-level tables
    std::string name;       // key in the parent: "generator"
    std::string header;     // as written in a file: "[render]", "[[nebula]]", "[nebula.generator]"
    bool array = false;     // an array of tables ([[nebula]]), zero or more
    bool required = false;  // must appear in every scene file
    std::string description;
};

// Values as read from the file, before they are stored into their struct.
using SchemaValue = std::variant<int64_t, double, bool, std::string, glm::dvec3>;

struct SchemaBound {
    double value = 0.0;
    bool exclusive = false;
};

struct SchemaKey {
    SchemaSection section = SchemaSection::Top;
    std::string name;  // key inside its table: "size_pc"
    SchemaType type = SchemaType::Number;
    std::optional<SchemaBound> min, max;  // for Vec3/Colour: each component
    std::vector<std::string> choices;     // for strings: the only accepted values
    bool powerOfTwo = false;
    AngleKind angleKind = AngleKind::RightAscension;  // for Angle keys
    bool nonZero = false;                             // a Vec3 that must not be [0, 0, 0]
    bool nonEmpty = false;                            // a String that must not be ""
    bool required = false;                            // no default: the file must say it
    // Optional but without a default: absent means "not given" (the sky placement keys, the
    // catalogue ids; a nebula's name, which a catalogue entry can supply).
    bool noDefault = false;
    bool unique = false;              // different in every [[nebula]]
    std::string expectationOverride;  // replaces the generated "expected ..." phrase
    std::string unit;
    std::string description;
    std::optional<SchemaValue> defaultValue;  // empty when required
    // Stores an already validated value into the struct the key belongs to. `nebula` is the
    // [[nebula]] being read (unused by keys outside it); a [[star]] key stores into
    // scene.starList.back(), which the loader appends before reading the table.
    std::function<void(Scene&, NebulaSettings&, const SchemaValue&)> store;
};

// A constraint across keys of one table (cavity_radius < shell_radius). The loader checks it
// once every key it names was read without error.
struct SchemaRule {
    SchemaSection section;
    std::vector<std::string> keys;  // the error is placed at the first of these the file contains
    std::string description;        // for the reference
    // "" when satisfied, otherwise "expected ..., got ..." for the message.
    std::function<std::string(const Scene&, const NebulaSettings&)> check;
};

const std::vector<SchemaSectionInfo>& sceneSchemaSections();
const std::vector<SchemaKey>& sceneSchemaKeys();
const std::vector<SchemaRule>& sceneSchemaRules();

const SchemaSectionInfo& schemaSectionInfo(SchemaSection section);
// Key path prefix of a section, e.g. "nebula.generator"; "" for Top.
std::string schemaSectionPath(SchemaSection section);

// "an integer from 16 to 16384", "a number > 0 and <= 100000", "one of \"linear\", ...":
// what an error message says was expected.
std::string describeExpectation(const SchemaKey& key);
// A value as it would be written in TOML: 512, 0.16, "aces", [0.0, -30.0, 0.0].
std::string formatSchemaValue(const SchemaValue& value);

// The accepted values of the `tone_map` key: physics' toneMapName of every ToneMap.
const std::vector<std::string>& toneMapChoices();
// The accepted values of `histogram_normalization`; physics owns the names.
std::vector<std::string> histogramNormalizationChoices();
// The accepted values of `optics_model`.
const std::vector<std::string>& opticsModelChoices();
const char* opticsModelName(OpticsModel model);
// The accepted values of [clock] `mode`: "loop", "once", "bounce".
const std::vector<std::string>& clockModeChoices();
const char* clockModeName(ClockMode mode);

// A small complete scene, shown in the reference and loaded by its tests.
std::string minimalSceneExample();

// The Markdown reference of the whole schema (docs/scene-reference.md; `nebula info --schema`).
std::string sceneSchemaMarkdown();

}  // namespace nebula
