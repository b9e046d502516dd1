#include "data/LenientJson.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <tuple>

#include "data/CatalogText.h"

namespace nebula {

const JsonValue* JsonValue::member(std::string_view key) const
{
    if (kind != Kind::Object) return nullptr;
    for (const auto& [k, v] : members)
        if (k == key) return &v;
    return nullptr;
}

const JsonValue* JsonValue::memberIgnoringCase(std::string_view key) const
{
    if (kind != Kind::Object) return nullptr;
    const std::string wanted = lowerAscii(key);
    for (const auto& [k, v] : members)
        if (lowerAscii(k) == wanted) return &v;
    return nullptr;
}

const char* jsonKindName(JsonValue::Kind kind)
{
    switch (kind) {
        case JsonValue::Kind::Null:
            return "null";
        case JsonValue::Kind::Bool:
            return "a boolean";
        case JsonValue::Kind::Number:
            return "a number";
        case JsonValue::Kind::String:
            return "a string";
        case JsonValue::Kind::Array:
            return "an array";
        case JsonValue::Kind::Object:
            return "an object";
    }
    return "a value";
}

namespace {

class Parser {
public:
    Parser(std::string_view text, const std::string& name, const JsonLimits& limits)
        : _text(text), _name(name), _limits(limits)
    {
    }

    bool parseDocument(JsonValue& value)
    {
        skipSpace();
        if (!parseValue(value, 0)) return false;
        skipSpace();
        if (_pos < _text.size()) return fail("expected the end of the file after the value");
        return true;
    }

    const std::string& error() const { return _error; }

private:
    std::string_view _text;
    const std::string& _name;
    const JsonLimits& _limits;
    std::size_t _pos = 0, _line = 1, _lineStart = 0;
    std::size_t _values = 0;
    std::string _error;

    std::size_t column() const { return _pos - _lineStart + 1; }

    // What is at the cursor, for messages: "'x'", "end of file", "a newline", "byte 0x01".
    std::string found() const
    {
        if (_pos >= _text.size()) return "the end of the file";
        const unsigned char c = static_cast<unsigned char>(_text[_pos]);
        if (c == '\n' || c == '\r') return "the end of the line";
        if (c < 0x20 || c >= 0x7f) {
            char buf[16];
            std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
            return buf;
        }
        return std::string("'") + char(c) + "'";
    }

    // Messages that say what was found at the cursor get it appended.
    bool fail(const std::string& what, bool sayFound = true)
    {
        if (_error.empty())
            _error = _name + ":" + std::to_string(_line) + ":" + std::to_string(column()) + ": " +
                     what + (sayFound ? ", found " + found() : "");
        return false;
    }

    void advance()
    {
        if (_text[_pos] == '\n') {
            ++_line;
            _lineStart = _pos + 1;
        }
        ++_pos;
    }

    void skipSpace()
    {
        while (_pos < _text.size()) {
            const char c = _text[_pos];
            if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
            advance();
        }
    }

    bool parseValue(JsonValue& value, std::size_t depth)
    {
        if (++_values > _limits.maxValues)
            return fail("more than " + std::to_string(_limits.maxValues) +
                            " values (a hostile or damaged file?)",
                        false);
        value.line = _line;
        value.column = column();
        if (_pos >= _text.size()) return fail("expected a value");
        const char c = _text[_pos];
        if (c == '{' || c == '[') {
            if (depth >= _limits.maxDepth)
                return fail("nesting deeper than " + std::to_string(_limits.maxDepth) + " levels",
                            false);
            return c == '{' ? parseObject(value, depth + 1) : parseArray(value, depth + 1);
        }
        if (c == '"') {
            value.kind = JsonValue::Kind::String;
            return parseString(value.string);
        }
        if (c == '-' || c == '+' || c == '.' || (c >= '0' && c <= '9')) {
            value.kind = JsonValue::Kind::Number;
            return parseNumber(value.number);
        }
        for (const auto& [word, kind, boolean] :
             {std::tuple{"true", JsonValue::Kind::Bool, true},
              std::tuple{"false", JsonValue::Kind::Bool, false},
              std::tuple{"null", JsonValue::Kind::Null, false}}) {
            const std::string_view w(word);
            if (_text.substr(_pos, w.size()) == w) {
                const std::size_t after = _pos + w.size();
                if (after < _text.size() && std::isalnum(static_cast<unsigned char>(_text[after])))
                    break;
                value.kind = kind;
                value.boolean = boolean;
                _pos = after;
                return true;
            }
        }
        return fail("expected a value (an object, array, string, number, true, false or null)");
    }

    bool parseObject(JsonValue& value, std::size_t depth)
    {
        value.kind = JsonValue::Kind::Object;
        const std::string opened = std::to_string(_line) + ":" + std::to_string(column());
        advance();  // '{'
        while (true) {
            skipSpace();
            if (_pos < _text.size() && _text[_pos] == '}') {
                advance();
                return true;
            }
            if (_pos >= _text.size() || _text[_pos] != '"')
                return fail("expected a key in quotes or '}' to close the object opened at " +
                            opened);
            std::string key;
            if (!parseString(key)) return false;
            skipSpace();
            if (_pos >= _text.size() || _text[_pos] != ':')
                return fail("expected ':' after the key \"" + key + "\"");
            advance();
            skipSpace();
            value.members.emplace_back(std::move(key), JsonValue{});
            if (!parseValue(value.members.back().second, depth)) return false;
            skipSpace();
            if (_pos < _text.size() && _text[_pos] == ',') {
                advance();
                continue;
            }
            if (_pos < _text.size() && _text[_pos] == '}') {
                advance();
                return true;
            }
            return fail("expected ',' or '}' to close the object opened at " + opened);
        }
    }

    bool parseArray(JsonValue& value, std::size_t depth)
    {
        value.kind = JsonValue::Kind::Array;
        const std::string opened = std::to_string(_line) + ":" + std::to_string(column());
        advance();  // '['
        while (true) {
            skipSpace();
            if (_pos < _text.size() && _text[_pos] == ']') {
                advance();
                return true;
            }
            value.items.emplace_back();
            if (!parseValue(value.items.back(), depth)) return false;
            skipSpace();
            if (_pos < _text.size() && _text[_pos] == ',') {
                advance();
                continue;
            }
            if (_pos < _text.size() && _text[_pos] == ']') {
                advance();
                return true;
            }
            return fail("expected ',' or ']' to close the array opened at " + opened);
        }
    }

    static void appendUtf8(std::string& out, std::uint32_t cp)
    {
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xc0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3f));
        } else if (cp < 0x10000) {
            out += char(0xe0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3f));
            out += char(0x80 | (cp & 0x3f));
        } else {
            out += char(0xf0 | (cp >> 18));
            out += char(0x80 | ((cp >> 12) & 0x3f));
            out += char(0x80 | ((cp >> 6) & 0x3f));
            out += char(0x80 | (cp & 0x3f));
        }
    }

    bool parseHex4(std::uint32_t& cp)
    {
        cp = 0;
        for (int i = 0; i < 4; ++i) {
            if (_pos >= _text.size()) return fail("expected 4 hex digits after \\u");
            const char c = _text[_pos];
            int d = -1;
            if (c >= '0' && c <= '9') d = c - '0';
            if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
            if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
            if (d < 0) return fail("expected 4 hex digits after \\u");
            cp = cp * 16 + std::uint32_t(d);
            advance();
        }
        return true;
    }

    // A string may not span lines: a raw newline means the closing quote is missing, and saying
    // so at the line where it opened is more useful than at the end of the file.
    bool parseString(std::string& out)
    {
        const std::size_t line = _line, col = column();
        const std::string opened = std::to_string(line) + ":" + std::to_string(col);
        advance();  // '"'
        while (true) {
            if (_pos >= _text.size() || _text[_pos] == '\n' || _text[_pos] == '\r')
                return fail("unterminated string (opened at " + opened + "): expected '\"'");
            const char c = _text[_pos];
            if (c == '"') {
                advance();
                return true;
            }
            if (c == '\0') return fail("expected text or '\"' in the string opened at " + opened);
            if (c != '\\') {
                out += c;
                advance();
                continue;
            }
            advance();
            if (_pos >= _text.size())
                return fail("unterminated string (opened at " + opened + "): expected '\"'");
            const char e = _text[_pos];
            const char* simple = nullptr;
            switch (e) {
                case '"':
                    simple = "\"";
                    break;
                case '\\':
                    simple = "\\";
                    break;
                case '/':
                    simple = "/";
                    break;
                case 'b':
                    simple = "\b";
                    break;
                case 'f':
                    simple = "\f";
                    break;
                case 'n':
                    simple = "\n";
                    break;
                case 'r':
                    simple = "\r";
                    break;
                case 't':
                    simple = "\t";
                    break;
                default:
                    break;
            }
            if (simple) {
                out += simple;
                advance();
                continue;
            }
            if (e != 'u')
                return fail("expected an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
            advance();
            std::uint32_t cp = 0;
            if (!parseHex4(cp)) return false;
            if (cp >= 0xdc00 && cp <= 0xdfff)
                return fail("expected a high surrogate before this low one", false);
            if (cp >= 0xd800 && cp <= 0xdbff) {
                if (_text.substr(_pos, 2) != "\\u")
                    return fail("expected \\u and a low surrogate after a high surrogate");
                advance();
                advance();
                std::uint32_t low = 0;
                if (!parseHex4(low)) return false;
                if (low < 0xdc00 || low > 0xdfff)
                    return fail("expected a low surrogate (\\udc00-\\udfff)", false);
                cp = 0x10000 + ((cp - 0xd800) << 10) + (low - 0xdc00);
            }
            appendUtf8(out, cp);
        }
    }

    // The longest run of number characters, then checked as a whole, so "1.2.3" or "1e" is one
    // "bad number" rather than an odd complaint about what follows it.
    bool parseNumber(double& number)
    {
        const std::size_t start = _pos;
        std::size_t end = _pos;
        while (end < _text.size()) {
            const char c = _text[end];
            if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' ||
                  c == 'E'))
                break;
            ++end;
        }
        const std::string_view token = _text.substr(start, end - start);
        // sign? digits* ('.' digits*)? (e sign? digits+)?, with at least one mantissa digit.
        std::size_t i = 0;
        if (i < token.size() && (token[i] == '-' || token[i] == '+')) ++i;
        std::size_t digits = 0;
        while (i < token.size() && token[i] >= '0' && token[i] <= '9') ++i, ++digits;
        if (i < token.size() && token[i] == '.') {
            ++i;
            while (i < token.size() && token[i] >= '0' && token[i] <= '9') ++i, ++digits;
        }
        bool good = digits > 0;
        if (good && i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
            ++i;
            if (i < token.size() && (token[i] == '-' || token[i] == '+')) ++i;
            std::size_t expDigits = 0;
            while (i < token.size() && token[i] >= '0' && token[i] <= '9') ++i, ++expDigits;
            good = expDigits > 0;
        }
        good = good && i == token.size();
        // The run may be followed by letters ("12abc", "1.5x"): part of the same bad token.
        std::size_t junk = end;
        while (junk < _text.size() && std::isalnum(static_cast<unsigned char>(_text[junk]))) ++junk;
        const std::string shown(_text.substr(start, std::min<std::size_t>(junk - start, 40)));
        if (good && junk == end) {
            // parseFiniteNumber (strtod in the C locale) takes ".5" and "+3"; it refuses a
            // value that overflows to infinity.
            if (parseFiniteNumber(token, number)) {
                _pos = end;
                return true;
            }
            return fail("expected a finite number, found '" + shown + "'", false);
        }
        return fail("expected a number, found '" + shown + "'", false);
    }
};

}  // namespace

JsonParse parseLenientJson(std::string_view text, const std::string& name, const JsonLimits& limits)
{
    JsonParse out;
    if (text.size() > limits.maxBytes) {
        out.error = name + ": " + std::to_string(text.size()) + " bytes, more than the " +
                    std::to_string(limits.maxBytes) + " a JSON file may have here";
        return out;
    }
    Parser parser(text, name, limits);
    out.ok = parser.parseDocument(out.value);
    if (!out.ok) {
        out.error = parser.error();
        out.value = JsonValue{};
    }
    return out;
}

JsonParse readLenientJsonFile(const std::string& path, const JsonLimits& limits)
{
    const FileBytes file = readCatalogFile(path, limits.maxBytes);
    if (!file.ok) {
        JsonParse out;
        out.error = file.error;
        return out;
    }
    return parseLenientJson(file.bytes, path, limits);
}

}  // namespace nebula
