// Raw import: the first 8 bytes choose the layout (dims 1-16 each, element type, byte order,
// header bytes), the rest is the file. Size mismatches and bad values are VolumeImportErrors.
#include "FuzzTarget.h"
#include "data/RawVolumeReader.h"
#include "data/VolumeImport.h"

NEBULA_FUZZ_TARGET(raw_import)
{
    if (size < 8) return 0;
    static const nebula::RawElementType types[] = {
        nebula::RawElementType::UInt8, nebula::RawElementType::UInt16,
        nebula::RawElementType::Int16, nebula::RawElementType::Float32,
        nebula::RawElementType::Float64};
    nebula::RawVolumeLayout layout;
    layout.nx = 1 + data[0] % 16;
    layout.ny = 1 + data[1] % 16;
    layout.nz = 1 + data[2] % 16;
    layout.type = types[data[3] % 5];
    layout.byteOrder = data[4] & 1 ? nebula::ByteOrder::Big : nebula::ByteOrder::Little;
    layout.headerBytes = data[5] % 32;
    const auto negatives =
        data[6] & 1 ? nebula::NegativeValues::Clamp : nebula::NegativeValues::Reject;
    const nebula::fuzz::InputFile file("raw_import", data + 8, size - 8, ".raw");
    try {
        nebula::GridF grid = nebula::readRawVolume(file.path, layout);
        (void)nebula::checkImportValues(grid, "fuzz.raw", negatives);
    } catch (const nebula::VolumeImportError&) {
        // Documented; any other exception escapes and is a finding.
    }
    return 0;
}
