#pragma once
// A PNG's pixels as 8-bit RGB, for the readers that work on images without OSG (the
// photographs of data/NebulaPhotographs.h). Palette, grey, 16-bit and alpha PNGs are all
// converted (alpha composited on black, 16-bit rounded to 8); values stay as stored (sRGB
// encoded, not linearised).
//
// The file is user input: it must be a regular file (data/InputFile.h), its chunks and CRCs are
// checked before libpng sees it (data/PngCheck.h), and its declared size is checked against the
// memory budget (data/MemoryBudget.h) before the pixels are allocated.

#include <cstdint>
#include <string>
#include <vector>

namespace nebula {

struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // rows from the file's first, 3 bytes a pixel

    const std::uint8_t* pixel(int x, int y) const
    {
        return &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
    }
};

struct RgbImageLoad {
    bool ok = false;
    std::string error;  // names the file
    RgbImage image;
};

RgbImageLoad readPngRgb8(const std::string& path);

// Writes 8-bit RGB as a PNG (for derived images a person looks at: the star-removed
// photographs of data/PhotoStarRemoval.h). Empty on success, else why, naming the file.
std::string writePngRgb8(const std::string& path, const RgbImage& image);

}  // namespace nebula
