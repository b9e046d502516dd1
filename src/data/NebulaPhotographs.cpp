#include "data/NebulaPhotographs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <limits>

namespace nebula {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
// Two corners closer than 0.01″ are one corner (the smallest field in 0.22 is ~20″ across).
constexpr double kMinCornerSeparationRad = 0.01 / 3600.0 / kDegPerRad;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// The tangent-plane frame about a direction: east toward increasing RA, north toward the pole.
void tangentFrame(const glm::dvec3& c, glm::dvec3& east, glm::dvec3& north)
{
    glm::dvec3 e = glm::cross(glm::dvec3(0, 0, 1), c);
    // At a pole every direction is "east"; any one is a valid frame.
    if (glm::length(e) < 1e-12) e = glm::cross(c, glm::dvec3(1, 0, 0));
    east = glm::normalize(e);
    north = glm::cross(c, east);
}

glm::dvec3 quadCentre(const std::array<Equatorial, 4>& corners)
{
    glm::dvec3 sum(0.0);
    for (const Equatorial& q : corners) sum += unitVectorFromRaDec(q.raDeg, q.decDeg);
    return glm::length(sum) > 0 ? glm::normalize(sum) : glm::dvec3(0, 0, 1);
}

glm::dvec2 project(const glm::dvec3& p, const glm::dvec3& c, const glm::dvec3& east,
                   const glm::dvec3& north)
{
    const double d = glm::dot(p, c);
    if (!(d > 1e-12)) return glm::dvec2(kNaN, kNaN);
    return glm::dvec2(glm::dot(p, east) / d, glm::dot(p, north) / d);
}

bool segmentsCross(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                   const glm::dvec2& d)
{
    const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
    const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// The shape half of the checks, on the plane: in a line, crossing, or concave.
std::string planarQuadProblem(const std::array<glm::dvec2, 4>& p)
{
    for (int i = 0; i < 4; ++i)
        if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y))
            return "corner " + std::to_string(i) + " is not finite";
    if (segmentsCross(p[0], p[1], p[2], p[3]) || segmentsCross(p[1], p[2], p[3], p[0]))
        return "the quadrilateral is self-intersecting (its edges cross)";
    int positive = 0, negative = 0;
    for (int i = 0; i < 4; ++i) {
        const glm::dvec2 e0 = p[(i + 1) % 4] - p[i], e1 = p[(i + 2) % 4] - p[(i + 1) % 4];
        const double turn = cross2(e0, e1);
        // Relative to the edges' lengths: three corners in a line within ~1e-9 rad.
        if (std::abs(turn) <= 1e-9 * glm::length(e0) * glm::length(e1))
            return "degenerate: corners " + std::to_string(i) + ", " + std::to_string((i + 1) % 4) +
                   " and " + std::to_string((i + 2) % 4) + " are in a line";
        (turn > 0 ? positive : negative)++;
    }
    if (positive != 4 && negative != 4) return "the quadrilateral is not convex";
    return "";
}

// Solves A x = b (n x n, row-major) by Gaussian elimination with partial pivoting.
bool solve(std::vector<double> a, std::vector<double> b, int n, std::vector<double>& x)
{
    for (int col = 0; col < n; ++col) {
        int pivot = col;
        for (int r = col + 1; r < n; ++r)
            if (std::abs(a[r * n + col]) > std::abs(a[pivot * n + col])) pivot = r;
        if (!(std::abs(a[pivot * n + col]) > 1e-300)) return false;
        if (pivot != col) {
            for (int k = 0; k < n; ++k) std::swap(a[col * n + k], a[pivot * n + k]);
            std::swap(b[col], b[pivot]);
        }
        for (int r = col + 1; r < n; ++r) {
            const double f = a[r * n + col] / a[col * n + col];
            for (int k = col; k < n; ++k) a[r * n + k] -= f * a[col * n + k];
            b[r] -= f * b[col];
        }
    }
    x.assign(n, 0.0);
    for (int r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < n; ++k) s -= a[r * n + k] * x[k];
        x[r] = s / a[r * n + r];
    }
    return true;
}

// The homography (row-major 3x3, h[8] = 1) taking from[i] to to[i]. Coordinates are scaled to
// about 1 first: tangent-plane corners of a small field are ~1e-3.
bool homography(const std::array<glm::dvec2, 4>& from, const std::array<glm::dvec2, 4>& to,
                std::array<double, 9>& h)
{
    double s = 0.0;
    for (const glm::dvec2& p : from) s = std::max({s, std::abs(p.x), std::abs(p.y)});
    if (!(s > 0)) return false;
    std::vector<double> a(64, 0.0), b(8, 0.0), x;
    for (int i = 0; i < 4; ++i) {
        const double px = from[i].x / s, py = from[i].y / s, u = to[i].x, v = to[i].y;
        double* r0 = &a[(2 * i) * 8];
        double* r1 = &a[(2 * i + 1) * 8];
        r0[0] = px, r0[1] = py, r0[2] = 1, r0[6] = -px * u, r0[7] = -py * u;
        r1[3] = px, r1[4] = py, r1[5] = 1, r1[6] = -px * v, r1[7] = -py * v;
        b[2 * i] = u, b[2 * i + 1] = v;
    }
    if (!solve(a, b, 8, x)) return false;
    // H = H' * diag(1/s, 1/s, 1).
    h = {x[0] / s, x[1] / s, x[2], x[3] / s, x[4] / s, x[5], x[6] / s, x[7] / s, 1.0};
    return true;
}

bool invert3(const std::array<double, 9>& m, std::array<double, 9>& out)
{
    const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7],
                 i = m[8];
    const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    if (!(std::abs(det) > 1e-300) || !std::isfinite(det)) return false;
    out = {A / det, -(b * i - c * h) / det, (b * f - c * e) / det,
           B / det, (a * i - c * g) / det,  -(a * f - c * d) / det,
           C / det, -(a * h - b * g) / det, (a * e - b * d) / det};
    return true;
}

glm::dvec2 apply(const std::array<double, 9>& h, const glm::dvec2& p)
{
    const double w = h[6] * p.x + h[7] * p.y + h[8];
    return glm::dvec2((h[0] * p.x + h[1] * p.y + h[2]) / w, (h[3] * p.x + h[4] * p.y + h[5]) / w);
}

double angleRad(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// ---- reading textures.json -------------------------------------------------------------------

// A number pair [a, b].
bool readPair(const JsonValue& v, double& a, double& b)
{
    if (!v.isArray() || v.items.size() != 2 || !v.items[0].isNumber() || !v.items[1].isNumber())
        return false;
    a = v.items[0].number;
    b = v.items[1].number;
    return true;
}

// The first quad of a list of quads: [[[a, b] x4], ...]. Returns why not, or "".
std::string readFirstQuad(const JsonValue* list, const char* key, std::array<glm::dvec2, 4>& quad,
                          std::size_t& quads, const char* pairName)
{
    if (!list) return std::string("no ") + key;
    if (!list->isArray() || list->items.empty())
        return std::string(key) + " must be a non-empty array of quads, found " +
               (list->isArray() ? "an empty array" : jsonKindName(list->kind));
    quads = list->items.size();
    const JsonValue& q = list->items[0];
    if (!q.isArray()) return std::string(key) + "[0] must be an array of 4 corners";
    if (q.items.size() != 4)
        return std::string(key) + "[0] has " + std::to_string(q.items.size()) +
               " corners, expected 4";
    for (int i = 0; i < 4; ++i)
        if (!readPair(q.items[i], quad[i].x, quad[i].y))
            return std::string(key) + "[0][" + std::to_string(i) + "] (line " +
                   std::to_string(q.items[i].line) + ") must be " + pairName + ", two numbers";
    return "";
}

// "" or why not. Wraps RA into [0, 360).
std::string readPhotograph(const JsonValue& entry, Photograph& p)
{
    if (!entry.isObject())
        return std::string("expected an object, found ") + jsonKindName(entry.kind);
    const JsonValue* url = entry.member("imageUrl");
    if (!url) return "no imageUrl";
    if (!url->isString() || url->string.empty()) return "imageUrl must be a non-empty string";
    p.imageFile = url->string;
    // The image must be a file beside textures.json: a hostile "../../x" or "/etc/x" is not.
    if (p.imageFile.find_first_of("/\\") != std::string::npos || p.imageFile.front() == '.' ||
        p.imageFile.find('\0') != std::string::npos)
        return "imageUrl must be a file name in textures.json's folder";

    if (const JsonValue* credits = entry.member("imageCredits")) {
        if (!credits->isObject()) return "imageCredits must be an object";
        if (const JsonValue* s = credits->memberIgnoringCase("short")) {
            if (!s->isString()) return "imageCredits.short must be a string";
            p.credit.text = s->string;
        }
        if (const JsonValue* s = credits->memberIgnoringCase("infoUrl")) {
            if (!s->isString()) return "imageCredits.infoUrl must be a string";
            p.credit.infoUrl = s->string;
        }
    }

    std::array<glm::dvec2, 4> world;
    std::size_t worldQuads = 0, textureQuads = 0;
    std::string why =
        readFirstQuad(entry.member("worldCoords"), "worldCoords", world, worldQuads, "[RA, Dec]");
    if (!why.empty()) return why;
    why = readFirstQuad(entry.member("textureCoords"), "textureCoords", p.textureCoords,
                        textureQuads, "[u, v]");
    if (!why.empty()) return why;
    if (worldQuads != textureQuads)
        return std::to_string(worldQuads) + " worldCoords quads but " +
               std::to_string(textureQuads) + " textureCoords quads";
    p.extraQuads = worldQuads - 1;
    for (int i = 0; i < 4; ++i) {
        double ra = world[i].x;
        const double dec = world[i].y;
        // Stellarium writes some RAs outside [0, 360) (M6: -94.6498, Abell 85: 360.9624); more
        // than two turns is not an RA.
        if (!std::isfinite(ra) || ra <= -720.0 || ra >= 720.0)
            return "corner " + std::to_string(i) + ": RA " + fmt(ra) +
                   " is not an angle in (-720, 720) degrees";
        ra = std::fmod(ra, 360.0);
        if (ra < 0) ra += 360.0;
        if (ra >= 360.0) ra = 0.0;  // -1e-17 + 360 rounds to 360
        p.corners[i] = Equatorial{ra, dec};
    }
    why = photographQuadProblem(p.corners);
    if (!why.empty()) return "worldCoords: " + why;
    why = textureQuadProblem(p.textureCoords);
    if (!why.empty()) return "textureCoords: " + why;

    if (const JsonValue* v = entry.member("minResolution")) {
        if (!v->isNumber()) return "minResolution must be a number";
        p.minResolution = v->number;
    }
    if (const JsonValue* v = entry.member("maxBrightness")) {
        if (!v->isNumber()) return "maxBrightness must be a number";
        p.maxBrightness = v->number;
        p.hasMaxBrightness = true;
    }
    return "";
}

std::string where(const JsonValue& v)
{
    return std::to_string(v.line) + ":" + std::to_string(v.column);
}

// "m42.png" -> "m42"; the extension is whatever follows the last '.'.
std::string lowerStem(std::string_view file)
{
    const std::size_t dot = file.rfind('.');
    if (dot != std::string_view::npos && dot > 0) file = file.substr(0, dot);
    return lowerAscii(file);
}

// Designation prefixes, longest spelling first so "ngc" is not read as "n" + "gc".
struct Prefix {
    const char* spelling;
    const char* canonical;
};
constexpr Prefix kPrefixes[] = {
    {"sh2-", "sh2-"}, {"sh2", "sh2-"}, {"barnard", "b"}, {"abell", "abell"}, {"messier", "m"},
    {"ngc", "ngc"},   {"lbn", "lbn"},  {"ldn", "ldn"},   {"vdb", "vdb"},     {"rcw", "rcw"},
    {"ugc", "ugc"},   {"pgc", "pgc"},  {"ic", "ic"},     {"m", "m"},         {"n", "ngc"},
    {"b", "b"},       {"u", "ugc"},    {"p", "pgc"},
};

// "prefix + number" at the start of `key` (lower case, no spaces); `rest` is what follows.
std::string designationPrefix(std::string_view key, std::string_view& rest)
{
    for (const Prefix& prefix : kPrefixes) {
        const std::string_view s(prefix.spelling);
        if (key.substr(0, s.size()) != s) continue;
        std::size_t i = s.size();
        if (i < key.size() && (key[i] == '_' || key[i] == '-') && s.back() != '-') ++i;
        const std::size_t start = i;
        while (i < key.size() && key[i] >= '0' && key[i] <= '9') ++i;
        if (i == start || i - start > 9) continue;
        std::size_t first = start;
        while (first + 1 < i && key[first] == '0') ++first;  // "m042" is M42
        rest = key.substr(i);
        return std::string(prefix.canonical) + std::string(key.substr(first, i - first));
    }
    return "";
}

}  // namespace

// ---- quads -----------------------------------------------------------------------------------

std::string photographQuadProblem(const std::array<Equatorial, 4>& corners)
{
    for (int i = 0; i < 4; ++i) {
        const Equatorial& q = corners[i];
        if (!std::isfinite(q.raDeg) || !std::isfinite(q.decDeg))
            return "corner " + std::to_string(i) + " is not finite";
        if (q.raDeg < 0.0 || q.raDeg >= 360.0)
            return "corner " + std::to_string(i) + ": RA " + fmt(q.raDeg) + " not in [0, 360)";
        if (q.decDeg < -90.0 || q.decDeg > 90.0)
            return "corner " + std::to_string(i) + ": Dec " + fmt(q.decDeg) + " not in [-90, 90]";
    }
    std::array<glm::dvec3, 4> v;
    for (int i = 0; i < 4; ++i) v[i] = unitVectorFromRaDec(corners[i].raDeg, corners[i].decDeg);
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
            const double a = angleRad(v[i], v[j]);
            if (a < kMinCornerSeparationRad)
                return "degenerate: corners " + std::to_string(i) + " and " + std::to_string(j) +
                       " are the same point";
            if (a * kDegPerRad > kMaxPhotographExtentDeg)
                return "corners " + std::to_string(i) + " and " + std::to_string(j) + " are " +
                       fmt(a * kDegPerRad) + " degrees apart, more than " +
                       fmt(kMaxPhotographExtentDeg);
        }
    const glm::dvec3 c = quadCentre(corners);
    glm::dvec3 east, north;
    tangentFrame(c, east, north);
    std::array<glm::dvec2, 4> plane;
    for (int i = 0; i < 4; ++i) plane[i] = project(v[i], c, east, north);
    return planarQuadProblem(plane);
}

std::string textureQuadProblem(const std::array<glm::dvec2, 4>& uv)
{
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
            if (glm::length(uv[i] - uv[j]) < 1e-9)
                return "degenerate: corners " + std::to_string(i) + " and " + std::to_string(j) +
                       " are the same point";
    return planarQuadProblem(uv);
}

// ---- the mapping -----------------------------------------------------------------------------

bool PhotographMapping::build(const Photograph& photograph, int widthPx, int heightPx,
                              std::string& error)
{
    *this = PhotographMapping{};
    if (widthPx <= 0 || heightPx <= 0) {
        error = photograph.imageFile + ": image size " + std::to_string(widthPx) + "x" +
                std::to_string(heightPx) + " is not positive";
        return false;
    }
    std::string why = photographQuadProblem(photograph.corners);
    if (why.empty()) why = textureQuadProblem(photograph.textureCoords);
    if (!why.empty()) {
        error = photograph.imageFile + ": " + why;
        return false;
    }
    _c = quadCentre(photograph.corners);
    tangentFrame(_c, _east, _north);
    _centre = raDecFromVector(_c);
    for (int i = 0; i < 4; ++i)
        _plane[i] =
            project(unitVectorFromRaDec(photograph.corners[i].raDeg, photograph.corners[i].decDeg),
                    _c, _east, _north);
    if (!homography(_plane, photograph.textureCoords, _planeToUv) ||
        !invert3(_planeToUv, _uvToPlane)) {
        error = photograph.imageFile + ": no projective map takes its corners to its texture";
        return false;
    }
    for (int pair = 0; pair < 2; ++pair) {
        // Edges (0,1) against (2,3), then (1,2) against (3,0).
        const int a = pair, b = pair + 1, c = pair + 2, d = (pair + 3) % 4;
        auto dir = [&](int i) {
            return unitVectorFromRaDec(photograph.corners[i].raDeg, photograph.corners[i].decDeg);
        };
        _spanDeg[pair] =
            angleRad(glm::normalize(dir(a) + dir(b)), glm::normalize(dir(c) + dir(d))) * kDegPerRad;
    }
    _width = widthPx;
    _height = heightPx;
    return true;
}

glm::dvec2 PhotographMapping::skyToPlane(double raDeg, double decDeg) const
{
    return project(unitVectorFromRaDec(raDeg, decDeg), _c, _east, _north);
}

glm::dvec2 PhotographMapping::skyToTexture(double raDeg, double decDeg) const
{
    const glm::dvec2 p = skyToPlane(raDeg, decDeg);
    if (!std::isfinite(p.x)) return p;
    return apply(_planeToUv, p);
}

Equatorial PhotographMapping::textureToSky(const glm::dvec2& uv) const
{
    const glm::dvec2 p = apply(_uvToPlane, uv);
    return raDecFromVector(_c + p.x * _east + p.y * _north);
}

glm::dvec2 PhotographMapping::skyToPixel(double raDeg, double decDeg) const
{
    const glm::dvec2 uv = skyToTexture(raDeg, decDeg);
    return glm::dvec2(uv.x * _width, (1.0 - uv.y) * _height);
}

Equatorial PhotographMapping::pixelToSky(const glm::dvec2& pixel) const
{
    return textureToSky(glm::dvec2(pixel.x / _width, 1.0 - pixel.y / _height));
}

bool PhotographMapping::containsSky(double raDeg, double decDeg) const
{
    if (_width <= 0) return false;
    const glm::dvec2 p = skyToPlane(raDeg, decDeg);
    if (!std::isfinite(p.x)) return false;
    // Convex: inside when on the same side of every edge as the quad's own turning.
    const double orientation = cross2(_plane[1] - _plane[0], _plane[2] - _plane[1]);
    for (int i = 0; i < 4; ++i) {
        const double side = cross2(_plane[(i + 1) % 4] - _plane[i], p - _plane[i]);
        if (side * orientation < 0) return false;
    }
    return true;
}

// ---- loading ---------------------------------------------------------------------------------

const Photograph* NebulaPhotographs::find(std::string_view imageFile) const
{
    for (const Photograph& p : photographs)
        if (p.imageFile == imageFile) return &p;
    return nullptr;
}

NebulaPhotographsLoad nebulaPhotographsFromJson(const JsonValue& document,
                                                const std::string& source)
{
    NebulaPhotographsLoad out;
    out.set.source = source;
    out.set.folder = std::filesystem::path(source).parent_path().string();
    if (out.set.folder.empty()) out.set.folder = ".";
    if (!document.isObject()) {
        out.error = source + ":" + where(document) +
                    ": expected an object with \"subTiles\", found " + jsonKindName(document.kind);
        return out;
    }
    const JsonValue* tiles = document.member("subTiles");
    if (!tiles || !tiles->isArray()) {
        out.error = source + ":" + where(tiles ? *tiles : document) +
                    ": expected \"subTiles\", an array of photographs" +
                    (tiles ? std::string(", found ") + jsonKindName(tiles->kind) : "");
        return out;
    }
    for (std::size_t i = 0; i < tiles->items.size(); ++i) {
        const JsonValue& entry = tiles->items[i];
        ++out.set.stats.rowsRead;
        Photograph p;
        p.index = i;
        p.line = entry.line;
        std::string why = readPhotograph(entry, p);
        if (why.empty())
            if (const Photograph* twin = out.set.find(p.imageFile))
                why = "imageUrl already used by subTiles[" + std::to_string(twin->index) + "]";
        if (!why.empty()) {
            const std::string name = p.imageFile.empty() ? "no imageUrl" : p.imageFile;
            out.set.stats.reject(location(source, entry.line),
                                 "subTiles[" + std::to_string(i) + "] (" + name + "): " + why);
            continue;
        }
        out.set.photographs.push_back(std::move(p));
    }
    out.ok = true;
    return out;
}

NebulaPhotographsLoad loadNebulaPhotographs(const std::string& texturesJson,
                                            const JsonLimits& limits)
{
    const JsonParse parse = readLenientJsonFile(texturesJson, limits);
    if (!parse.ok) {
        NebulaPhotographsLoad out;
        out.error = parse.error;
        return out;
    }
    return nebulaPhotographsFromJson(parse.value, texturesJson);
}

// ---- which photograph shows which nebula -----------------------------------------------------

std::string photographDesignation(std::string_view imageFile)
{
    const std::string stem = lowerStem(imageFile);
    std::string_view rest;
    const std::string d = designationPrefix(stem, rest);
    return d.empty() ? stem : d;
}

std::string catalogDesignation(std::string_view id)
{
    const std::string key = identifierKey(id);
    std::string_view rest;
    const std::string d = designationPrefix(key, rest);
    return rest.empty() ? d : "";
}

const char* photographMatchKindName(PhotographMatchKind kind)
{
    switch (kind) {
        case PhotographMatchKind::None:
            return "none";
        case PhotographMatchKind::ByName:
            return "by name";
        case PhotographMatchKind::BySky:
            return "by sky";
    }
    return "none";
}

NebulaPhotographMatch photographsOf(const CatalogNebula& nebula, const NebulaPhotographs& set,
                                    const std::vector<PhotographMapping>& mappings)
{
    NebulaPhotographMatch match;
    std::vector<std::string> keys;
    for (const std::string& id : nebula.ids) {
        const std::string d = catalogDesignation(id);
        keys.push_back(d.empty() ? identifierKey(id) : d);
    }
    if (keys.empty()) keys.push_back(identifierKey(nebula.name));
    for (std::size_t i = 0; i < set.photographs.size(); ++i) {
        const std::string d = photographDesignation(set.photographs[i].imageFile);
        for (const std::string& k : keys)
            if (!k.empty() && k == d) {
                match.photographs.push_back(i);
                break;
            }
    }
    if (!match.photographs.empty()) {
        match.kind = PhotographMatchKind::ByName;
        return match;
    }
    std::vector<std::pair<double, std::size_t>> bySky;
    for (std::size_t i = 0; i < set.photographs.size() && i < mappings.size(); ++i) {
        const PhotographMapping& m = mappings[i];
        if (m.containsSky(nebula.raDeg, nebula.decDeg) &&
            m.extentDeg() * 60.0 >= nebula.majorArcmin)
            bySky.emplace_back(m.extentDeg(), i);
    }
    std::stable_sort(bySky.begin(), bySky.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [extent, i] : bySky) match.photographs.push_back(i);
    if (!match.photographs.empty()) match.kind = PhotographMatchKind::BySky;
    return match;
}

std::vector<PhotographMapping> textureMappings(const NebulaPhotographs& set)
{
    std::vector<PhotographMapping> out(set.photographs.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        std::string error;
        out[i].build(set.photographs[i], 1, 1, error);  // valid: the loader checked the quads
    }
    return out;
}

}  // namespace nebula
