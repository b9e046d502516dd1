#include "scene/TomlNestingGuard.h"

#include <cctype>

namespace nebula {

namespace {

bool isBareChar(char c)
{
    // Bare keys plus what numbers and dates are made of: a token of these is either a key
    // (possibly dotted) or a value such as 1.5, 6.6e-34 or 1979-05-27T07:32:00.999.
    const auto u = static_cast<unsigned char>(c);
    return std::isalnum(u) || c == '_' || c == '-' || c == '+' || c == '.' || c == ':';
}

// Key dots in one bare token: all of them, except the single decimal point of a number.
size_t keyDotsIn(std::string_view token)
{
    size_t dots = 0, lastDot = 0;
    for (size_t i = 0; i < token.size(); ++i)
        if (token[i] == '.') {
            ++dots;
            lastDot = i;
        }
    const bool decimalPoint = dots == 1 && lastDot > 0 && lastDot + 1 < token.size() &&
                              std::isdigit(static_cast<unsigned char>(token[lastDot - 1])) &&
                              std::isdigit(static_cast<unsigned char>(token[lastDot + 1]));
    return decimalPoint ? 0 : dots;
}

}  // namespace

size_t findOverNestedLine(std::string_view text, size_t maxDots)
{
    enum class State { Normal, Comment, Basic, Literal, MultiBasic, MultiLiteral };
    State state = State::Normal;
    size_t line = 1, dotsOnLine = 0, tokenStart = 0;
    bool inToken = false;

    auto endToken = [&](size_t end) {
        if (inToken) dotsOnLine += keyDotsIn(text.substr(tokenStart, end - tokenStart));
        inToken = false;
        return dotsOnLine > maxDots;
    };
    auto startsWith = [&](size_t i, std::string_view what) {
        return text.substr(i, what.size()) == what;
    };

    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            if (endToken(i)) return line;
            ++line;
            dotsOnLine = 0;
            // A newline ends comments and (malformed) one-line strings; the parser reports those.
            if (state == State::Comment || state == State::Basic || state == State::Literal)
                state = State::Normal;
            continue;
        }
        switch (state) {
            case State::Normal:
                if (isBareChar(c)) {
                    if (!inToken) tokenStart = i;
                    inToken = true;
                    break;
                }
                if (endToken(i)) return line;
                if (c == '#') {
                    state = State::Comment;
                } else if (c == '"') {
                    state = startsWith(i, "\"\"\"") ? State::MultiBasic : State::Basic;
                    if (state == State::MultiBasic) i += 2;
                } else if (c == '\'') {
                    state = startsWith(i, "'''") ? State::MultiLiteral : State::Literal;
                    if (state == State::MultiLiteral) i += 2;
                }
                break;
            case State::Comment:
                break;
            case State::Basic:
                if (c == '\\' && i + 1 < text.size() && text[i + 1] != '\n')
                    ++i;
                else if (c == '"')
                    state = State::Normal;
                break;
            case State::Literal:
                if (c == '\'') state = State::Normal;
                break;
            case State::MultiBasic:
                if (c == '\\' && i + 1 < text.size() && text[i + 1] != '\n')
                    ++i;
                else if (startsWith(i, "\"\"\"")) {
                    state = State::Normal;
                    i += 2;
                }
                break;
            case State::MultiLiteral:
                if (startsWith(i, "'''")) {
                    state = State::Normal;
                    i += 2;
                }
                break;
        }
    }
    return endToken(text.size()) ? line : 0;
}

}  // namespace nebula
