// KStars' two star catalogue formats: the fixed-width text stars.dat and the binary star data
// (namedstars.dat / unnamedstars.dat with starnames.dat). Formats as read by KStars itself:
// StarComponent::processStar (text), BinFileHelper::readHeader and StarObject::init (binary).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "data/StarCatalog.h"

namespace nebula {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Reservation cap, in stars: the real catalogues have 126k; more grows as they are read.
constexpr std::size_t kMaxReserve = std::size_t(1) << 20;

StarCatalogLoad failed(std::string error)
{
    StarCatalogLoad r;
    r.error = std::move(error);
    return r;
}

std::string formatNumber(double x)
{
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return buffer;
}

// A whole file that has no valid rows is the wrong file, not a catalogue with bad rows.
bool finishLoad(StarCatalogLoad& r, const std::string& path, const char* rowWord)
{
    const CatalogLoadStats& stats = r.catalog.stats();
    if (stats.rowsRead == 0) {
        r.error = path + ": no star " + rowWord + "s in the file";
        return false;
    }
    if (stats.rowsAccepted() == 0) {
        r.error = path + ": none of its " + std::to_string(stats.rowsRead) + " " + rowWord +
                  "s is a valid star; first: " + stats.rejections.front();
        return false;
    }
    r.ok = true;
    return true;
}

// ---- text ---------------------------------------------------------------------------------

// Lines this long are not star records (the longest in stars.dat is 101 characters).
constexpr std::size_t kMaxTextLineLength = 4096;

bool twoDigits(std::string_view line, std::size_t at, int& value)
{
    if (line[at] < '0' || line[at] > '9' || line[at + 1] < '0' || line[at + 1] > '9') {
        return false;
    }
    value = (line[at] - '0') * 10 + (line[at + 1] - '0');
    return true;
}

bool column(std::string_view line, std::size_t at, std::size_t width, double& value)
{
    return parseFiniteNumber(line.substr(at, width), value);
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

bool parseKStarsLine(std::string_view line, Star& star, std::string& reason)
{
    if (line.size() > kMaxTextLineLength) {
        reason = "line longer than " + std::to_string(kMaxTextLineLength) + " characters";
        return false;
    }
    if (line.size() < 60) {
        reason = "line has " + std::to_string(line.size()) +
                 " characters; a KStars star line has at least 60";
        return false;
    }
    if (line[9] != ' ' || line[19] != ' ' || line[45] != ' ') {
        reason = "columns out of place (expected spaces at columns 10, 20 and 46)";
        return false;
    }
    int rah = 0, ram = 0, dd = 0, dm = 0;
    double ras = 0.0, ds = 0.0;
    if (!twoDigits(line, 0, rah) || !twoDigits(line, 2, ram) || !column(line, 4, 5, ras)) {
        reason = "RA " + quoted(line.substr(0, 9)) + " is not hhmmss.ss";
        return false;
    }
    // Seconds may be exactly 60: kstars-data 3.6.2 has 12 lines like "003260.00", a rounding
    // carry that means the next minute (KStars itself just adds it up).
    if (rah >= 24 || ram >= 60 || ras < 0.0 || ras > 60.0) {
        reason = "RA " + quoted(line.substr(0, 9)) + " out of range";
        return false;
    }
    const char sign = line[10];
    if ((sign != '+' && sign != '-') || !twoDigits(line, 11, dd) || !twoDigits(line, 13, dm) ||
        !column(line, 15, 4, ds)) {
        reason = "Dec " + quoted(line.substr(10, 9)) + " is not sddmmss.s";
        return false;
    }
    const double decAbs = dd + dm / 60.0 + ds / 3600.0;
    if (dm >= 60 || ds < 0.0 || ds > 60.0 || decAbs > 90.0) {
        reason = "Dec " + quoted(line.substr(10, 9)) + " out of range";
        return false;
    }
    double parallax = 0.0, mag = 0.0, bv = 0.0;
    if (!column(line, 38, 7, parallax) || parallax < 0.0) {
        reason = "parallax " + quoted(line.substr(38, 7)) + " is not a number >= 0";
        return false;
    }
    if (!column(line, 46, 5, mag) || std::fabs(mag) > 30.0) {
        reason = "magnitude " + quoted(line.substr(46, 5)) + " is not a plausible number";
        return false;
    }
    if (!column(line, 51, 5, bv) || bv < -2.0 || bv > 10.0) {
        reason = "B-V " + quoted(line.substr(51, 5)) + " is not a plausible number";
        return false;
    }
    const std::string spectral(trim(line.substr(56, 2)));

    std::string designation, name;
    if (line.size() > 72) {
        std::string_view rest = trim(line.substr(72));
        if (!rest.empty() && rest.front() == ',') {
            // ", alp CMa, Sirius": genitive designation, then the proper name (may be absent).
            rest.remove_prefix(1);
            const std::size_t comma = rest.find(',');
            designation = std::string(trim(rest.substr(0, comma)));
            if (comma != std::string_view::npos) name = std::string(trim(rest.substr(comma + 1)));
        } else {
            // KStars' older spelling: "Sirius : alp CMa".
            const std::size_t colon = rest.find(':');
            name = std::string(trim(rest.substr(0, colon)));
            if (colon != std::string_view::npos) {
                designation = std::string(trim(rest.substr(colon + 1)));
            }
        }
    }
    double raDeg = (rah + ram / 60.0 + ras / 3600.0) * 15.0;
    if (raDeg >= 360.0) raDeg -= 360.0;  // 23h59m60s is 0h
    const double decDeg = sign == '-' ? -decAbs : decAbs;
    // The format cannot store negative parallaxes; 0 means Hipparcos gave none worth keeping.
    star = makeStar(std::move(name), std::move(designation), raDeg, decDeg,
                    parallax > 0.0 ? parallax : kNaN, mag, bv, spectral);
    // Proper motion (mas/yr, RA's already times cos Dec): kept when it reads, never a reason to
    // reject a line that earlier versions of this reader accepted.
    double pmRa = 0.0, pmDec = 0.0;
    if (column(line, 20, 9, pmRa) && column(line, 29, 9, pmDec)) {
        star.pmRaCosDecMasPerYr = pmRa;
        star.pmDecMasPerYr = pmDec;
    }
    return true;
}

// ---- binary -------------------------------------------------------------------------------

constexpr std::size_t kHeaderTextBytes = 124;
constexpr std::size_t kFieldDescriptorBytes = 16;  // name[10], int8 size, uint8 type, int32 scale
constexpr std::size_t kIndexEntryBytes = 12;       // uint32 trixel id, offset, record count
constexpr unsigned kMaxFields = 64;

// binfile.h's enum dataType.
enum DataType : std::uint8_t {
    kChar = 0,
    kInt8,
    kUInt8,
    kInt16,
    kUInt16,
    kInt32,
    kUInt32,
    kCharV,
    kStr
};

// Reads integers in the file's byte order, whatever the host's, after bounds checks by the
// caller (every read offset is checked against the buffer size before it is used).
class ByteOrder {
public:
    explicit ByteOrder(bool bigEndian) : _bigEndian(bigEndian) {}
    std::uint64_t unsignedAt(const unsigned char* p, int bytes) const
    {
        std::uint64_t v = 0;
        for (int i = 0; i < bytes; ++i) {
            const int k = _bigEndian ? i : bytes - 1 - i;
            v = (v << 8) | p[k];
        }
        return v;
    }
    std::int64_t signedAt(const unsigned char* p, int bytes) const
    {
        const std::uint64_t u = unsignedAt(p, bytes);
        const std::uint64_t signBit = std::uint64_t(1) << (8 * bytes - 1);
        return (u & signBit) ? std::int64_t(u) - std::int64_t(signBit << 1) : std::int64_t(u);
    }

private:
    bool _bigEndian;
};

struct FieldDescriptor {
    std::string name;
    int size = 0;
    std::uint8_t type = 0;
    std::int32_t scale = 0;
    std::size_t offset = 0;  // within a record
};

struct IndexEntry {
    std::uint32_t id = 0, offset = 0, count = 0;
};

struct BinaryLayout {
    ByteOrder order{false};
    std::vector<FieldDescriptor> fields;
    std::size_t recordSize = 0;
    std::vector<IndexEntry> index;
    std::uint64_t recordCount = 0;

    const FieldDescriptor* field(std::string_view name) const
    {
        for (const FieldDescriptor& f : fields) {
            if (f.name == name) return &f;
        }
        return nullptr;
    }
};

// Parses header, field descriptors and index; checks that every indexed record lies inside the
// file, so later record reads need no further checks. Errors name the path.
bool parseLayout(const std::string& path, std::string_view bytes, std::string_view magic,
                 BinaryLayout& layout, std::string& error)
{
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::uint64_t size = bytes.size();
    const std::size_t preamble = kHeaderTextBytes + 2 + 1 + 2;  // text, marker, version, nfields
    if (size < preamble) {
        error = path + ": truncated header (" + std::to_string(size) + " bytes)";
        return false;
    }
    if (bytes.substr(0, magic.size()) != magic) {
        error = path + ": not KStars binary data (its header does not begin \"" +
                std::string(magic) + "\")";
        return false;
    }
    // The writer stored the 16-bit value 0x4B53 in its own byte order.
    if (data[124] == 'S' && data[125] == 'K') {
        layout.order = ByteOrder(false);
    } else if (data[124] == 'K' && data[125] == 'S') {
        layout.order = ByteOrder(true);
    } else {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer,
                      ": bad byte-order marker 0x%02X%02X (expected 'SK' or 'KS')", data[124],
                      data[125]);
        error = path + buffer;
        return false;
    }
    const unsigned version = data[126];
    if (version != 1) {
        error =
            path + ": format version " + std::to_string(version) + " not supported (1 expected)";
        return false;
    }
    const unsigned nfields = unsigned(layout.order.unsignedAt(data + 127, 2));
    if (nfields == 0 || nfields > kMaxFields) {
        error = path + ": absurd field count " + std::to_string(nfields);
        return false;
    }
    std::uint64_t pos = preamble;
    if (size < pos + std::uint64_t(nfields) * kFieldDescriptorBytes + 4) {
        error = path + ": truncated in the field descriptors";
        return false;
    }
    layout.fields.clear();
    layout.recordSize = 0;
    for (unsigned i = 0; i < nfields; ++i, pos += kFieldDescriptorBytes) {
        FieldDescriptor f;
        const char* name = reinterpret_cast<const char*>(data + pos);
        f.name.assign(name, std::find(name, name + 10, '\0'));
        f.size = int(layout.order.signedAt(data + pos + 10, 1));
        f.type = data[pos + 11];
        f.scale = std::int32_t(layout.order.signedAt(data + pos + 12, 4));
        if (f.size <= 0) {
            error = path + ": field '" + f.name + "' has size " + std::to_string(f.size);
            return false;
        }
        f.offset = layout.recordSize;
        layout.recordSize += std::size_t(f.size);
        layout.fields.push_back(std::move(f));
    }
    const std::uint64_t indexSize = layout.order.unsignedAt(data + pos, 4);
    pos += 4;
    if (indexSize == 0 || indexSize > (size - pos) / kIndexEntryBytes) {
        error = path + ": index of " + std::to_string(indexSize) + " entries does not fit in a " +
                std::to_string(size) + "-byte file";
        return false;
    }
    const std::uint64_t dataStart = pos + indexSize * kIndexEntryBytes;
    layout.index.clear();
    layout.index.reserve(std::size_t(indexSize));  // bounded by the file size just above
    layout.recordCount = 0;
    for (std::uint64_t i = 0; i < indexSize; ++i, pos += kIndexEntryBytes) {
        IndexEntry e;
        e.id = std::uint32_t(layout.order.unsignedAt(data + pos, 4));
        e.offset = std::uint32_t(layout.order.unsignedAt(data + pos + 4, 4));
        e.count = std::uint32_t(layout.order.unsignedAt(data + pos + 8, 4));
        if (e.id != i) {
            error = path + ": index entry " + std::to_string(i) + " has id " +
                    std::to_string(e.id) + " (the index is corrupt)";
            return false;
        }
        const std::uint64_t end =
            std::uint64_t(e.offset) + std::uint64_t(e.count) * layout.recordSize;
        if (e.offset < dataStart || end > size) {
            error = path + ": index entry " + std::to_string(i) + " claims " +
                    std::to_string(e.count) + " records at byte " + std::to_string(e.offset) +
                    ", outside the " + std::to_string(size) + "-byte file (truncated?)";
            return false;
        }
        layout.recordCount += e.count;
        layout.index.push_back(e);
    }
    // Overlapping entries could claim more records than the file holds: refuse, since the
    // record count sizes an allocation.
    if (layout.recordCount > (size - dataStart) / layout.recordSize) {
        error = path + ": index claims " + std::to_string(layout.recordCount) +
                " records, more than the file can hold";
        return false;
    }
    return true;
}

bool isIntegerType(std::uint8_t type, int size)
{
    switch (type) {
        case kInt8:
        case kUInt8:
            return size == 1;
        case kInt16:
        case kUInt16:
            return size == 2;
        case kInt32:
        case kUInt32:
            return size == 4;
        default:
            return false;
    }
}

std::int64_t integerField(const BinaryLayout& layout, const FieldDescriptor& f,
                          const unsigned char* record)
{
    const bool isSigned = f.type == kInt8 || f.type == kInt16 || f.type == kInt32;
    return isSigned ? layout.order.signedAt(record + f.offset, f.size)
                    : std::int64_t(layout.order.unsignedAt(record + f.offset, f.size));
}

std::string textField(const FieldDescriptor& f, const unsigned char* record)
{
    const char* p = reinterpret_cast<const char*>(record + f.offset);
    std::string s(p, std::find(p, p + f.size, '\0'));
    return std::string(trim(s));
}

struct NameRecord {
    std::string designation, longName;
};

bool readNames(const std::string& path, std::vector<NameRecord>& names, std::string& error)
{
    const FileBytes file = readCatalogFile(path);
    if (!file.ok) {
        error = file.error;
        return false;
    }
    BinaryLayout layout;
    if (!parseLayout(path, file.bytes, "KStars Star Name Data", layout, error)) return false;
    const FieldDescriptor* bayer = layout.field("bayerName");
    const FieldDescriptor* longName = layout.field("longName");
    if (!bayer || !longName) {
        error = path + ": lacks the bayerName and longName fields";
        return false;
    }
    const auto* data = reinterpret_cast<const unsigned char*>(file.bytes.data());
    names.clear();
    names.reserve(std::size_t(layout.recordCount));
    for (const IndexEntry& e : layout.index) {
        for (std::uint32_t k = 0; k < e.count; ++k) {
            const unsigned char* record = data + e.offset + std::uint64_t(k) * layout.recordSize;
            names.push_back({textField(*bayer, record), textField(*longName, record)});
        }
    }
    return true;
}

}  // namespace

StarCatalogLoad readKStarsTextCatalog(const std::string& path)
{
    const FileBytes file = readCatalogFile(path);
    if (!file.ok) return failed(file.error);
    if (file.bytes.empty()) return failed(path + ": file is empty");
    if (file.bytes.compare(0, 16, "KStars Star Data") == 0) {
        return failed(path + ": is KStars binary star data, not the text format");
    }
    StarCatalogLoad r;
    r.catalog.setSource(path);
    // Every record line has >= 60 characters; the cap keeps a huge file of junk lines from
    // reserving gigabytes up front (valid stars still grow the vector as needed).
    r.catalog.reserve(std::min<std::size_t>(file.bytes.size() / 61 + 1, kMaxReserve));
    CatalogLoadStats& stats = r.catalog.mutableStats();
    LineCursor lines(file.bytes);
    std::string_view line;
    while (lines.next(line)) {
        if (isBlankOrComment(line)) continue;
        ++stats.rowsRead;
        Star star;
        std::string reason;
        if (!parseKStarsLine(line, star, reason)) {
            stats.reject(location(path, lines.lineNumber()), reason);
            continue;
        }
        r.catalog.add(std::move(star));
    }
    finishLoad(r, path, "line");
    return r;
}

StarCatalogLoad readKStarsBinaryCatalog(const std::string& path, const std::string& namesPath)
{
    const FileBytes file = readCatalogFile(path);
    if (!file.ok) return failed(file.error);
    if (file.bytes.empty()) return failed(path + ": file is empty");
    BinaryLayout layout;
    std::string error;
    if (!parseLayout(path, file.bytes, "KStars Star Data", layout, error)) return failed(error);

    const FieldDescriptor* ra = layout.field("RA");
    const FieldDescriptor* dec = layout.field("Dec");
    const FieldDescriptor* parallax = layout.field("parallax");
    const FieldDescriptor* mag = layout.field("mag");
    const FieldDescriptor* bv = layout.field("bv_index");
    const FieldDescriptor* spectral = layout.field("spec_type");
    const FieldDescriptor* flags = layout.field("flags");
    // Optional: proper motion RA cos(Dec) and Dec, mas/yr times their scale (KStars' StarObject).
    const FieldDescriptor* pmRa = layout.field("dRA");
    const FieldDescriptor* pmDec = layout.field("dDec");
    for (const FieldDescriptor** f : {&pmRa, &pmDec}) {
        if (*f && (!isIntegerType((*f)->type, (*f)->size) || (*f)->scale <= 0)) *f = nullptr;
    }
    for (const FieldDescriptor* f : {ra, dec, parallax, mag, bv}) {
        if (!f) return failed(path + ": lacks one of the fields RA, Dec, parallax, mag, bv_index");
        if (!isIntegerType(f->type, f->size) || f->scale <= 0) {
            return failed(path + ": field '" + f->name + "' has type " + std::to_string(f->type) +
                          ", size " + std::to_string(f->size) + ", scale " +
                          std::to_string(f->scale) + " (expected a scaled integer)");
        }
    }
    if (flags && !isIntegerType(flags->type, flags->size) &&
        !(flags->type == kChar && flags->size == 1)) {
        flags = nullptr;
    }
    const auto* data = reinterpret_cast<const unsigned char*>(file.bytes.data());

    StarCatalogLoad r;
    r.catalog.setSource(path);
    CatalogLoadStats& stats = r.catalog.mutableStats();

    // Names: records flagged as named (flags bit 0) take the next entry of starnames.dat, in
    // file order, as KStars' StarComponent does. unnamedstars.dat has no such records, so the
    // names file is only read when some record needs it (or when it was asked for).
    std::size_t namedRecords = 0;
    if (flags) {
        for (const IndexEntry& e : layout.index) {
            for (std::uint32_t k = 0; k < e.count; ++k) {
                const unsigned char* record =
                    data + e.offset + std::uint64_t(k) * layout.recordSize;
                if (integerField(layout, *flags, record) & 0x01) ++namedRecords;
            }
        }
    }
    std::vector<NameRecord> names;
    std::string namesFile = namesPath;
    const bool explicitNames = !namesPath.empty();
    if (!explicitNames && namedRecords > 0) {
        std::error_code ec;
        const std::filesystem::path beside =
            std::filesystem::path(path).parent_path() / "starnames.dat";
        if (std::filesystem::is_regular_file(beside, ec)) namesFile = beside.string();
    }
    if (!namesFile.empty() && !readNames(namesFile, names, error)) {
        if (explicitNames) return failed(error);
        stats.warnings.push_back("names not read: " + error);
        names.clear();
    }

    // recordCount was checked against the file size; the cap keeps a 2 GiB file of garbage
    // from reserving gigabytes of Star structs before a single record is read.
    r.catalog.reserve(std::min<std::size_t>(std::size_t(layout.recordCount), kMaxReserve));
    std::size_t nextName = 0;
    std::uint64_t recordNumber = 0;
    for (const IndexEntry& e : layout.index) {
        for (std::uint32_t k = 0; k < e.count; ++k, ++recordNumber) {
            const std::uint64_t offset = e.offset + std::uint64_t(k) * layout.recordSize;
            const unsigned char* record = data + offset;
            ++stats.rowsRead;
            const bool named = flags && (integerField(layout, *flags, record) & 0x01);
            NameRecord name;
            if (named && nextName < names.size()) name = names[nextName++];
            auto where = [&] {
                return path + ": record " + std::to_string(recordNumber) + " (byte " +
                       std::to_string(offset) + ")";
            };
            // KStars' units (StarObject::init): RA in hours, Dec in degrees, parallax in mas.
            const double raHours = double(integerField(layout, *ra, record)) / ra->scale;
            const double decDeg = double(integerField(layout, *dec, record)) / dec->scale;
            if (!(raHours >= 0.0 && raHours < 24.0)) {
                stats.reject(where(), "RA " + formatNumber(raHours) + " h out of range");
                continue;
            }
            if (!(decDeg >= -90.0 && decDeg <= 90.0)) {
                stats.reject(where(), "Dec " + formatNumber(decDeg) + " deg out of range");
                continue;
            }
            const double plx = double(integerField(layout, *parallax, record)) / parallax->scale;
            const double v = double(integerField(layout, *mag, record)) / mag->scale;
            const double bvIndex = double(integerField(layout, *bv, record)) / bv->scale;
            if (std::fabs(v) > 30.0) {
                stats.reject(where(), "magnitude " + formatNumber(v) + " implausible");
                continue;
            }
            std::string sp = spectral ? textField(*spectral, record) : std::string();
            Star star = makeStar(name.longName, name.designation, raHours * 15.0, decDeg,
                                 plx == 0.0 ? kNaN : plx, v, bvIndex, std::move(sp));
            if (pmRa && pmDec) {
                star.pmRaCosDecMasPerYr = double(integerField(layout, *pmRa, record)) / pmRa->scale;
                star.pmDecMasPerYr = double(integerField(layout, *pmDec, record)) / pmDec->scale;
            }
            r.catalog.add(std::move(star));
        }
    }
    if (names.empty() && namedRecords > 0) {
        stats.warnings.push_back(std::to_string(namedRecords) +
                                 " records are flagged as named, "
                                 "but no starnames.dat was read: they have no names");
    } else if (namedRecords != names.size()) {
        stats.warnings.push_back(std::to_string(namedRecords) +
                                 " records are flagged as named "
                                 "but " +
                                 namesFile + " has " + std::to_string(names.size()) +
                                 " names; names were given in order");
    }
    finishLoad(r, path, "record");
    return r;
}

}  // namespace nebula
