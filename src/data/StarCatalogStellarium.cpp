// Stellarium's star catalogues: zone arrays of packed records (stars_L_TvM_m.cat), with names from
// name.fab and a sky culture's star_names.fab and spectral types from stars_hip_sp_*.cat. The
// format is Stellarium 0.22's (ZoneArray::create, Star1/Star2/Star3 in Star.hpp), as its
// MakeCombinedCatalogue tool wrote it; catalogs/stellarium/README.md describes it in full.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <unordered_map>

#include "data/StarCatalog.h"
#include "data/StellariumGrid.h"
#include "physics/coordinates.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The magic as a little-endian writer stored it, the same from a big-endian writer, and the
// variant Stellarium uses for a file converted to its host's in-memory layout.
constexpr std::uint32_t kMagic = 0x835F040Au;
constexpr std::uint32_t kMagicOtherEndian = 0x0A045F83u;
constexpr std::uint32_t kMagicNative = 0x835F040Bu;
constexpr std::size_t kHeaderBytes = 32;  // eight 32-bit words

// Stellarium's NR_OF_HIP: the largest Hipparcos number.
constexpr std::int32_t kMaxHip = 120416;

// Reservation cap, in stars (the largest shipped file has 426k); more grows as read.
constexpr std::size_t kMaxReserve = std::size_t(1) << 20;

// Names and spectral-type files are tens of kilobytes; a bigger one is the wrong file.
constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t(64) << 20;
constexpr std::size_t kMaxTextLineLength = 1024;

StarCatalogLoad failed(std::string error)
{
    StarCatalogLoad r;
    r.error = std::move(error);
    return r;
}

std::string hex32(std::uint32_t v)
{
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "0x%08X", v);
    return buffer;
}

std::uint32_t le32(const unsigned char* p)
{
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
           std::uint32_t(p[3]) << 24;
}

// `width` bits from bit `offset` of a little-endian bit string: GCC's layout of the packed
// bit fields of Star2 and Star3 on the little-endian machine that wrote the files.
std::uint32_t bitsAt(const unsigned char* p, int offset, int width)
{
    std::uint64_t v = 0;
    const int first = offset / 8, last = (offset + width - 1) / 8;
    for (int i = last; i >= first; --i) v = (v << 8) | p[i];
    return std::uint32_t((v >> (offset % 8)) & ((std::uint64_t(1) << width) - 1));
}

std::int32_t signExtend(std::uint32_t v, int width)
{
    const std::uint32_t sign = std::uint32_t(1) << (width - 1);
    return std::int32_t(v ^ sign) - std::int32_t(sign);
}

// ---- the three record types -----------------------------------------------------------------

enum RecordType { kStar1 = 0, kStar2 = 1, kStar3 = 2 };

struct RecordLayout {
    std::size_t bytes;
    double maxPosition;  // the coordinate that maps to +-star_position_scale (Star::MaxPosVal)
};

constexpr RecordLayout kLayouts[3] = {{28, 2147483647.0}, {10, 524287.0}, {6, 131071.0}};

struct RawStar {
    std::int32_t hip = 0;
    std::int32_t x0 = 0, x1 = 0;
    bool hasMotion = false;
    std::int32_t dx0 = 0, dx1 = 0;  // 0.1 mas/yr along the zone's axes (see properMotion)
    bool hasParallax = false;
    std::int32_t parallax = 0;  // 0.01 mas
    unsigned bvIndex = 0, magIndex = 0, spectralIndex = 0;
};

// Star1, 28 bytes: int24 hip, uint8 component ids, int32 x0, x1, uint8 B-V index, uint8 mag,
// uint16 spectral-type index, int32 dx0, dx1, parallax; all little-endian.
// Star2, 10 bytes of bit fields from bit 0: x0:20 x1:20 dx0:14 dx1:14 (signed) bV:7 mag:5.
// Star3, 6 bytes: x0:18 x1:18 (signed) bV:7 mag:5.
RawStar decodeRecord(RecordType type, const unsigned char* p)
{
    RawStar s;
    switch (type) {
        case kStar1:
            s.hip = signExtend(bitsAt(p, 0, 24), 24);
            s.x0 = std::int32_t(le32(p + 4));
            s.x1 = std::int32_t(le32(p + 8));
            s.bvIndex = p[12];
            s.magIndex = p[13];
            s.spectralIndex = unsigned(p[14]) | unsigned(p[15]) << 8;
            s.hasMotion = true;
            s.dx0 = std::int32_t(le32(p + 16));
            s.dx1 = std::int32_t(le32(p + 20));
            s.hasParallax = true;
            s.parallax = std::int32_t(le32(p + 24));
            break;
        case kStar2:
            s.x0 = signExtend(bitsAt(p, 0, 20), 20);
            s.x1 = signExtend(bitsAt(p, 20, 20), 20);
            s.hasMotion = true;
            s.dx0 = signExtend(bitsAt(p, 40, 14), 14);
            s.dx1 = signExtend(bitsAt(p, 54, 14), 14);
            s.bvIndex = bitsAt(p, 68, 7);
            s.magIndex = bitsAt(p, 75, 5);
            break;
        case kStar3:
            s.x0 = signExtend(bitsAt(p, 0, 18), 18);
            s.x1 = signExtend(bitsAt(p, 18, 18), 18);
            s.bvIndex = bitsAt(p, 36, 7);
            s.magIndex = bitsAt(p, 43, 5);
            break;
    }
    return s;
}

// The writer stored a star at gnomonic coordinates g = (p . axis) / (p . centre) of its zone,
// divided by star_position_scale; its proper motion (mu_alpha*, mu_delta) it took as the rates of
// mu_i = p . axis_i and stored dg/dt. Inverting that map (d = (p . centre)^2 = 1 / (1 + g^2)):
//   mu_alpha* = d^(3/2) ((1 + g1^2) dg0 - g0 g1 dg1),  mu_delta = d^(3/2) ((1 + g0^2) dg1 - g0 g1
//   dg0)
// recovers the catalogue's proper motions (Hipparcos' -546.01, -1223.08 mas/yr for Sirius).
// Stellarium instead adds dg t to g, which moves fast stars off their true paths by up to tens of
// per cent of the motion near the poles: this reader keeps the catalogue's values.
struct ProperMotion {
    double raCosDec, dec;
};

ProperMotion properMotion(double g0, double g1, double dg0, double dg1)
{
    const double sd = 1.0 / std::sqrt(1.0 + g0 * g0 + g1 * g1);
    const double sd3 = sd * sd * sd;
    return {sd3 * ((1.0 + g1 * g1) * dg0 - g0 * g1 * dg1),
            sd3 * ((1.0 + g0 * g0) * dg1 - g0 * g1 * dg0)};
}

// ---- header ---------------------------------------------------------------------------------

struct Header {
    RecordType type = kStar1;
    std::uint32_t major = 0, minor = 0;
    int level = 0;
    std::int32_t magMin = 0, magRange = 0, magSteps = 1;  // millimag, millimag, steps
    std::uint64_t zones = 0;
    std::uint64_t stars = 0;  // sum of the zone counts
};

bool parseHeader(const std::string& path, std::string_view bytes, Header& h, std::string& error)
{
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::uint64_t size = bytes.size();
    if (size < kHeaderBytes) {
        error = path + ": truncated header (" + std::to_string(size) +
                " bytes; a Stellarium star catalogue begins with 32)";
        return false;
    }
    const std::uint32_t magic = le32(data);
    if (magic == kMagicOtherEndian) {
        error = path + ": a Stellarium star catalogue written big-endian (magic " + hex32(magic) +
                "), which this reader does not support";
        return false;
    }
    if (magic == kMagicNative) {
        error = path +
                ": a Stellarium star catalogue converted to a machine's native layout (magic " +
                hex32(magic) + "); use the file as distributed";
        return false;
    }
    if (magic != kMagic) {
        error = path + ": not a Stellarium star catalogue (magic " + hex32(magic) + ", expected " +
                hex32(kMagic) + ")";
        return false;
    }
    const std::uint32_t type = le32(data + 4);
    h.major = le32(data + 8);
    h.minor = le32(data + 12);
    const std::uint32_t level = le32(data + 16);
    h.magMin = std::int32_t(le32(data + 20));
    h.magRange = std::int32_t(le32(data + 24));
    h.magSteps = std::int32_t(le32(data + 28));
    if (type > 2) {
        error = path + ": data type " + std::to_string(type) + " unknown (0, 1 or 2 expected)";
        return false;
    }
    h.type = RecordType(type);
    // Stellarium 0.22 reads major version 0 only; later Stellarium catalogues changed the records.
    if (h.major != 0) {
        error = path + ": format version " + std::to_string(h.major) + "." +
                std::to_string(h.minor) + " not supported (major version 0 expected)";
        return false;
    }
    if (level > unsigned(StellariumGrid::kMaxLevel)) {
        error = path + ": level " + std::to_string(std::int32_t(level)) +
                " is absurd (Stellarium's catalogues use 0 to 8; at most " +
                std::to_string(StellariumGrid::kMaxLevel) + " is read)";
        return false;
    }
    h.level = int(level);
    if (h.magSteps <= 0) {
        error = path + ": mag_steps " + std::to_string(h.magSteps) + " (must be positive)";
        return false;
    }
    h.zones = StellariumGrid::zoneCount(h.level);
    // Checked before any zone is visited, so the work of reading a level is bounded by the size
    // of the file, not by what its header claims.
    if (size < kHeaderBytes + 4 * h.zones) {
        error = path + ": truncated in the zone table (level " + std::to_string(h.level) + " has " +
                std::to_string(h.zones) + " zones, " + std::to_string(4 * h.zones) +
                " bytes of star counts, but the file has " + std::to_string(size) + " bytes)";
        return false;
    }
    const std::uint64_t recordBytes = kLayouts[h.type].bytes;
    const std::uint64_t available = size - kHeaderBytes - 4 * h.zones;
    h.stars = 0;
    for (std::uint64_t z = 0; z < h.zones; ++z) {
        h.stars += le32(data + kHeaderBytes + 4 * z);
        if (h.stars > available / recordBytes) {
            error = path + ": its zones hold more stars (" + std::to_string(h.stars) + " by zone " +
                    std::to_string(z) + ") than the " + std::to_string(available) +
                    " bytes after the zone table can hold in " + std::to_string(recordBytes) +
                    "-byte records (truncated?)";
            return false;
        }
    }
    return true;
}

// ---- names ----------------------------------------------------------------------------------

struct NameTables {
    std::unordered_map<std::int32_t, std::string> designations;  // HIP -> "alp CMa"
    std::unordered_map<std::int32_t, std::string> properNames;   // HIP -> "Sirius"
    std::vector<std::string> spectralTypes;                      // spectral index -> "A1V+DA"
    std::vector<std::string> warnings;
};

// Bad lines of the names files, one warning each (the first few) and a count of the rest.
class LineWarnings {
public:
    LineWarnings(const std::string& path, std::vector<std::string>& out) : _path(path), _out(out) {}
    void add(std::size_t line, const std::string& reason)
    {
        if (_count++ < kMaxReportedRejections)
            _out.push_back(location(_path, line) + ": " + reason);
    }
    ~LineWarnings()
    {
        if (_count > kMaxReportedRejections) {
            _out.push_back(_path + ": " + std::to_string(_count - kMaxReportedRejections) +
                           " more bad lines");
        }
    }

private:
    const std::string& _path;
    std::vector<std::string>& _out;
    std::size_t _count = 0;
};

// Stellarium writes Bayer letters as Greek characters; KStars (and this project's designations)
// spell them with the abbreviations of the Yale Bright Star Catalogue.
std::string designationFromFab(std::string_view fab)
{
    static constexpr struct {
        const char* utf8;
        const char* abbreviation;
    } kGreek[] = {{"α", "alp"}, {"β", "bet"}, {"γ", "gam"}, {"δ", "del"}, {"ε", "eps"},
                  {"ζ", "zet"}, {"η", "eta"}, {"θ", "the"}, {"ι", "iot"}, {"κ", "kap"},
                  {"λ", "lam"}, {"μ", "mu"},  {"ν", "nu"},  {"ξ", "xi"},  {"ο", "omi"},
                  {"π", "pi"},  {"ρ", "rho"}, {"σ", "sig"}, {"τ", "tau"}, {"υ", "ups"},
                  {"φ", "phi"}, {"χ", "chi"}, {"ψ", "psi"}, {"ω", "ome"}};
    std::string out;
    for (const auto& g : kGreek) {
        const std::string_view letter(g.utf8);
        if (fab.substr(0, letter.size()) == letter) {
            out = g.abbreviation;
            fab.remove_prefix(letter.size());
            break;
        }
    }
    for (char c : fab) out += c == '_' ? ' ' : c;
    return out;
}

// Parses "  32349|rest" into the HIP number and the trimmed rest.
bool hipAndRest(std::string_view line, std::int32_t& hip, std::string_view& rest,
                std::string& reason)
{
    const std::size_t bar = line.find('|');
    if (bar == std::string_view::npos) {
        reason = "no '|' between the HIP number and the name";
        return false;
    }
    double number = 0.0;
    if (!parseFiniteNumber(line.substr(0, bar), number) || number != std::floor(number)) {
        reason = "HIP number '" + std::string(trim(line.substr(0, bar))) + "' is not an integer";
        return false;
    }
    if (number < 1.0 || number > kMaxHip) {
        reason = "HIP number " + std::string(trim(line.substr(0, bar))) + " out of range 1-" +
                 std::to_string(kMaxHip);
        return false;
    }
    hip = std::int32_t(number);
    rest = trim(line.substr(bar + 1));
    return true;
}

// Reads a text file line by line; `line` returns false with a reason for a bad line.
bool readLines(const std::string& path, std::vector<std::string>& warnings, std::string& error,
               const std::function<bool(std::string_view, std::string&)>& line)
{
    const FileBytes file = readCatalogFile(path, kMaxTextFileBytes);
    if (!file.ok) {
        error = file.error;
        return false;
    }
    LineWarnings bad(path, warnings);
    LineCursor lines(file.bytes);
    std::string_view text;
    while (lines.next(text)) {
        if (isBlankOrComment(text)) continue;
        std::string reason;
        if (text.size() > kMaxTextLineLength) {
            bad.add(lines.lineNumber(),
                    "line longer than " + std::to_string(kMaxTextLineLength) + " characters");
        } else if (!line(text, reason)) {
            bad.add(lines.lineNumber(), reason);
        }
    }
    return true;
}

// name.fab: "HIP|designation", several lines per star possible (Bayer, then Flamsteed): the
// first is the one kept.
bool readDesignations(const std::string& path, NameTables& t, std::string& error)
{
    return readLines(path, t.warnings, error, [&](std::string_view line, std::string& reason) {
        std::int32_t hip = 0;
        std::string_view rest;
        if (!hipAndRest(line, hip, rest, reason)) return false;
        if (rest.empty()) {
            reason = "empty designation";
            return false;
        }
        t.designations.emplace(hip, designationFromFab(rest));
        return true;
    });
}

// star_names.fab: HIP|_("Name") followed by reference numbers; the first name is the star's.
bool readProperNames(const std::string& path, NameTables& t, std::string& error)
{
    return readLines(path, t.warnings, error, [&](std::string_view line, std::string& reason) {
        std::int32_t hip = 0;
        std::string_view rest;
        if (!hipAndRest(line, hip, rest, reason)) return false;
        const std::size_t close = rest.find("\")", 3);
        if (rest.substr(0, 3) != "_(\"" || close == std::string_view::npos || close == 3) {
            reason = "name is not written _(\"...\")";
            return false;
        }
        t.properNames.emplace(hip, std::string(rest.substr(3, close - 3)));
        return true;
    });
}

// stars_hip_sp_*.cat: one spectral type per line, the line number from 0 being the index the
// records store; the first line is empty (no type). Blank lines count here.
bool readSpectralTypes(const std::string& path, NameTables& t, std::string& error)
{
    const FileBytes file = readCatalogFile(path, kMaxTextFileBytes);
    if (!file.ok) {
        error = file.error;
        return false;
    }
    LineWarnings bad(path, t.warnings);
    LineCursor lines(file.bytes);
    std::string_view text;
    while (lines.next(text) && t.spectralTypes.size() <= 0xFFFF) {
        if (text.size() > kMaxTextLineLength) {
            bad.add(lines.lineNumber(),
                    "line longer than " + std::to_string(kMaxTextLineLength) + " characters");
            text = {};
        }
        t.spectralTypes.emplace_back(trim(text));
    }
    return true;
}

bool isRegularFile(const fs::path& p)
{
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

// The newest stars_hip_sp_*.cat of a directory ("" if none).
std::string spectralFileIn(const fs::path& dir)
{
    std::string best;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind("stars_hip_sp_", 0) == 0 && name.size() > 4 &&
            name.compare(name.size() - 4, 4, ".cat") == 0 && isRegularFile(it->path())) {
            best = std::max(best, it->path().string());
        }
    }
    return best;
}

// Reads the names beside `dir` (or the files given), for any number of catalogue files.
bool loadNames(const fs::path& dir, const std::string& namesPath,
               const std::string& properNamesPath, NameTables& t, std::string& error)
{
    std::string designations = namesPath;
    if (designations.empty() && isRegularFile(dir / "name.fab")) {
        designations = (dir / "name.fab").string();
    }
    std::string proper = properNamesPath;
    if (proper.empty()) {
        for (const fs::path& p :
             {dir / "star_names.fab", dir / ".." / "skycultures" / "western" / "star_names.fab",
              dir / ".." / ".." / "skycultures" / "western" / "star_names.fab"}) {
            if (isRegularFile(p)) {
                proper = p.lexically_normal().string();
                break;
            }
        }
    }
    if (!designations.empty() && !readDesignations(designations, t, error)) return false;
    if (!proper.empty() && !readProperNames(proper, t, error)) return false;
    if (designations.empty() && proper.empty()) {
        t.warnings.push_back(dir.string() +
                             ": no name.fab or star_names.fab found: the stars have no names");
    }
    const std::string spectral = spectralFileIn(dir);
    if (!spectral.empty()) {
        std::string spectralError;
        if (!readSpectralTypes(spectral, t, spectralError)) t.warnings.push_back(spectralError);
    }
    return true;
}

// ---- records --------------------------------------------------------------------------------

std::string formatNumber(double x)
{
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return buffer;
}

// Decodes every record of a file whose header parseHeader accepted, appending to `catalog`.
void readRecords(const std::string& path, std::string_view bytes, const Header& h,
                 const NameTables& names, StarCatalog& catalog)
{
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const RecordLayout layout = kLayouts[h.type];
    const double scale = StellariumGrid::positionScale(h.level) / layout.maxPosition;
    const std::uint64_t firstRecord = kHeaderBytes + 4 * h.zones;
    CatalogLoadStats& stats = catalog.mutableStats();
    catalog.reserve(catalog.stars().size() + std::min<std::size_t>(h.stars, kMaxReserve));
    std::uint64_t record = 0;
    StellariumGrid::visitZones(h.level, [&](std::uint64_t zone, const StellariumZone& z) {
        const std::uint32_t count = le32(data + kHeaderBytes + 4 * zone);
        for (std::uint32_t k = 0; k < count; ++k, ++record) {
            const std::uint64_t offset = firstRecord + record * layout.bytes;
            const RawStar raw = decodeRecord(h.type, data + offset);
            ++stats.rowsRead;
            auto reject = [&](const std::string& reason) {
                stats.reject(path + ": record " + std::to_string(record) + " (zone " +
                                 std::to_string(zone) + ", byte " + std::to_string(offset) + ")",
                             reason);
            };
            const double vMag =
                (h.magMin + raw.magIndex * double(h.magRange) / h.magSteps) / 1000.0;
            if (!(std::fabs(vMag) <= 30.0)) {
                reject("magnitude " + formatNumber(vMag) + " implausible");
                continue;
            }
            // The writer clamps B-V to [-0.5, 3.5) before quantising to 0..127.
            if (raw.bvIndex > 127) {
                reject("B-V index " + std::to_string(raw.bvIndex) + " out of range 0-127");
                continue;
            }
            if (raw.hip < 0 || raw.hip > kMaxHip) {
                reject("HIP number " + std::to_string(raw.hip) + " out of range 0-" +
                       std::to_string(kMaxHip));
                continue;
            }
            const double g0 = raw.x0 * scale, g1 = raw.x1 * scale;
            const Equatorial eq = raDecFromVector(z.centre + g0 * z.axis0 + g1 * z.axis1);
            const double bv = raw.bvIndex * (4.0 / 127.0) - 0.5;
            const double parallax =
                raw.hasParallax && raw.parallax != 0 ? raw.parallax * 0.01 : kNaN;
            std::string designation, name, spectral;
            if (raw.hip > 0) {
                if (auto it = names.designations.find(raw.hip); it != names.designations.end()) {
                    designation = it->second;
                }
                if (auto it = names.properNames.find(raw.hip); it != names.properNames.end()) {
                    name = it->second;
                }
            }
            if (h.type == kStar1 && raw.spectralIndex < names.spectralTypes.size()) {
                spectral = names.spectralTypes[raw.spectralIndex];
            }
            Star star = makeStar(std::move(name), std::move(designation), eq.raDeg, eq.decDeg,
                                 parallax, vMag, bv, std::move(spectral));
            star.hip = raw.hip;
            if (raw.hasMotion) {
                // dx0, dx1 are dg/dt in 0.1 mas/yr: unlike x0, x1 not divided by the scale.
                const ProperMotion pm = properMotion(g0, g1, raw.dx0 * 0.1, raw.dx1 * 0.1);
                star.pmRaCosDecMasPerYr = pm.raCosDec;
                star.pmDecMasPerYr = pm.dec;
            }
            catalog.add(std::move(star));
        }
    });
    const std::uint64_t end = firstRecord + h.stars * layout.bytes;
    if (end < bytes.size()) {
        stats.warnings.push_back(path + ": " + std::to_string(bytes.size() - end) +
                                 " bytes after the last star, ignored");
    }
}

struct CatalogueFile {
    FileBytes file;
    Header header;
};

// Reads and checks a file up to its records. Returns "" or the error naming the file.
std::string openCatalogue(const std::string& path, CatalogueFile& f)
{
    f.file = readCatalogFile(path);
    if (!f.file.ok) return f.file.error;
    if (f.file.bytes.empty()) return path + ": file is empty";
    std::string error;
    if (!parseHeader(path, f.file.bytes, f.header, error)) return error;
    if (f.header.stars == 0) return path + ": no stars in the file (every zone is empty)";
    return "";
}

// Decodes an opened file into `catalog` (which may hold other files' stars already). Returns ""
// or, when not one record is a valid star, the error naming the file.
std::string readInto(const std::string& path, const CatalogueFile& f, const NameTables& names,
                     StarCatalog& catalog)
{
    const CatalogLoadStats& stats = catalog.stats();
    const std::size_t acceptedBefore = stats.rowsAccepted();
    const std::size_t reasonsBefore = stats.rejections.size();
    readRecords(path, f.file.bytes, f.header, names, catalog);
    if (stats.rowsAccepted() > acceptedBefore) return "";
    std::string error =
        path + ": none of its " + std::to_string(f.header.stars) + " records is a valid star";
    if (stats.rejections.size() > reasonsBefore) {
        error += "; first: " + stats.rejections[reasonsBefore];
    }
    return error;
}

void addNameWarnings(const NameTables& names, StarCatalog& catalog)
{
    std::vector<std::string>& warnings = catalog.mutableStats().warnings;
    warnings.insert(warnings.begin(), names.warnings.begin(), names.warnings.end());
}

// stars_<level>_<type>v<major>_<minor>.cat, the zone arrays (not stars_hip_sp_* and the like).
bool isZoneArrayName(const std::string& name, int& level)
{
    unsigned l = 0, type = 0, major = 0, minor = 0;
    char tail[8] = {};
    if (std::sscanf(name.c_str(), "stars_%u_%uv%u_%u%7s", &l, &type, &major, &minor, tail) != 5) {
        return false;
    }
    level = int(std::min(l, 1000u));
    return std::string_view(tail) == ".cat";
}

}  // namespace

StarCatalogLoad readStellariumCatalog(const std::string& path, const std::string& namesPath,
                                      const std::string& properNamesPath)
{
    CatalogueFile f;
    std::string error = openCatalogue(path, f);
    if (!error.empty()) return failed(error);
    StarCatalogLoad r;
    r.catalog.setSource(path);
    // Only Hipparcos records have names; files named explicitly are read (and must exist) anyway.
    NameTables names;
    if (f.header.type == kStar1 || !namesPath.empty() || !properNamesPath.empty()) {
        if (!loadNames(fs::path(path).parent_path(), namesPath, properNamesPath, names, error)) {
            return failed(error);
        }
    }
    error = readInto(path, f, names, r.catalog);
    if (!error.empty()) return failed(error);
    addNameWarnings(names, r.catalog);
    r.ok = true;
    return r;
}

StarCatalogLoad readStellariumCatalogs(const std::string& directory)
{
    std::error_code ec;
    if (!fs::is_directory(directory, ec)) return failed(directory + ": not a directory");
    std::vector<std::pair<int, std::string>> files;
    for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
        int level = 0;
        if (isZoneArrayName(it->path().filename().string(), level)) {
            files.emplace_back(level, it->path().string());
        }
    }
    if (ec) return failed(directory + ": cannot list (" + ec.message() + ")");
    if (files.empty()) {
        return failed(directory +
                      ": holds no Stellarium star catalogue (stars_<level>_<type>v<major>_"
                      "<minor>.cat); tools/fetch-stellarium-data fetches them");
    }
    std::sort(files.begin(), files.end());
    StarCatalogLoad r;
    r.catalog.setSource(directory);
    NameTables names;
    bool namesLoaded = false;
    for (const auto& levelAndPath : files) {
        // One file in memory at a time: a folder may hold Stellarium's optional 500 MB files.
        const std::string& path = levelAndPath.second;
        CatalogueFile f;
        std::string error = openCatalogue(path, f);
        if (error.empty() && f.header.type == kStar1 && !namesLoaded) {
            namesLoaded = true;
            if (!loadNames(fs::path(directory), "", "", names, error)) return failed(error);
        }
        if (error.empty()) error = readInto(path, f, names, r.catalog);
        if (!error.empty()) return failed(error);
    }
    addNameWarnings(names, r.catalog);
    r.ok = true;
    return r;
}

}  // namespace nebula
