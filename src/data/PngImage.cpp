#include "data/PngImage.h"

#include <png.h>

#include <cstring>

#include "data/InputFile.h"
#include "data/MemoryBudget.h"
#include "data/PngCheck.h"

namespace nebula {

RgbImageLoad readPngRgb8(const std::string& path)
{
    RgbImageLoad out;
    if (const std::string problem = regularFileProblem(path); !problem.empty()) {
        out.error = problem;
        return out;
    }
    const PngCheck check = checkPngStructure(path);
    if (!check.isPng) {
        out.error = path + ": not a PNG file" + (check.problem.empty() ? "" : ": " + check.problem);
        return out;
    }
    if (!check.problem.empty()) {
        out.error = path + ": " + check.problem;
        return out;
    }
    // libpng's own limit (PNG_USER_WIDTH_MAX) is 1e6; the budget is what really bounds it.
    const std::uint64_t bytes =
        saturatingMultiply(saturatingMultiply(check.width, check.height), 3);
    if (const std::string problem =
            memoryBudgetProblem(bytes, path + ": the " + std::to_string(check.width) + "x" +
                                           std::to_string(check.height) + " image");
        !problem.empty()) {
        out.error = problem;
        return out;
    }
    // libpng's simplified API reports errors as values (no setjmp here) and converts every
    // colour type and bit depth to the one format asked for.
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str())) {
        out.error = path + ": cannot decode the PNG: " + image.message;
        png_image_free(&image);
        return out;
    }
    if (image.width != check.width || image.height != check.height) {
        out.error = path + ": the decoder and the header disagree on the size";
        png_image_free(&image);
        return out;
    }
    image.format = PNG_FORMAT_RGB;
    out.image.width = int(image.width);
    out.image.height = int(image.height);
    out.image.rgb.resize(PNG_IMAGE_SIZE(image));
    png_color black{0, 0, 0};  // under any transparency
    if (!png_image_finish_read(&image, &black, out.image.rgb.data(), 0, nullptr)) {
        out.error = path + ": cannot decode the PNG: " + image.message;
        out.image = RgbImage{};
        png_image_free(&image);
        return out;
    }
    png_image_free(&image);
    out.ok = true;
    return out;
}

std::string writePngRgb8(const std::string& path, const RgbImage& image)
{
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
        return path + ": not a valid RGB image to write (" + std::to_string(image.width) + "x" +
               std::to_string(image.height) + ", " + std::to_string(image.rgb.size()) + " bytes)";
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = png_uint_32(image.width);
    png.height = png_uint_32(image.height);
    png.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr)) {
        const std::string why = path + ": cannot write the PNG: " + png.message;
        png_image_free(&png);
        return why;
    }
    png_image_free(&png);
    return "";
}

}  // namespace nebula
