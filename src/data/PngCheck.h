#pragma once
// A PNG's chunk structure checked before a decoder sees it. OSG's png plugin feeds libpng from a
// stream and does not stop on a short read, so a PNG cut inside a chunk (or with a bad chunk
// CRC) made libpng warn "zTXt: CRC error" forever. Here every chunk's length, type and CRC are
// checked, IHDR must come first and IEND last, and nothing may be missing: a file that passes
// can be decoded without reading past its end.

#include <cstdint>
#include <string>

namespace nebula {

struct PngCheck {
    bool isPng = false;   // starts with the PNG signature (other formats are not checked here)
    std::string problem;  // empty when the structure is sound (or the file is not a PNG)
    std::uint32_t width = 0, height = 0;  // from IHDR, when it was read
};

// Reads the file through (streamed: bounded memory). `path` must be a regular file
// (data/InputFile.h). The problem does not name the path; the caller's message does.
PngCheck checkPngStructure(const std::string& path);

}  // namespace nebula
