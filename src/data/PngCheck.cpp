#include "data/PngCheck.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

namespace nebula {

namespace {

// CRC-32 as PNG (ISO 3309) defines it: polynomial 0xEDB88320, reflected, inverted.
const std::array<std::uint32_t, 256>& crcTable()
{
    static const std::array<std::uint32_t, 256> table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t n = 0; n < 256; ++n) {
            std::uint32_t c = n;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[n] = c;
        }
        return t;
    }();
    return table;
}

std::uint32_t updateCrc(std::uint32_t crc, const unsigned char* data, std::size_t size)
{
    const auto& table = crcTable();
    for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
    return crc;
}

std::uint32_t bigEndian32(const unsigned char* p)
{
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

bool isLetter(unsigned char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

}  // namespace

PngCheck checkPngStructure(const std::string& path)
{
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    PngCheck result;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        result.problem = std::string("cannot open (") + std::strerror(errno) + ")";
        return result;
    }
    unsigned char head[8] = {};
    if (!in.read(reinterpret_cast<char*>(head), 8) || std::memcmp(head, signature, 8) != 0)
        return result;  // not a PNG: nothing to say here
    result.isPng = true;
    std::vector<unsigned char> buffer(1 << 16);
    bool first = true;
    for (std::uint64_t offset = 8;;) {
        unsigned char header[8];
        if (!in.read(reinterpret_cast<char*>(header), 8)) {
            result.problem = "truncated PNG: the file ends at byte " + std::to_string(offset) +
                             " without an IEND chunk";
            return result;
        }
        const std::uint32_t length = bigEndian32(header);
        const std::string type(reinterpret_cast<const char*>(header + 4), 4);
        if (length > 0x7FFFFFFFu || !isLetter(header[4]) || !isLetter(header[5]) ||
            !isLetter(header[6]) || !isLetter(header[7])) {
            result.problem = "corrupt PNG: no valid chunk at byte " + std::to_string(offset);
            return result;
        }
        if (first != (type == "IHDR")) {
            result.problem =
                first ? "corrupt PNG: the first chunk is not IHDR"
                      : "corrupt PNG: a second IHDR chunk at byte " + std::to_string(offset);
            return result;
        }
        std::uint32_t crc = updateCrc(0xFFFFFFFFu, header + 4, 4);
        std::uint32_t left = length;
        bool ihdrRead = false;
        while (left > 0) {
            const std::size_t n = std::min<std::size_t>(left, buffer.size());
            if (!in.read(reinterpret_cast<char*>(buffer.data()), std::streamsize(n))) {
                result.problem = "truncated PNG: the " + type + " chunk at byte " +
                                 std::to_string(offset) + " is cut short (" +
                                 std::to_string(length) + " bytes declared)";
                return result;
            }
            if (first && !ihdrRead && length == 13 && n == 13) {
                result.width = bigEndian32(buffer.data());
                result.height = bigEndian32(buffer.data() + 4);
                ihdrRead = true;
            }
            crc = updateCrc(crc, buffer.data(), n);
            left -= std::uint32_t(n);
        }
        unsigned char stored[4];
        if (!in.read(reinterpret_cast<char*>(stored), 4)) {
            result.problem = "truncated PNG: the " + type + " chunk at byte " +
                             std::to_string(offset) + " has no CRC";
            return result;
        }
        if ((crc ^ 0xFFFFFFFFu) != bigEndian32(stored)) {
            result.problem = "corrupt PNG: CRC error in the " + type + " chunk at byte " +
                             std::to_string(offset);
            return result;
        }
        if (first && (length != 13 || result.width == 0 || result.height == 0 ||
                      result.width > 0x7FFFFFFFu || result.height > 0x7FFFFFFFu)) {
            result.problem = "corrupt PNG: bad IHDR (image size " + std::to_string(result.width) +
                             "x" + std::to_string(result.height) + ")";
            return result;
        }
        first = false;
        offset += 12 + std::uint64_t(length);
        if (type == "IEND") return result;
    }
}

}  // namespace nebula
