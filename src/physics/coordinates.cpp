#include "physics/coordinates.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

#include "physics/constants.h"

namespace nebula {
namespace {

constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// Longer text is not an angle; refusing it early keeps error messages short.
constexpr std::size_t kMaxAngleTextLength = 64;

enum class Mark { None, Colon, Hours, Degrees, Minutes, Seconds };

struct Field {
    double value = 0.0;
    bool fractional = false;
    Mark mark = Mark::None;
};

struct Fields {
    std::vector<Field> fields;
    bool negative = false;
    std::string error;  // empty when tokenising succeeded
};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

// Matches a unit mark at text[i], returning how many bytes it spans (0: none). Besides ASCII,
// the marks people paste from papers and web pages: degree sign, primes, typographic quotes.
std::size_t matchMark(std::string_view text, std::size_t i, Mark& mark)
{
    const std::string_view rest = text.substr(i);
    struct Spelling {
        std::string_view bytes;
        Mark mark;
    };
    // Longest spellings first: "''" (two apostrophes) means arcseconds, "'" arcminutes.
    static constexpr Spelling kSpellings[] = {
        {"\xE2\x80\xB3", Mark::Seconds},  // U+2033 double prime
        {"\xE2\x80\x9D", Mark::Seconds},  // U+201D right double quotation mark
        {"\xE2\x80\xB2", Mark::Minutes},  // U+2032 prime
        {"\xE2\x80\x99", Mark::Minutes},  // U+2019 right single quotation mark
        {"\xC2\xB0", Mark::Degrees},      // U+00B0 degree sign
        {"\xC2\xBA", Mark::Degrees},      // U+00BA ordinal indicator, often typed for degrees
        {"''", Mark::Seconds},
        {"\"", Mark::Seconds},
        {"'", Mark::Minutes},
        {":", Mark::Colon},
        {"h", Mark::Hours},
        {"H", Mark::Hours},
        {"d", Mark::Degrees},
        {"D", Mark::Degrees},
        {"m", Mark::Minutes},
        {"M", Mark::Minutes},
        {"s", Mark::Seconds},
        {"S", Mark::Seconds},
    };
    for (const Spelling& s : kSpellings) {
        if (rest.substr(0, s.bytes.size()) == s.bytes) {
            mark = s.mark;
            return s.bytes.size();
        }
    }
    return 0;
}

std::string describeChar(std::string_view text, std::size_t i)
{
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) return "'" + std::string(1, char(c)) + "'";
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "byte 0x%02X", c);
    return buffer;
}

std::string unexpectedAt(std::string_view text, std::size_t i)
{
    return "unexpected " + describeChar(text, i) + " at position " + std::to_string(i + 1);
}

// Splits "-05d23m28.5s" into sign and (number, mark) fields; checks only the lexical shape.
Fields tokenise(std::string_view text)
{
    Fields out;
    std::size_t i = 0;
    const std::size_t n = text.size();
    auto skipSpaces = [&] {
        while (i < n && isSpace(text[i])) ++i;
    };
    skipSpaces();
    if (i < n && (text[i] == '+' || text[i] == '-')) {
        out.negative = text[i] == '-';
        ++i;
    }
    while (true) {
        skipSpaces();
        if (i >= n) break;
        const std::size_t start = i;
        bool fractional = false;
        std::size_t digits = 0;
        while (i < n && isDigit(text[i])) ++i, ++digits;
        if (i < n && text[i] == '.') {
            fractional = true;
            ++i;
            while (i < n && isDigit(text[i])) ++i, ++digits;
        }
        if (digits == 0) {
            out.error = i < n ? unexpectedAt(text, i) + " (expected a number)"
                              : "a number is missing at the end";
            return out;
        }
        Field field;
        field.fractional = fractional;
        // from_chars is locale-independent, unlike strtod: "5.5" is 5.5 under every LC_NUMERIC.
        const auto result = std::from_chars(text.data() + start, text.data() + i, field.value);
        if (result.ec != std::errc() || result.ptr != text.data() + i) {
            out.error = "'" + std::string(text.substr(start, i - start)) + "' is not a number";
            return out;
        }
        const std::size_t numberEnd = i;
        skipSpaces();
        if (i < n) {
            Mark mark = Mark::None;
            const std::size_t length = matchMark(text, i, mark);
            if (length > 0) {
                field.mark = mark;
                i += length;
            } else if ((!isDigit(text[i]) && text[i] != '.') || i == numberEnd) {
                // Numbers must be separated by a unit, ':' or whitespace ("5.5.5" is not).
                out.error = unexpectedAt(text, i);
                return out;
            }
        }
        out.fields.push_back(field);
        if (out.fields.size() > 3) {
            out.error = "too many fields (at most three: degrees or hours, minutes, seconds)";
            return out;
        }
        if (field.mark == Mark::Colon) {
            skipSpaces();
            if (i >= n) {
                out.error = "a number is missing after ':'";
                return out;
            }
        }
    }
    return out;
}

std::string formatNumber(double x)
{
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return buffer;
}

enum class AngleKind { RightAscension, Declination };

struct Sexagesimal {
    bool hours = false;  // leading field in hours (RA only), else degrees
    double lead = 0.0, minutes = 0.0, seconds = 0.0;
    int count = 0;  // fields present, 1..3
};

int rankOf(Mark m)
{
    switch (m) {
        case Mark::Hours:
        case Mark::Degrees:
            return 0;
        case Mark::Minutes:
            return 1;
        case Mark::Seconds:
            return 2;
        default:
            return -1;
    }
}

// Interprets the fields as (lead, minutes, seconds); empty string on success, else the reason.
std::string interpret(const Fields& f, AngleKind kind, Sexagesimal& out)
{
    const bool ra = kind == AngleKind::RightAscension;
    const std::vector<Field>& v = f.fields;
    if (v.empty()) return "no number";
    out.count = int(v.size());

    bool anyColon = false, anyUnit = false;
    for (const Field& field : v) {
        if (field.mark == Mark::Colon) anyColon = true;
        if (rankOf(field.mark) >= 0) anyUnit = true;
    }
    if (anyColon && anyUnit) return "mixes ':' with unit letters; use one style";

    if (anyColon) {
        for (std::size_t k = 0; k + 1 < v.size(); ++k) {
            if (v[k].mark != Mark::Colon) return "expected ':' between all fields";
        }
        out.hours = ra;  // "05:35:17" is hours for RA, degrees for Dec, as everywhere
    } else if (!anyUnit) {
        // A bare number is degrees for both (catalogues give RA in degrees); two or three
        // numbers separated by spaces are sexagesimal hours (RA) or degrees (Dec).
        out.hours = ra && v.size() > 1;
    } else {
        int previous = -1;
        for (std::size_t k = 0; k < v.size(); ++k) {
            int rank = rankOf(v[k].mark);
            if (rank < 0) {
                if (k + 1 != v.size()) return "a number without a unit between fields";
                rank = previous + 1;  // "05h35m17.3": the last unit is implied
                if (rank > 2) return "a number after the seconds";
            }
            if (k == 0 && rank == 1) {
                return ra ? "minutes without hours" : "arcminutes without degrees";
            }
            if (k == 0 && rank == 2) {
                return ra ? "seconds without hours and minutes"
                          : "arcseconds without degrees and arcminutes";
            }
            if (rank <= previous) return "units repeated or out of order";
            if (rank > previous + 1) {
                return ra ? "seconds without minutes" : "arcseconds without arcminutes";
            }
            previous = rank;
        }
        if (v[0].mark == Mark::Hours) {
            if (!ra) return "a declination cannot be given in hours";
            out.hours = true;
        } else {
            out.hours = false;
        }
    }

    for (std::size_t k = 0; k + 1 < v.size(); ++k) {
        if (v[k].fractional) return "only the last field may have a decimal fraction";
    }
    out.lead = v[0].value;
    if (v.size() > 1) out.minutes = v[1].value;
    if (v.size() > 2) out.seconds = v[2].value;
    if (out.minutes >= 60.0) {
        return std::string(out.hours ? "minutes" : "arcminutes") + " must be below 60, got " +
               formatNumber(out.minutes);
    }
    if (out.seconds >= 60.0) {
        return std::string(out.hours ? "seconds" : "arcseconds") + " must be below 60, got " +
               formatNumber(out.seconds);
    }
    return {};
}

AngleParse failure(AngleKind kind, std::string_view text, const std::string& reason)
{
    AngleParse r;
    r.ok = false;
    r.value = std::numeric_limits<double>::quiet_NaN();
    r.error = std::string(kind == AngleKind::RightAscension ? "right ascension" : "declination") +
              " \"" + std::string(text) + "\": " + reason;
    return r;
}

AngleParse parseAngle(std::string_view text, AngleKind kind)
{
    if (text.size() > kMaxAngleTextLength) {
        return failure(kind, std::string(text.substr(0, 20)) + "...",
                       "too long to be an angle (" + std::to_string(text.size()) + " bytes)");
    }
    const Fields fields = tokenise(text);
    if (!fields.error.empty()) return failure(kind, text, fields.error);
    if (fields.fields.empty()) return failure(kind, text, "empty");
    Sexagesimal s;
    const std::string reason = interpret(fields, kind, s);
    if (!reason.empty()) return failure(kind, text, reason);

    const double magnitude = s.lead + s.minutes / 60.0 + s.seconds / 3600.0;
    AngleParse r;
    if (kind == AngleKind::RightAscension) {
        if (fields.negative) return failure(kind, text, "cannot be negative");
        if (s.hours) {
            if (s.lead >= 24.0 || magnitude >= 24.0) {
                return failure(
                    kind, text,
                    "hours must be 0-23, got " + formatNumber(s.count > 1 ? s.lead : magnitude));
            }
            r.value = magnitude * 15.0;
        } else {
            if (magnitude >= 360.0) {
                return failure(kind, text,
                               "must be below 360 degrees, got " + formatNumber(magnitude));
            }
            r.value = magnitude;
        }
    } else {
        if (magnitude > 90.0) {
            return failure(kind, text,
                           "must be within -90..+90 degrees, got " +
                               std::string(fields.negative ? "-" : "") + formatNumber(magnitude));
        }
        r.value = fields.negative ? -magnitude : magnitude;
    }
    r.ok = true;
    return r;
}

glm::dmat3 buildIcrsToGalactic()
{
    // Rows of the rotation are the galactic axes in ICRS. Built from the three defining angles
    // rather than typed in, so it is orthonormal to rounding; the test compares it with the
    // matrix printed in Hipparcos vol. 1 eq. 1.5.11.
    const glm::dvec3 ngp = unitVectorFromRaDec(kNgpRaDeg, kNgpDecDeg);
    const glm::dvec3 ncp(0.0, 0.0, 1.0);
    // Same two directions in both frames: the NGP, and the NCP's component perpendicular to it
    // (the NCP has galactic longitude kNcpGalacticLonDeg).
    const glm::dvec3 e1 = ngp;
    const glm::dvec3 e2 = glm::normalize(ncp - glm::dot(ncp, ngp) * ngp);
    const glm::dvec3 e3 = glm::cross(e1, e2);
    const double theta = kNcpGalacticLonDeg * kDegToRad;
    const glm::dvec3 g1(0.0, 0.0, 1.0);
    const glm::dvec3 g2(std::cos(theta), std::sin(theta), 0.0);
    const glm::dvec3 g3 = glm::cross(g1, g2);
    // M e_k = g_k for k = 1..3, i.e. M = G E^T (glm matrices are built from columns).
    const glm::dmat3 e(e1, e2, e3);
    const glm::dmat3 g(g1, g2, g3);
    return g * glm::transpose(e);
}

double wrapDegrees360(double deg)
{
    double r = std::fmod(deg, 360.0);
    if (r < 0.0) r += 360.0;
    if (r >= 360.0) r -= 360.0;  // -1e-17 + 360 rounds to 360
    return r;
}

}  // namespace

AngleParse parseRightAscension(std::string_view text)
{
    return parseAngle(text, AngleKind::RightAscension);
}

AngleParse parseDeclination(std::string_view text)
{
    return parseAngle(text, AngleKind::Declination);
}

const glm::dmat3& icrsToGalacticRotation()
{
    static const glm::dmat3 rotation = buildIcrsToGalactic();
    return rotation;
}

glm::dvec3 icrsToGalactic(const glm::dvec3& icrs) { return icrsToGalacticRotation() * icrs; }

glm::dvec3 galacticToIcrs(const glm::dvec3& galactic)
{
    return glm::transpose(icrsToGalacticRotation()) * galactic;
}

glm::dvec3 unitVectorFromLonLat(double lonDeg, double latDeg)
{
    const double lon = lonDeg * kDegToRad, lat = latDeg * kDegToRad;
    return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}

glm::dvec3 unitVectorFromRaDec(double raDeg, double decDeg)
{
    return unitVectorFromLonLat(raDeg, decDeg);
}

Equatorial raDecFromVector(const glm::dvec3& v)
{
    Equatorial eq;
    if (v.x == 0.0 && v.y == 0.0 && v.z == 0.0) return eq;
    eq.raDeg = wrapDegrees360(std::atan2(v.y, v.x) * kRadToDeg);
    // atan2 of z over the projected length keeps full precision near the poles, unlike asin.
    eq.decDeg = std::atan2(v.z, std::hypot(v.x, v.y)) * kRadToDeg;
    return eq;
}

Galactic equatorialToGalactic(const Equatorial& eq)
{
    const Equatorial lonLat =
        raDecFromVector(icrsToGalactic(unitVectorFromRaDec(eq.raDeg, eq.decDeg)));
    return {lonLat.raDeg, lonLat.decDeg};
}

Equatorial galacticToEquatorial(const Galactic& gal)
{
    return raDecFromVector(galacticToIcrs(unitVectorFromLonLat(gal.lDeg, gal.bDeg)));
}

SkyBasis skyBasis(double raDeg, double decDeg)
{
    SkyBasis b;
    b.toward = unitVectorFromRaDec(raDeg, decDeg);
    b.east = glm::cross(glm::dvec3(0.0, 0.0, 1.0), b.toward);
    b.east = glm::length(b.east) < 1e-6 ? glm::dvec3(0.0, 1.0, 0.0) : glm::normalize(b.east);
    b.north = glm::cross(b.toward, b.east);
    return b;
}

glm::dvec3 positionPcFromRaDec(double raDeg, double decDeg, double distancePc)
{
    return unitVectorFromRaDec(raDeg, decDeg) * distancePc;
}

double distancePcFromParallaxMas(double parallaxMas)
{
    if (!std::isfinite(parallaxMas) || parallaxMas <= 0.0) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return 1000.0 / parallaxMas;
}

}  // namespace nebula
