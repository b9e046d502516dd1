#pragma once
// A small reader for the JSON-like files Stellarium writes by hand (nebulae/default/textures.json):
// objects, arrays, strings with escapes, numbers, true/false/null. Not strict JSON: numbers may
// start with '.' ("-.9794", ".5") or '+', and a trailing comma before '}' or ']' is accepted.
//
// The file is user input (data/InputFile.h), so nothing is trusted: the file size, the nesting
// depth and the number of values are limited before they can exhaust the stack or the memory, and
// every error is a message "FILE:LINE:COLUMN: expected X, found Y" (columns count bytes from 1; a
// tab is one column). Parsing is one pass over the text with no backtracking: it always ends.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace nebula {

struct JsonLimits {
    // textures.json is 0.2 MB and 6 levels deep; these leave ample room and bound a hostile file
    // to ~100 MB of values.
    std::uint64_t maxBytes = 8u << 20;
    std::size_t maxDepth = 32;
    std::size_t maxValues = 1u << 20;
};

struct JsonValue {
    enum class Kind { Null, Bool, Number, String, Array, Object };
    Kind kind = Kind::Null;
    bool boolean = false;
    double number = 0.0;  // always finite
    std::string string;
    std::vector<JsonValue> items;                            // Array
    std::vector<std::pair<std::string, JsonValue>> members;  // Object, in file order
    std::size_t line = 0, column = 0;                        // where the value starts

    bool isNumber() const { return kind == Kind::Number; }
    bool isString() const { return kind == Kind::String; }
    bool isArray() const { return kind == Kind::Array; }
    bool isObject() const { return kind == Kind::Object; }
    // The first member with exactly this key, or null (also when this is not an object).
    const JsonValue* member(std::string_view key) const;
    // The same, ignoring ASCII case: Stellarium's files spell one key "short" and "Short".
    const JsonValue* memberIgnoringCase(std::string_view key) const;
};

const char* jsonKindName(JsonValue::Kind kind);  // "an object", "a number", ...

struct JsonParse {
    bool ok = false;
    std::string error;  // "NAME:LINE:COLUMN: expected ..., found ..."
    JsonValue value;
};

// Parses `text` (one value, whitespace around it); `name` starts every message.
JsonParse parseLenientJson(std::string_view text, const std::string& name,
                           const JsonLimits& limits = {});

// Reads a regular file of at most limits.maxBytes (data/CatalogText.h) and parses it.
JsonParse readLenientJsonFile(const std::string& path, const JsonLimits& limits = {});

}  // namespace nebula
