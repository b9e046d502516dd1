#include "data/SkyCulture.h"

#include <cctype>
#include <charconv>
#include <filesystem>

namespace nebula {
namespace {

// A sky culture's files are ~10 kB; 16 MiB is generous and bounds what a hostile one can take.
constexpr std::uint64_t kMaxSkyCultureFileBytes = 16u << 20;

bool parseInt(std::string_view text, int& value)
{
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, value);
    return r.ec == std::errc() && r.ptr == end;
}

// Splits on spaces and tabs.
std::vector<std::string_view> words(std::string_view line)
{
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
        // A count of 1000 segments is 2000 numbers; stop splitting a line far past that.
        if (out.size() > 2 * size_t(kMaxConstellationSegments) + 3) break;
    }
    return out;
}

bool validHip(int hip) { return hip >= 1 && hip <= kMaxHipNumber; }

std::string readLines(const std::string& path, CatalogLoadStats& stats,
                      const std::function<bool(std::string_view, std::string&)>& row)
{
    const FileBytes file = readCatalogFile(path, kMaxSkyCultureFileBytes);
    if (!file.ok) return file.error;
    if (file.bytes.find('\0') != std::string::npos)
        return path + ": expected a text file, found NUL bytes";
    LineCursor cursor(file.bytes);
    std::string_view line;
    while (cursor.next(line)) {
        if (isBlankOrComment(line)) continue;
        ++stats.rowsRead;
        std::string reason;
        if (!row(line, reason)) stats.reject(location(path, cursor.lineNumber()), reason);
    }
    return "";
}

}  // namespace

SkyCultureLoad loadSkyCulture(const std::string& folder)
{
    namespace fs = std::filesystem;
    SkyCultureLoad r;
    SkyCulture& c = r.culture;
    const std::string lines = (fs::path(folder) / "constellationship.fab").string();
    std::string error = readLines(lines, c.stats, [&](std::string_view line, std::string& why) {
        const std::vector<std::string_view> w = words(line);
        int count = 0;
        if (w.size() < 2 || !parseInt(w[1], count) || count < 1 ||
            count > kMaxConstellationSegments) {
            why = "expected an abbreviation and a segment count of 1.." +
                  std::to_string(kMaxConstellationSegments);
            return false;
        }
        if (w.size() != size_t(2 + 2 * count)) {
            why = "expected " + std::to_string(2 * count) + " HIP numbers for " +
                  std::to_string(count) + " segments, got " + std::to_string(w.size() - 2);
            return false;
        }
        Constellation k;
        k.abbreviation = std::string(w[0]);
        for (int s = 0; s < count; ++s) {
            int a = 0, b = 0;
            if (!parseInt(w[2 + 2 * s], a) || !parseInt(w[3 + 2 * s], b) || !validHip(a) ||
                !validHip(b)) {
                why = "segment " + std::to_string(s + 1) + ": expected two HIP numbers in 1.." +
                      std::to_string(kMaxHipNumber);
                return false;
            }
            k.segments.emplace_back(a, b);
        }
        c.constellations.push_back(std::move(k));
        return true;
    });
    if (!error.empty()) {
        r.error = error;
        return r;
    }
    if (c.constellations.empty()) {
        r.error = lines + ": no valid constellation lines";
        return r;
    }

    std::error_code ec;
    const std::string names = (fs::path(folder) / "constellation_names.eng.fab").string();
    if (fs::exists(names, ec)) {
        error = readLines(names, c.stats, [&](std::string_view line, std::string& why) {
            const size_t open = line.find('"');
            const size_t close = open == std::string_view::npos ? open : line.find('"', open + 1);
            const std::vector<std::string_view> w = words(line);
            if (w.empty() || close == std::string_view::npos || close == open + 1) {
                why = "expected an abbreviation and a \"name\"";
                return false;
            }
            for (Constellation& k : c.constellations)
                if (k.abbreviation == w[0])
                    k.name = std::string(line.substr(open + 1, close - open - 1));
            return true;
        });
        if (!error.empty()) {
            r.error = error;
            return r;
        }
    }

    const std::string stars = (fs::path(folder) / "star_names.fab").string();
    if (fs::exists(stars, ec)) {
        error = readLines(stars, c.stats, [&](std::string_view line, std::string& why) {
            const size_t bar = line.find('|');
            int hip = 0;
            const size_t open = line.find("_(\"");
            const size_t close = open == std::string_view::npos ? open : line.find("\")", open + 3);
            if (bar == std::string_view::npos || !parseInt(trim(line.substr(0, bar)), hip) ||
                !validHip(hip) || close == std::string_view::npos || close == open + 3) {
                why = "expected HIP|_(\"name\")";
                return false;
            }
            c.starNames.emplace(hip, std::string(line.substr(open + 3, close - open - 3)));
            return true;
        });
        if (!error.empty()) {
            r.error = error;
            return r;
        }
    }
    r.ok = true;
    return r;
}

}  // namespace nebula
