// The schema table against itself and the loader: defaults satisfy their own constraints,
// every key refuses a wrong type, and docs/scene-reference.md is what the table generates.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "SceneTestUtil.h"
#include "scene/SceneLoader.h"
#include "scene/SceneSchema.h"

namespace nebula {
namespace {

using test::allErrors;

std::string headerLine(SchemaSection section)
{
    return section == SchemaSection::Top ? "" : schemaSectionInfo(section).header + "\n";
}

// The keys a [[star]] must have, as lines, leaving out `except` (the key under test).
std::string requiredStarKeysExcept(const std::string& except)
{
    std::string text;
    if (except != "position") text += "position = [0.0, 0.0, 0.0]\n";
    if (except != "abs_mag") text += "abs_mag = 1.0\n";
    return text;
}

// A scene file with the schema's own default for every key (and a name, which has none). The
// [nebula.optics] table belongs to the other optics model than the default and is left out. A
// flight needs two keys that differ: [[flight.key]] is written twice, the second a second later
// and elsewhere, each with every default.
std::string sceneOfDefaults()
{
    std::string text;
    for (const SchemaSectionInfo& info : sceneSchemaSections()) {
        if (info.section == SchemaSection::Optics) continue;
        // [nebula.photograph] replaces [nebula.generator] and [nebula.hii_region] and needs a
        // catalogue nebula: PhotographKeysTest writes its defaults out.
        if (info.section == SchemaSection::Photograph) continue;
        const int copies = info.section == SchemaSection::FlightKey ? 2 : 1;
        for (int copy = 0; copy < copies; ++copy) {
            text += headerLine(info.section);
            if (info.section == SchemaSection::Nebula) text += "name = \"defaults\"\n";
            if (info.section == SchemaSection::Star) text += requiredStarKeysExcept("");
            if (info.section == SchemaSection::FlightKey)
                text +=
                    copy == 0 ? "time_s = 0.0\n" : "time_s = 1.0\nposition = [0.0, -20.0, 0.0]\n";
            for (const SchemaKey& key : sceneSchemaKeys())
                if (key.section == info.section && key.defaultValue)
                    text += key.name + " = " + formatSchemaValue(*key.defaultValue) + "\n";
        }
    }
    return text;
}

TEST(SceneSchema, DefaultsWrittenOutLoadWithoutErrors)
{
    const std::string text = sceneOfDefaults();
    const SceneLoadResult result = loadSceneString(text, "defaults.toml");
    EXPECT_TRUE(result.ok()) << text << allErrors(result);
    ASSERT_EQ(result.scene.nebulae.size(), 1u);

    // Writing every default out and reading it back must give the default structs.
    const Scene d;
    const NebulaSettings n;
    const Scene& s = result.scene;
    EXPECT_EQ(s.render.toneMap, d.render.toneMap);
    EXPECT_EQ(s.render.jitter, d.render.jitter);
    EXPECT_EQ(s.camera.position, d.camera.position);
    EXPECT_EQ(s.camera.fovDegrees, d.camera.fovDegrees);
    EXPECT_EQ(s.nebulae[0].generator.cavityRadius, n.generator.cavityRadius);
    EXPECT_EQ(s.nebulae[0].optics.dustColor, n.optics.dustColor);
    EXPECT_EQ(s.nebulae[0].optics.emissionStrength, n.optics.emissionStrength);
    EXPECT_TRUE(s.stars.present);
    EXPECT_EQ(s.stars.magLimit, d.stars.magLimit);
    EXPECT_EQ(s.stars.enabled, d.stars.enabled);
    ASSERT_EQ(s.starList.size(), 1u);
    EXPECT_EQ(s.starList[0].bv, StarSettings{}.bv);
}

TEST(SceneSchema, DefaultsComeFromTheStructs)
{
    auto defaultOf = [](SchemaSection section, const std::string& name) -> SchemaValue {
        for (const SchemaKey& key : sceneSchemaKeys())
            if (key.section == section && key.name == name && key.defaultValue)
                return *key.defaultValue;
        ADD_FAILURE() << "no default for " << name;
        return int64_t{0};
    };
    const Scene scene;
    const NebulaSettings nebula;
    EXPECT_EQ(std::get<int64_t>(defaultOf(SchemaSection::Render, "steps")), scene.render.steps);
    EXPECT_EQ(std::get<std::string>(defaultOf(SchemaSection::Render, "tone_map")), "aces");
    EXPECT_EQ(std::get<glm::dvec3>(defaultOf(SchemaSection::Camera, "position")),
              scene.camera.position);
    EXPECT_EQ(std::get<double>(defaultOf(SchemaSection::Nebula, "size_pc")), nebula.sizePc);
    EXPECT_EQ(std::get<int64_t>(defaultOf(SchemaSection::Generator, "resolution")),
              nebula.generator.resolution);
    EXPECT_EQ(std::get<double>(defaultOf(SchemaSection::Optics, "density_scale")),
              nebula.optics.densityScale);
}

TEST(SceneSchema, EveryKeyRefusesAWrongType)
{
    for (const SchemaKey& key : sceneSchemaKeys()) {
        const SchemaSection section = key.section;
        std::string text = section == SchemaSection::Camera ? "" : "[camera]\n";
        std::string keyPath = key.name;
        // The nebula's own keys and those of every table inside [[nebula]].
        if (section == SchemaSection::Nebula ||
            schemaSectionInfo(section).parent == SchemaSection::Nebula) {
            text += "[[nebula]]\n";
            if (key.name != "name" || section != SchemaSection::Nebula) text += "name = \"n\"\n";
            // [nebula.optics] is read only with the emission-absorption model.
            if (section == SchemaSection::Optics)
                text += "optics_model = \"emission_absorption\"\n";
            // [nebula.photograph] is fitted to a catalogue nebula.
            if (section == SchemaSection::Photograph)
                text = "[catalogs]\nnebulae = \"" + std::string(NEBULA_TESTS_DIR) +
                       "/../catalogs/nebulae.csv\"\n" + text + "catalog = \"M42\"\n";
            keyPath = "nebula[0]." +
                      std::string(section == SchemaSection::Nebula ? ""
                                  : section == SchemaSection::NebulaStar
                                      ? "star[0]."
                                      : schemaSectionInfo(section).name + ".") +
                      key.name;
        } else if (section == SchemaSection::Star) {
            keyPath = "star[0]." + key.name;
        } else if (section == SchemaSection::FlightKey) {
            keyPath = "flight.key[0]." + key.name;
        } else if (section != SchemaSection::Top) {
            keyPath = schemaSectionInfo(section).name + "." + key.name;
        }
        if (section != SchemaSection::Top && section != SchemaSection::Nebula)
            text += headerLine(section);
        if (section == SchemaSection::Star) text += requiredStarKeysExcept(key.name);
        if (section == SchemaSection::FlightKey && key.name != "time_s") text += "time_s = 0.0\n";
        // A date is no key's type. Top-level keys must come before the first table.
        const std::string line = key.name + " = 1979-05-27\n";
        text = section == SchemaSection::Top ? line + text : text + line;

        const SceneLoadResult result = loadSceneString(text, "type.toml");
        ASSERT_EQ(result.errors.size(), 1u) << text << allErrors(result);
        EXPECT_EQ(result.errors[0].keyPath, keyPath) << text;
        EXPECT_NE(
            result.errors[0].message.find("expected " + describeExpectation(key) + ", got a date"),
            std::string::npos)
            << text << allErrors(result);
    }
}

TEST(SceneSchema, EveryKeyHasDescriptionAndExpectation)
{
    for (const SchemaKey& key : sceneSchemaKeys()) {
        EXPECT_FALSE(key.description.empty()) << key.name;
        EXPECT_FALSE(describeExpectation(key).empty()) << key.name;
        EXPECT_TRUE(key.store) << key.name;
        EXPECT_EQ(key.required || key.noDefault, !key.defaultValue.has_value()) << key.name;
        EXPECT_FALSE(key.required && key.noDefault) << key.name;
    }
}

TEST(SceneSchema, ToneMapChoicesAreThePhysicsNames)
{
    const std::vector<std::string> expected = {"linear", "reinhard", "aces"};
    EXPECT_EQ(toneMapChoices(), expected);
    for (size_t i = 0; i < expected.size(); ++i) {
        const SceneLoadResult result = loadSceneString(
            "[render]\ntone_map = \"" + expected[i] + "\"\n[camera]\n", "tone.toml");
        ASSERT_TRUE(result.ok()) << allErrors(result);
        EXPECT_EQ(static_cast<size_t>(result.scene.render.toneMap), i);
    }
}

TEST(SceneSchema, ExpectationsReadNaturally)
{
    auto find = [](SchemaSection section, const std::string& name) -> const SchemaKey& {
        for (const SchemaKey& key : sceneSchemaKeys())
            if (key.section == section && key.name == name) return key;
        throw std::runtime_error("no key " + name);
    };
    EXPECT_EQ(describeExpectation(find(SchemaSection::Render, "width")),
              "an integer from 16 to 16384");
    EXPECT_EQ(describeExpectation(find(SchemaSection::Nebula, "size_pc")),
              "a number > 0 and <= 100000");
    EXPECT_EQ(describeExpectation(find(SchemaSection::Generator, "resolution")),
              "a power of two from 16 to 512");
    EXPECT_EQ(describeExpectation(find(SchemaSection::Optics, "extinction_ratio")),
              "an array of 3 numbers, each > 0");
    EXPECT_EQ(describeExpectation(find(SchemaSection::Render, "jitter")), "true or false");
    EXPECT_EQ(describeExpectation(find(SchemaSection::Animation, "orbit_deg")), "a finite number");
}

TEST(SceneSchema, MinimalExampleLoads)
{
    const SceneLoadResult result = loadSceneString(minimalSceneExample(), "example.toml");
    EXPECT_TRUE(result.ok()) << allErrors(result);
    ASSERT_EQ(result.scene.nebulae.size(), 1u);
}

TEST(SceneReference, MarkdownMentionsEveryKeyAndTable)
{
    const std::string markdown = sceneSchemaMarkdown();
    for (const SchemaKey& key : sceneSchemaKeys())
        EXPECT_NE(markdown.find("| `" + key.name + "` |"), std::string::npos) << key.name;
    for (const SchemaSectionInfo& info : sceneSchemaSections()) {
        if (info.section == SchemaSection::Top) continue;
        EXPECT_NE(markdown.find("## `" + info.header + "`"), std::string::npos) << info.header;
    }
    for (const SchemaRule& rule : sceneSchemaRules())
        EXPECT_NE(markdown.find(rule.description), std::string::npos) << rule.description;
}

// docs/scene-reference.md is generated; this fails when the schema changed and the file did not.
TEST(SceneReference, CommittedDocsMatchTheSchema)
{
    const std::string path = std::string(NEBULA_TESTS_DIR) + "/../docs/scene-reference.md";
    const std::string generated = sceneSchemaMarkdown();

    const char* update = std::getenv("NEBULA_UPDATE_DOCS");
    if (update && std::string(update) == "1") {
        std::ofstream out(path, std::ios::binary);
        out << generated;
        ASSERT_TRUE(out.good()) << "cannot write " << path;
        std::cout << "[SceneReference] wrote " << path << "\n";
        return;
    }

    const char* howToRegenerate =
        "Regenerate it with:\n"
        "  NEBULA_UPDATE_DOCS=1 ./build/tests/nebula_unit_scene --gtest_filter='SceneReference.*'";
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in.good()) << path << " is missing. " << howToRegenerate;
    std::stringstream committed;
    committed << in.rdbuf();
    const std::string text = committed.str();
    if (text == generated) return;

    // Point at the first differing line rather than dumping two whole documents.
    std::istringstream a(text), b(generated);
    std::string lineA, lineB;
    int line = 1;
    while (std::getline(a, lineA) && std::getline(b, lineB) && lineA == lineB) ++line;
    ADD_FAILURE() << path << " is out of date (first difference at line " << line << ").\n"
                  << "  committed: " << lineA << "\n  generated: " << lineB << "\n"
                  << howToRegenerate;
}

}  // namespace
}  // namespace nebula
