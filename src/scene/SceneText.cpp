#include "scene/SceneText.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace nebula {

std::string formatNumber(double value)
{
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";

    // Fixed notation reads best for the magnitudes scene files use; scientific only where fixed
    // would be a long run of zeros.
    const double magnitude = std::fabs(value);
    const bool scientific = magnitude != 0.0 && (magnitude < 1e-4 || magnitude >= 1e15);
    char buffer[64];
    const auto [end, ec] =
        std::to_chars(buffer, buffer + sizeof buffer, value,
                      scientific ? std::chars_format::scientific : std::chars_format::fixed);
    std::string text = ec == std::errc{} ? std::string(buffer, end) : std::to_string(value);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

std::string formatVec3(const glm::dvec3& v)
{
    return "[" + formatNumber(v.x) + ", " + formatNumber(v.y) + ", " + formatNumber(v.z) + "]";
}

std::string escapeForMessage(std::string_view text, size_t maxLength)
{
    std::string out;
    const size_t shown = std::min(text.size(), maxLength);
    for (size_t i = 0; i < shown; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += static_cast<char>(c);
        } else if (c < 0x20 || c >= 0x7f) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
            out += escaped;
        } else {
            out += static_cast<char>(c);
        }
    }
    if (shown < text.size()) out += "...";
    return out;
}

std::string quoteForMessage(std::string_view text, size_t maxLength)
{
    const bool cut = text.size() > maxLength;
    std::string inner = escapeForMessage(text, maxLength);
    if (cut) inner.resize(inner.size() - 3);
    return "\"" + inner + "\"" + (cut ? "..." : "");
}

size_t editDistance(std::string_view a, std::string_view b)
{
    // Three rolling rows: the transposition step looks two rows back.
    std::vector<size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) previous[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                current[j] = std::min(current[j], before[j - 2] + 1);
        }
        std::swap(before, previous);
        std::swap(previous, current);
    }
    return previous[b.size()];
}

std::string closestName(std::string_view wrong, const std::vector<std::string>& candidates)
{
    // A 16 MiB key would make the quadratic distance slow, and nobody mistypes that much.
    constexpr size_t kLongestTypo = 64;
    if (wrong.empty() || wrong.size() > kLongestTypo) return {};

    std::string lowered(wrong);
    std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });

    std::string best;
    size_t bestDistance = SIZE_MAX;
    for (const std::string& candidate : candidates) {
        size_t distance = editDistance(lowered, candidate);
        // "fov_degrees" for "fov_deg": a longer spelling of the same word is a likely slip.
        const bool prefix = std::min(lowered.size(), candidate.size()) >= 3 &&
                            (lowered.rfind(candidate, 0) == 0 || candidate.rfind(lowered, 0) == 0);
        if (prefix) distance = std::min<size_t>(distance, 1);
        if (distance < bestDistance) {
            bestDistance = distance;
            best = candidate;
        }
    }
    // Up to a third of the letters wrong (at least one, at most three) still reads as a typo;
    // more than that and the suggestion would be a guess.
    const size_t allowed = std::clamp<size_t>(lowered.size() / 3, 1, 3);
    return bestDistance <= allowed ? best : std::string{};
}

}  // namespace nebula
