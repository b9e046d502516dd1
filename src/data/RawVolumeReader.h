#pragma once
// A scalar volume from a headerless binary file (the "brick of values" many simulation codes
// and volume tools write): nx*ny*nz elements of one type, x varying fastest, then y, then z,
// after an optional header of `headerBytes` that is skipped. The file's size must be exactly
// headerBytes + nx*ny*nz*elementSize: anything else means wrong dims, type or offset, and
// guessing would give a scrambled volume.

#include <cstdint>
#include <string>

#include "data/Grid3.h"
#include "data/VolumeImport.h"

namespace nebula {

enum class RawElementType { UInt8, UInt16, Int16, Float32, Float64 };
enum class ByteOrder { Little, Big };

struct RawVolumeLayout {
    int nx = 0, ny = 0, nz = 0;
    RawElementType type = RawElementType::Float32;
    ByteOrder byteOrder = ByteOrder::Little;
    uint64_t headerBytes = 0;
};

size_t rawElementSize(RawElementType type);
const char* rawElementTypeName(RawElementType type);  // "float32", ...
// Parses "uint8", "uint16", "int16", "float32", "float64"; false on anything else.
bool parseRawElementType(const std::string& name, RawElementType& type);
// Parses "little", "big"; false on anything else.
bool parseByteOrder(const std::string& name, ByteOrder& order);

// Reads the file as floats (integers are converted exactly, float64 rounded). Throws
// VolumeImportError naming the file: cannot open, absurd dims, size mismatch (expected vs
// actual bytes), read failure. Values are not checked here (see checkImportValues).
GridF readRawVolume(const std::string& path, const RawVolumeLayout& layout);

}  // namespace nebula
