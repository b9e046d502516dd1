// SceneValidator: walking the TOML tables against the schema, unknown keys and tables, and the
// collection of errors (SceneValidator.h).

#include "scene/SceneValidator.h"

#include <algorithm>
#include <climits>

#include "scene/SceneText.h"

namespace nebula {

namespace {

// A hostile file can hold millions of errors; nobody reads past the first hundred.
constexpr size_t kMaxReportedErrors = 100;

std::string keyForMessage(std::string_view key) { return "'" + escapeForMessage(key) + "'"; }

const SchemaKey* findKey(SchemaSection section, std::string_view name)
{
    for (const SchemaKey& key : sceneSchemaKeys())
        if (key.section == section && key.name == name) return &key;
    return nullptr;
}

const SchemaSectionInfo* findChild(SchemaSection section, std::string_view name)
{
    for (const SchemaSectionInfo& info : sceneSchemaSections())
        if (info.section != SchemaSection::Top && info.parent == section && info.name == name)
            return &info;
    return nullptr;
}

const SectionLoader* sectionLoaderOf(SchemaSection section)
{
    for (const SectionLoader& loader : sceneSectionLoaders())
        if (loader.section == section) return &loader;
    return nullptr;
}

}  // namespace

Place placeOf(const toml::source_region& region)
{
    return {static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

Place placeOf(const toml::node& node) { return placeOf(node.source()); }

Place placeOf(const toml::key& key, const toml::node& node)
{
    return key.source().begin.line ? placeOf(key.source()) : placeOf(node);
}

std::string joinPath(const std::string& prefix, const std::string& name)
{
    return prefix.empty() ? name : prefix + "." + name;
}

void SceneValidator::validate(const toml::table& root)
{
    NebulaSettings unused;
    readTable(root, SchemaSection::Top, "", unused);
    // After every table is read: toml++ visits [camera] before [catalogs] (key order).
    for (const SectionLoader& loader : sceneSectionLoaders())
        if (loader.resolve) loader.resolve(*this, root);
}

void SceneValidator::finish()
{
    trimErrors(kMaxReportedErrors);
    if (_dropped > 0)
        _result.errors.push_back({_result.scene.sourcePath, 0, 0, "",
                                  std::to_string(_dropped) + " more errors not shown"});
}

void SceneValidator::report(Place at, std::string keyPath, std::string message)
{
    _result.errors.push_back(
        {_result.scene.sourcePath, at.line, at.column, std::move(keyPath), std::move(message)});
    // toml++ iterates tables in key order, not file order, so the first errors in the file
    // are only known at the end; sorting and trimming now and then bounds the memory.
    if (_result.errors.size() >= 4 * kMaxReportedErrors) trimErrors(kMaxReportedErrors);
}

void SceneValidator::trimErrors(size_t keep)
{
    auto order = [](const SceneError& e) {
        return std::make_pair(e.line > 0 ? e.line : INT_MAX, e.column);
    };
    std::stable_sort(_result.errors.begin(), _result.errors.end(),
                     [&](const SceneError& a, const SceneError& b) { return order(a) < order(b); });
    if (_result.errors.size() > keep) {
        _dropped += _result.errors.size() - keep;
        _result.errors.resize(keep);
    }
}

void SceneValidator::readTable(const toml::table& table, SchemaSection section,
                               const std::string& path, NebulaSettings& nebula)
{
    std::set<std::string> present, failed;
    for (auto&& [key, node] : table) {
        const std::string name(key.str());
        // Key names come from the file: the path that goes into messages must be printable.
        const std::string keyPath = joinPath(path, escapeForMessage(name, 64));
        present.insert(name);
        if (const SchemaKey* spec = findKey(section, name)) {
            SchemaValue value;
            if (readValue(node, *spec, keyPath, value)) {
                spec->store(_result.scene, nebula, value);
                if (spec->unique)
                    noteNebulaName(std::get<std::string>(value), placeOf(node),
                                   _result.scene.nebulae.size());
            } else {
                failed.insert(name);
            }
        } else if (const SchemaSectionInfo* child = findChild(section, name)) {
            readChild(key, node, *child, keyPath, nebula);
        } else {
            reportUnknown(key, node, section, path);
        }
    }

    const Place tablePlace = section == SchemaSection::Top ? Place{} : placeOf(table);
    const SchemaSectionInfo& info = schemaSectionInfo(section);
    for (const SchemaKey& key : sceneSchemaKeys())
        if (key.section == section && key.required && !present.count(key.name))
            report(tablePlace, path, "missing required key '" + key.name + "' in " + info.header);
    for (const SchemaSectionInfo& child : sceneSchemaSections())
        if (child.section != section && child.parent == section && child.required &&
            !present.count(child.name))
            report(tablePlace, path, "missing required table " + child.header);

    const SectionLoader* loader = sectionLoaderOf(section);
    if (!(loader && loader->rulesWaitForResolve && loader->rulesWaitForResolve(table)))
        checkRules(table, section, path, nebula, present, failed);
}

void SceneValidator::readChild(const toml::key& key, const toml::node& node,
                               const SchemaSectionInfo& child, const std::string& keyPath,
                               NebulaSettings& nebula)
{
    const SectionLoader* loader = sectionLoaderOf(child.section);
    if (!child.array) {
        if (const toml::table* t = node.as_table()) {
            if (loader && loader->beginTable) loader->beginTable(_result.scene, nebula);
            readTable(*t, child.section, keyPath, nebula);
        } else {
            report(placeOf(key, node), keyPath,
                   "expected a table " + child.header + ", got " + describeFound(node));
        }
        return;
    }
    const toml::array* array = node.as_array();
    if (!array) {
        std::string message =
            "expected an array of tables " + child.header + ", got " + describeFound(node);
        if (node.is_table())
            message += " (write " + child.header + " for each one, not [" + child.name + "])";
        report(placeOf(key, node), keyPath, message);
        return;
    }
    for (size_t i = 0; i < array->size(); ++i) {
        const toml::node& element = *array->get(i);
        const std::string elementPath = keyPath + "[" + std::to_string(i) + "]";
        if (child.section == SchemaSection::Nebula) {
            // Each [[nebula]] is read into its own settings, which the keys of its sub-tables
            // store into too; kept even when invalid, so that nebula[i] in messages is
            // scene.nebulae[i].
            NebulaSettings settings;
            readArrayElement(element, child, elementPath, settings);
            _result.scene.nebulae.push_back(std::move(settings));
            continue;
        }
        if (loader && loader->beginTable) loader->beginTable(_result.scene, nebula);
        readArrayElement(element, child, elementPath, nebula);
        if (loader && loader->afterElement)
            loader->afterElement(*this, element, elementPath, i, array->size());
    }
}

void SceneValidator::readArrayElement(const toml::node& element, const SchemaSectionInfo& child,
                                      const std::string& elementPath, NebulaSettings& nebula)
{
    if (const toml::table* t = element.as_table())
        readTable(*t, child.section, elementPath, nebula);
    else
        report(placeOf(element), elementPath, "expected a table, got " + describeFound(element));
}

void SceneValidator::reportUnknown(const toml::key& key, const toml::node& node,
                                   SchemaSection section, const std::string& path)
{
    const SchemaSectionInfo& info = schemaSectionInfo(section);
    const std::string name(key.str());
    const std::string sectionPath = schemaSectionPath(section);
    auto headerOf = [&](const std::string& child) {
        return "[" + joinPath(sectionPath, child) + "]";
    };

    std::vector<std::string> keyNames, childNames;
    for (const SchemaKey& k : sceneSchemaKeys())
        if (k.section == section) keyNames.push_back(k.name);
    for (const SchemaSectionInfo& c : sceneSchemaSections())
        if (c.section != SchemaSection::Top && c.parent == section) childNames.push_back(c.name);

    const bool isTable = node.is_table() || node.is_array_of_tables();
    std::string message = isTable ? "unknown table " + headerOf(escapeForMessage(name))
                                  : "unknown key " + keyForMessage(name);
    message += section == SchemaSection::Top ? " at top level" : " in " + info.header;

    std::vector<std::string> all = keyNames;
    all.insert(all.end(), childNames.begin(), childNames.end());
    const std::string guess = closestName(name, all);
    if (!guess.empty()) {
        const bool guessIsTable =
            std::find(childNames.begin(), childNames.end(), guess) != childNames.end();
        message += "; did you mean " + (guessIsTable ? headerOf(guess) : "'" + guess + "'") + "?";
    } else if (!isTable) {
        // `steps = 64` above every table header lands at the top level, not in [render].
        for (const SchemaKey& k : sceneSchemaKeys())
            if (k.name == name && k.section != section) {
                message += k.section == SchemaSection::Top
                               ? "; it belongs at the top level, before any table"
                               : "; it belongs in " + schemaSectionInfo(k.section).header;
                break;
            }
    }
    report(placeOf(key, node), joinPath(path, escapeForMessage(name, 64)), message);
}

}  // namespace nebula
