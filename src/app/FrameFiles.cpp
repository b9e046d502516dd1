#include "app/FrameFiles.h"

#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <cstdio>
#include <filesystem>

#include "data/InputFile.h"
#include "data/PngCheck.h"

namespace nebula {

std::string framePath(const std::string& dir, const std::string& stem, int frame, const char* ext)
{
    char name[48];
    std::snprintf(name, sizeof name, "_%04d.%s", frame, ext);
    return (std::filesystem::path(dir) / (stem + name)).string();
}

std::string framePattern(const std::string& dir, const std::string& stem, const char* ext)
{
    return (std::filesystem::path(dir) / (stem + "_%04d." + ext)).string();
}

namespace {

std::string sizeProblem(int width, int height, int expectedWidth, int expectedHeight)
{
    if (width == expectedWidth && height == expectedHeight) return "";
    return "it is " + std::to_string(width) + "x" + std::to_string(height) + ", not " +
           std::to_string(expectedWidth) + "x" + std::to_string(expectedHeight);
}

}  // namespace

std::string pngFrameProblem(const std::string& path, int width, int height)
{
    if (const std::string problem = regularFileProblem(path); !problem.empty()) return problem;
    const PngCheck png = checkPngStructure(path);
    if (!png.isPng) return "not a PNG";
    if (!png.problem.empty()) return png.problem;
    return sizeProblem(int(png.width), int(png.height), width, height);
}

std::string exrFrameProblem(const std::string& path, int width, int height)
{
    if (const std::string problem = regularFileProblem(path); !problem.empty()) return problem;
    try {
        Imf::InputFile file(path.c_str());
        // Every scan line block present: a file cut short has a header but not its pixels.
        if (!file.isComplete()) return "its pixels are incomplete";
        const Imath::Box2i window = file.header().dataWindow();
        return sizeProblem(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1, width,
                           height);
    } catch (const std::exception& e) {
        return e.what();
    }
}

}  // namespace nebula
