// sceneSchemaMarkdown(): the schema table written out as docs/scene-reference.md. The committed
// file is compared with this output by a unit test, so edit the table, never the Markdown.

#include <cctype>
#include <sstream>

#include "scene/SceneSchema.h"

namespace nebula {

namespace {

std::string tableHeaderFor(const SchemaSectionInfo& info)
{
    return info.section == SchemaSection::Top ? "Top level" : "`" + info.header + "`";
}

std::string defaultText(const SchemaKey& key)
{
    if (key.noDefault) return "not given";
    if (key.required || !key.defaultValue) return "required";
    return "`" + formatSchemaValue(*key.defaultValue) + "`";
}

std::string expectedText(const SchemaKey& key)
{
    std::string text = describeExpectation(key);
    if (key.unique) text += ", unique among `[[nebula]]`";
    return text;
}

void writeSection(std::ostringstream& out, const SchemaSectionInfo& info)
{
    out << "## " << tableHeaderFor(info) << "\n\n";
    std::string description = info.description;
    if (!description.empty()) description[0] = static_cast<char>(std::toupper(description[0]));
    out << description << ".\n\n";

    out << "| key | expected | default | unit | description |\n";
    out << "| --- | --- | --- | --- | --- |\n";
    for (const SchemaKey& key : sceneSchemaKeys()) {
        if (key.section != info.section) continue;
        out << "| `" << key.name << "` | " << expectedText(key) << " | " << defaultText(key)
            << " | " << key.unit << " | " << key.description << " |\n";
    }
    for (const SchemaSectionInfo& child : sceneSchemaSections()) {
        if (child.section == info.section || child.parent != info.section) continue;
        out << "| `" << child.header << "` | " << (child.array ? "tables" : "a table") << " | "
            << (child.required ? "required" : "optional") << " |  | " << child.description
            << " |\n";
    }

    bool first = true;
    for (const SchemaRule& rule : sceneSchemaRules()) {
        if (rule.section != info.section) continue;
        if (first) out << "\nAlso checked:\n\n";
        first = false;
        out << "- " << rule.description << "\n";
    }
    out << "\n";
}

}  // namespace

std::string sceneSchemaMarkdown()
{
    std::ostringstream out;
    out << "# Scene file reference\n\n"
        << "<!-- Generated from the schema table in src/scene/SceneSchema.cpp by "
           "sceneSchemaMarkdown(); do not edit by hand.\n"
        << "     Regenerate: NEBULA_UPDATE_DOCS=1 ./build/tests/nebula_unit_scene "
           "--gtest_filter='SceneReference.*' -->\n\n"
        << "A scene file is [TOML](https://toml.io/en/v1.0.0). This build reads scene format "
        << kSceneFormat << ". Every key is optional and has the default shown unless it says "
        << "*required*; the `[camera]` table must be present (it may be empty). Numbers may be "
        << "written as integers (`10` for `10.0`) but integers may not be written as numbers "
        << "(`128.0` where an integer is expected is an error); `nan` and `inf` are refused. "
        << "Unknown keys and tables are errors, with a suggestion when the name looks like a "
        << "typo.\n\n"
        << "Every problem is reported, in file order, with its place and key path; nebulae are "
        << "counted from 0 in the order they appear:\n\n"
        << "```\n"
        << "scenes/x.toml:12:11: nebula[2].size_pc: expected a number > 0 and <= 100000, "
           "got -3\n"
        << "```\n\n"
        << "Positions are parsecs in ICRS (J2000) Cartesian coordinates centred on the Sun. "
        << "`nebula info --schema` prints this reference.\n\n"
        << "Example:\n\n"
        << "```toml\n"
        << minimalSceneExample() << "```\n\n";
    for (const SchemaSectionInfo& info : sceneSchemaSections()) writeSection(out, info);
    std::string text = out.str();
    text.pop_back();  // one newline at the end of the file, not two
    return text;
}

}  // namespace nebula
