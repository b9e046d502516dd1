#include "scene/TomlText.h"

#include <cstdio>
#include <sstream>

#include "scene/SceneText.h"

namespace nebula {

namespace {

bool isBareKey(const std::string& key)
{
    if (key.empty()) return false;
    for (const char c : key)
        if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-'))
            return false;
    return true;
}

std::string quoted(const std::string& text)
{
    std::string out = "\"";
    for (const unsigned char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += char(c);
        } else if (c < 0x20 || c == 0x7f) {
            char escape[8];
            std::snprintf(escape, sizeof escape, "\\u%04x", unsigned(c));
            out += escape;
        } else {
            out += char(c);  // UTF-8 passes through: toml++ checked it on reading
        }
    }
    return out + "\"";
}

std::string keyText(const std::string& key) { return isBareKey(key) ? key : quoted(key); }

std::string valueText(const toml::node& node);

std::string arrayText(const toml::array& array)
{
    std::string out = "[";
    for (size_t i = 0; i < array.size(); ++i) out += (i ? ", " : "") + valueText(array[i]);
    return out + "]";
}

// An inline table, for a table inside an array of plain values (scene files have none; kept
// so that any valid TOML round-trips).
std::string inlineTableText(const toml::table& table)
{
    std::string out = "{ ";
    bool first = true;
    for (const auto& [key, node] : table) {
        out += (first ? "" : ", ") + keyText(std::string(key.str())) + " = " + valueText(node);
        first = false;
    }
    return out + (first ? "}" : " }");
}

std::string valueText(const toml::node& node)
{
    if (const auto* s = node.as_string()) return quoted(s->get());
    if (const auto* i = node.as_integer()) return std::to_string(i->get());
    if (const auto* f = node.as_floating_point()) {
        const double v = f->get();
        if (v != v) return "nan";
        if (v == 1.0 / 0.0) return "inf";
        if (v == -1.0 / 0.0) return "-inf";
        return formatNumber(v);
    }
    if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* a = node.as_array()) return arrayText(*a);
    if (const auto* t = node.as_table()) return inlineTableText(*t);
    std::ostringstream other;
    node.visit([&](const auto& value) { other << value; });
    return other.str();
}

bool isArrayOfTables(const toml::node& node)
{
    const toml::array* array = node.as_array();
    return array && !array->empty() && array->is_array_of_tables();
}

void writeTable(std::ostringstream& out, const toml::table& table, const std::string& path)
{
    for (const auto& [key, node] : table)
        if (!node.is_table() && !isArrayOfTables(node))
            out << keyText(std::string(key.str())) << " = " << valueText(node) << "\n";
    for (const auto& [key, node] : table) {
        const std::string name = (path.empty() ? "" : path + ".") + keyText(std::string(key.str()));
        if (const toml::table* sub = node.as_table()) {
            out << "\n[" << name << "]\n";
            writeTable(out, *sub, name);
        } else if (isArrayOfTables(node)) {
            for (const toml::node& element : *node.as_array()) {
                out << "\n[[" << name << "]]\n";
                writeTable(out, *element.as_table(), name);
            }
        }
    }
}

}  // namespace

std::string tomlText(const toml::table& root)
{
    std::ostringstream out;
    writeTable(out, root, "");
    return out.str();
}

}  // namespace nebula
