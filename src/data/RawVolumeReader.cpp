#include "data/RawVolumeReader.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "data/InputFile.h"

namespace nebula {

namespace {

bool hostIsLittleEndian()
{
    const uint16_t probe = 1;
    unsigned char first;
    std::memcpy(&first, &probe, 1);
    return first == 1;
}

// Element i of `bytes` (in the file's byte order) as a float.
template <class T>
float decode(const unsigned char* bytes, bool swap)
{
    unsigned char b[sizeof(T)];
    for (size_t k = 0; k < sizeof(T); ++k) b[k] = bytes[swap ? sizeof(T) - 1 - k : k];
    T value;
    std::memcpy(&value, b, sizeof(T));
    return float(value);
}

}  // namespace

size_t rawElementSize(RawElementType type)
{
    switch (type) {
        case RawElementType::UInt8:
            return 1;
        case RawElementType::UInt16:
        case RawElementType::Int16:
            return 2;
        case RawElementType::Float32:
            return 4;
        case RawElementType::Float64:
            return 8;
    }
    return 0;
}

const char* rawElementTypeName(RawElementType type)
{
    switch (type) {
        case RawElementType::UInt8:
            return "uint8";
        case RawElementType::UInt16:
            return "uint16";
        case RawElementType::Int16:
            return "int16";
        case RawElementType::Float32:
            return "float32";
        case RawElementType::Float64:
            return "float64";
    }
    return "?";
}

bool parseRawElementType(const std::string& name, RawElementType& type)
{
    for (RawElementType t : {RawElementType::UInt8, RawElementType::UInt16, RawElementType::Int16,
                             RawElementType::Float32, RawElementType::Float64})
        if (name == rawElementTypeName(t)) {
            type = t;
            return true;
        }
    return false;
}

bool parseByteOrder(const std::string& name, ByteOrder& order)
{
    if (name == "little")
        order = ByteOrder::Little;
    else if (name == "big")
        order = ByteOrder::Big;
    else
        return false;
    return true;
}

GridF readRawVolume(const std::string& path, const RawVolumeLayout& layout)
{
    checkImportDims(path, layout.nx, layout.ny, layout.nz);
    if (const std::string special = nonRegularFileProblem(path); !special.empty())
        throw VolumeImportError(path + ": cannot open: " + special);
    std::error_code error;
    const uint64_t actual = std::filesystem::file_size(path, error);
    if (error) throw VolumeImportError(path + ": cannot open: " + error.message());
    const size_t elementSize = rawElementSize(layout.type);
    const uint64_t voxels = uint64_t(layout.nx) * layout.ny * layout.nz;
    // The voxel bytes cannot overflow (dims <= 1024 each, 8-byte elements: 2^33), but a header
    // of up to 2^64 - 1 bytes can: compare what follows the header, never header + voxels.
    const uint64_t voxelBytes = voxels * elementSize;
    if (layout.headerBytes > actual)
        throw VolumeImportError(path + ": file is " + std::to_string(actual) +
                                " bytes, shorter than the header of " +
                                std::to_string(layout.headerBytes) + " bytes; check --raw-offset");
    const uint64_t expected = layout.headerBytes + voxelBytes;  // header <= file size: no wrap
    if (actual - layout.headerBytes != voxelBytes)
        throw VolumeImportError(
            path + ": file is " + std::to_string(actual) + " bytes; expected " +
            std::to_string(expected) + " = " + std::to_string(layout.headerBytes) + " header + " +
            std::to_string(layout.nx) + "x" + std::to_string(layout.ny) + "x" +
            std::to_string(layout.nz) + " x " + std::to_string(elementSize) + " bytes (" +
            rawElementTypeName(layout.type) + "); check --raw-dims, --raw-type and --raw-offset");
    std::ifstream file(path, std::ios::binary);
    if (!file) throw VolumeImportError(path + ": cannot open: " + std::strerror(errno));
    file.seekg(std::streamoff(layout.headerBytes));

    const bool swap = (layout.byteOrder == ByteOrder::Little) != hostIsLittleEndian();
    GridF grid(layout.nx, layout.ny, layout.nz);
    std::vector<float>& values = grid.values();
    // One z slice at a time: bounded extra memory for any volume size.
    const size_t sliceVoxels = size_t(layout.nx) * layout.ny;
    std::vector<unsigned char> bytes(sliceVoxels * elementSize);
    for (int z = 0; z < layout.nz; ++z) {
        if (!file.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
            throw VolumeImportError(path + ": read failed at slice z " + std::to_string(z) +
                                    " (file changed or truncated while reading?)");
        float* out = values.data() + size_t(z) * sliceVoxels;
        const unsigned char* in = bytes.data();
        for (size_t i = 0; i < sliceVoxels; ++i, in += elementSize) {
            switch (layout.type) {
                case RawElementType::UInt8:
                    out[i] = float(*in);
                    break;
                case RawElementType::UInt16:
                    out[i] = decode<uint16_t>(in, swap);
                    break;
                case RawElementType::Int16:
                    out[i] = decode<int16_t>(in, swap);
                    break;
                case RawElementType::Float32:
                    out[i] = decode<float>(in, swap);
                    break;
                case RawElementType::Float64:
                    out[i] = decode<double>(in, swap);
                    break;
            }
        }
    }
    return grid;
}

}  // namespace nebula
