#include "data/ScatteringTableFile.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatVectorAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "data/InputError.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace {

const char* kDefinition =
    "P(tau_sct, theta): power per steradian leaving a homogeneous sphere after at least one "
    "scattering, for a unit-power beam entering at a pole whose unscattered path (the diameter) "
    "has scattering depth tau_sct, theta measured from the beam direction; -> tau_sct * "
    "p_HG(theta) "
    "for small tau_sct";

template <class T>
const T& requireAttribute(const Imf::Header& header, const char* name, const std::string& path)
{
    const T* attribute = header.findTypedAttribute<T>(name);
    if (!attribute)
        throw InputError(path + ": not a scattering table (header attribute '" + name +
                         "' missing or of the wrong type)");
    return *attribute;
}

// OpenEXR 3.1 sizes an attribute's value from the size the header declares before reading it:
// a 1.4 KB file declaring a ~1 GB float vector took ~1 GB and seconds (found by fuzzing,
// tests/fuzz/regressions/scattering_exr). Every declared size must fit in the file; and what we
// write is one scanline part, so other kinds are refused here too.
// The limits `nebula table` makes tables within (TableCommand.cpp), in either direction.
constexpr int kMaxTableBins = 4096;

int exrFixedSize(const std::string& type)
{
    if (type == "double" || type == "v2f") return 8;
    if (type == "int" || type == "float") return 4;
    if (type == "box2i") return 16;
    // Not in a table, but in every image nebula writes (ImageWriter.h): with it known, an image
    // given as a table is told it lacks nebula_table_version, not that its colour space is odd.
    if (type == "chromaticities") return 32;
    if (type == "compression" || type == "lineOrder") return 1;
    if (type == "floatvector" || type == "string" || type == "chlist") return 0;
    return -1;
}

// A channel list as OpenEXR reads it: (name, 16 bytes)* then an empty name, ending exactly at
// the value's end.
bool chlistIsExactly(const std::string& value, size_t maxName)
{
    size_t at = 0;
    for (;;) {
        const size_t end = value.find('\0', at);
        if (end == std::string::npos || end - at > maxName) return false;
        if (end == at) return end + 1 == value.size();
        at = end + 1 + 16;
        if (at > value.size()) return false;
    }
}

std::string exrHeaderProblem(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::streamoff fileSize = in.tellg();
    in.seekg(0);
    unsigned char start[8] = {};
    if (!in.read(reinterpret_cast<char*>(start), 8) || start[0] != 0x76 || start[1] != 0x2f ||
        start[2] != 0x31 || start[3] != 0x01)
        return "not an OpenEXR file";
    if (start[5] & 0x1a)  // tiled, deep or multi-part (version field bits 9, 11, 12)
        return "not a single-part scanline OpenEXR file";
    // OpenEXR stops reading a name at this length (31 unless the long-names bit is set) and
    // parses on from there: a longer name would make its walk and this one part ways.
    const size_t maxName = start[5] & 0x04 ? 255 : 31;
    for (;;) {
        std::string name, type;
        if (!std::getline(in, name, '\0')) return "header cut short";
        if (name.empty()) return "";  // the header's end
        if (!std::getline(in, type, '\0')) return "header cut short";
        if (name.size() > maxName || type.size() > maxName)
            return "header attribute name or type longer than " + std::to_string(maxName) +
                   " characters";
        unsigned char sizeBytes[4];
        if (!in.read(reinterpret_cast<char*>(sizeBytes), 4)) return "header cut short";
        const std::int64_t size =
            std::int32_t(std::uint32_t(sizeBytes[0]) | std::uint32_t(sizeBytes[1]) << 8 |
                         std::uint32_t(sizeBytes[2]) << 16 | std::uint32_t(sizeBytes[3]) << 24);
        if (size < 0 || size > fileSize - std::int64_t(in.tellg()))
            return "header attribute '" + name + "' declares " + std::to_string(size) +
                   " bytes, more than the file holds";
        // OpenEXR reads fixed-size values and channel lists by their content, not by the declared
        // size, and gives unknown types the size declared: only the types a table holds, each
        // exactly as long as it says (a channel list off by one byte sent OpenEXR's walk into a
        // 2 GB opaque attribute, found by fuzzing).
        const int fixed = exrFixedSize(type);
        if (fixed < 0)
            return "header attribute '" + name + "' of type '" + type +
                   "', which no scattering table holds";
        if ((fixed > 0 && size != fixed) || (type == "floatvector" && size % 4 != 0))
            return "header attribute '" + name + "' of type " + type + " declares " +
                   std::to_string(size) + " bytes";
        std::string value(size_t(size), '\0');
        if (!in.read(value.data(), size)) return "header cut short";
        if (type == "chlist" && !chlistIsExactly(value, maxName))
            return "header attribute '" + name +
                   "': the channel list is not as long as it declares";
        // OpenEXR sizes its line offset table from the data window before we see the header.
        if (name == "dataWindow" && type == "box2i") {
            std::int32_t box[4];
            std::memcpy(box, value.data(), sizeof box);  // little-endian, as the file
            const std::int64_t width = std::int64_t(box[2]) - box[0] + 1,
                               height = std::int64_t(box[3]) - box[1] + 1;
            if (width < 2 || height < 1 || width > kMaxTableBins || height > kMaxTableBins)
                return "table size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is out of range";
        }
    }
}

}  // namespace

void writeScatteringTableExr(const std::string& path, const ScatteringTable& table)
{
    const ScatteringTableParams& p = table.params;
    const size_t rows = size_t(p.tauBins), entries = rows * size_t(p.thetaBins);
    if (table.P.size() != entries || table.standardError.size() != entries ||
        table.firstOrderP.size() != entries ||
        table.escapedByOrder.size() != rows * kTrackedOrders || table.unscattered.size() != rows ||
        table.scattered.size() != rows || table.absorbed.size() != rows)
        throw std::invalid_argument("writeScatteringTableExr: " + path +
                                    ": the table lacks P1 or its per-row tallies (made by hand?)");
    writeAtomically(path, [&](const std::string& tmp) {
        Imf::Header header(p.thetaBins, p.tauBins);
        header.channels().insert("P", Imf::Channel(Imf::FLOAT));
        header.channels().insert("P_error", Imf::Channel(Imf::FLOAT));
        header.channels().insert("P1", Imf::Channel(Imf::FLOAT));
        header.insert("nebula_table_version", Imf::IntAttribute(kScatteringTableFileVersion));
        header.insert("definition", Imf::StringAttribute(kDefinition));
        header.insert("g", Imf::DoubleAttribute(p.g));
        header.insert("albedo", Imf::DoubleAttribute(p.albedo));
        header.insert("tau_min", Imf::DoubleAttribute(p.tauMin));
        header.insert("tau_max", Imf::DoubleAttribute(p.tauMax));
        header.insert("tau_spacing",
                      Imf::StringAttribute(p.tauSpacing == TauSpacing::Log ? "log" : "linear"));
        header.insert("tau", Imf::FloatVectorAttribute(
                                 std::vector<float>(table.tau.begin(), table.tau.end())));
        header.insert("photons_per_tau", Imf::DoubleAttribute(double(table.photonsPerRow)));
        header.insert("seed", Imf::DoubleAttribute(double(p.seed)));
        header.insert("max_order", Imf::IntAttribute(p.maxOrder));
        auto floats = [](const std::vector<double>& v) {
            return Imf::FloatVectorAttribute(std::vector<float>(v.begin(), v.end()));
        };
        header.insert("escaped_by_order", floats(table.escapedByOrder));
        header.insert("unscattered", floats(table.unscattered));
        header.insert("scattered", floats(table.scattered));
        header.insert("absorbed", floats(table.absorbed));
        Imf::FrameBuffer frame;
        const size_t xStride = sizeof(float), yStride = xStride * p.thetaBins;
        frame.insert("P", Imf::Slice(Imf::FLOAT, (char*)table.P.data(), xStride, yStride));
        frame.insert("P_error",
                     Imf::Slice(Imf::FLOAT, (char*)table.standardError.data(), xStride, yStride));
        frame.insert("P1",
                     Imf::Slice(Imf::FLOAT, (char*)table.firstOrderP.data(), xStride, yStride));
        try {
            Imf::OutputFile file(tmp.c_str(), header);
            file.setFrameBuffer(frame);
            file.writePixels(p.tauBins);
        } catch (const std::exception& e) {
            throw InputError("cannot write " + path + ": " + e.what());
        }
    });
}

ScatteringTable readScatteringTableExr(const std::string& path)
{
    try {
        if (const std::string problem = exrHeaderProblem(path); !problem.empty())
            throw InputError("cannot read scattering table " + path + ": " + problem);
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const int version =
            requireAttribute<Imf::IntAttribute>(header, "nebula_table_version", path).value();
        if (version != kScatteringTableFileVersion)
            throw InputError(path + ": nebula_table_version " + std::to_string(version) +
                             ", expected " + std::to_string(kScatteringTableFileVersion) +
                             (version == 1
                                  ? " (version 1 tables lack the per-order escape fractions the "
                                    "renderer needs: make it again with nebula table)"
                                  : ""));
        ScatteringTable table;
        ScatteringTableParams& p = table.params;
        const Imath::Box2i window = header.dataWindow();
        p.thetaBins = window.max.x - window.min.x + 1;
        p.tauBins = window.max.y - window.min.y + 1;
        // (exrHeaderProblem checked this already; kept for the window's overflow-free ints.)
        if (p.thetaBins < 2 || p.tauBins < 1 || p.thetaBins > kMaxTableBins ||
            p.tauBins > kMaxTableBins)
            throw InputError(path + ": table size " + std::to_string(p.thetaBins) + "x" +
                             std::to_string(p.tauBins) + " is out of range");
        p.g = requireAttribute<Imf::DoubleAttribute>(header, "g", path).value();
        p.albedo = requireAttribute<Imf::DoubleAttribute>(header, "albedo", path).value();
        p.tauMin = requireAttribute<Imf::DoubleAttribute>(header, "tau_min", path).value();
        p.tauMax = requireAttribute<Imf::DoubleAttribute>(header, "tau_max", path).value();
        const std::string spacing =
            requireAttribute<Imf::StringAttribute>(header, "tau_spacing", path).value();
        if (spacing != "log" && spacing != "linear")
            throw InputError(path + ": tau_spacing '" + spacing + "', expected log or linear");
        p.tauSpacing = spacing == "log" ? TauSpacing::Log : TauSpacing::Linear;
        const std::vector<float>& tau =
            requireAttribute<Imf::FloatVectorAttribute>(header, "tau", path).value();
        if (int(tau.size()) != p.tauBins)
            throw InputError(path + ": 'tau' holds " + std::to_string(tau.size()) + " values for " +
                             std::to_string(p.tauBins) + " rows");
        table.tau.assign(tau.begin(), tau.end());
        // Counts stored as doubles: a value outside uint64's range made the conversion undefined
        // (found by fuzzing with UBSan).
        auto count = [&](const char* name) {
            const double v = requireAttribute<Imf::DoubleAttribute>(header, name, path).value();
            if (!(v >= 0.0 && v < 18446744073709551616.0))
                throw InputError(path + ": '" + name + "' is " + std::to_string(v) +
                                 ", expected a count");
            return uint64_t(v);
        };
        p.seed = count("seed");
        p.maxOrder = requireAttribute<Imf::IntAttribute>(header, "max_order", path).value();
        table.photonsPerRow = count("photons_per_tau");
        p.photonsPerTau = table.photonsPerRow;
        if (!header.channels().findChannel("P") || !header.channels().findChannel("P_error") ||
            !header.channels().findChannel("P1"))
            throw InputError(path + ": channels P, P_error and P1 are required");
        // Per-row tallies: their length is checked against the rows, every value finite.
        auto tally = [&](const char* name, size_t perRow) {
            const std::vector<float>& v =
                requireAttribute<Imf::FloatVectorAttribute>(header, name, path).value();
            if (v.size() != size_t(p.tauBins) * perRow)
                throw InputError(path + ": '" + name + "' holds " + std::to_string(v.size()) +
                                 " values, expected " + std::to_string(size_t(p.tauBins) * perRow));
            for (float x : v)
                if (!std::isfinite(x) || x < 0.0f || x > 1.0f)
                    throw InputError(path + ": '" + name + "' holds " + std::to_string(x) +
                                     ", expected fractions in [0, 1]");
            return std::vector<double>(v.begin(), v.end());
        };
        table.escapedByOrder = tally("escaped_by_order", kTrackedOrders);
        table.unscattered = tally("unscattered", 1);
        table.scattered = tally("scattered", 1);
        table.absorbed = tally("absorbed", 1);
        table.P.assign(size_t(p.tauBins) * p.thetaBins, 0.0f);
        table.standardError.assign(table.P.size(), 0.0f);
        table.firstOrderP.assign(table.P.size(), 0.0f);
        Imf::FrameBuffer frame;
        const size_t xStride = sizeof(float), yStride = xStride * p.thetaBins;
        const size_t origin = window.min.x * xStride + window.min.y * yStride;
        frame.insert("P", Imf::Slice(Imf::FLOAT, (char*)table.P.data() - origin, xStride, yStride));
        frame.insert("P_error", Imf::Slice(Imf::FLOAT, (char*)table.standardError.data() - origin,
                                           xStride, yStride));
        frame.insert("P1", Imf::Slice(Imf::FLOAT, (char*)table.firstOrderP.data() - origin, xStride,
                                      yStride));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        for (size_t i = 0; i < table.P.size(); ++i)
            if (!std::isfinite(table.P[i]) || table.P[i] < 0.0f ||
                !std::isfinite(table.firstOrderP[i]) || table.firstOrderP[i] < 0.0f ||
                table.firstOrderP[i] > table.P[i] * 1.0001f + 1e-30f)
                throw InputError(path + ": P or P1 at row " + std::to_string(i / p.thetaBins) +
                                 ", column " + std::to_string(i % p.thetaBins) +
                                 " is negative, not finite, or P1 > P");
        for (int i = 0; i < p.tauBins; ++i)
            if (!(table.escaped(i, 1) > 0.0) && table.tau[i] > 0.0)
                throw InputError(path + ": row " + std::to_string(i) +
                                 " has no first-order escape fraction (escaped_by_order)");
        return table;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError("cannot read scattering table " + path + ": " + e.what());
    }
}

}  // namespace nebula
