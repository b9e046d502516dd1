// PNG and EXR writers: round trips, row order, atomic writes, unwritable targets.
// No GL context: unit tier, in the executable that links the app library (tests/CMakeLists.txt).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/ExitCodes.h"
#include "app/ImageWriter.h"

namespace nebula::test {
namespace {

std::string outputPath(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
}

namespace fs = std::filesystem;

LdrImage gradientLdr(int w, int h)
{
    LdrImage image{w, h, std::vector<uint8_t>(size_t(w) * h * 4)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = &image.rgba[(size_t(y) * w + x) * 4];
            p[0] = uint8_t(x * 255 / (w - 1));
            p[1] = uint8_t(y * 255 / (h - 1));  // row 0 (top) dark, bottom bright
            p[2] = uint8_t((x * 7 + y * 13) & 255);
            p[3] = 255;
        }
    return image;
}

TEST(ImageWriter, PngRoundTripIsExactAndTopRowFirst)
{
    const LdrImage image = gradientLdr(37, 23);  // odd sizes catch row-stride mistakes
    const std::string path = outputPath("roundtrip.png");
    writePng(path, image);
    const LdrImage back = readPng(path);
    ASSERT_EQ(back.width, 37);
    ASSERT_EQ(back.height, 23);
    EXPECT_EQ(back.rgba, image.rgba);
}

TEST(ImageWriter, ExrRoundTripIsExactFloat)
{
    HdrImage image;
    image.width = 19;
    image.height = 11;
    for (int i = 0; i < 19 * 11 * 4; ++i)
        image.rgba.push_back(float(i) * 0.37f - 20.0f + 1e-3f * i * i);
    image.rgba[5] = 65504.0f * 4.0f;  // beyond half range: must survive as 32-bit float
    const std::string path = outputPath("roundtrip.exr");
    writeExr(path, image);
    const HdrImage back = readExr(path);
    ASSERT_EQ(back.width, 19);
    ASSERT_EQ(back.height, 11);
    EXPECT_EQ(back.rgba, image.rgba);
}

TEST(ImageWriter, LeavesNoTemporaryFilesBehind)
{
    const fs::path dir = outputPath("atomic");
    fs::remove_all(dir);
    ensureWritableDirectory(dir.string());
    writePng((dir / "a.png").string(), gradientLdr(16, 16));
    HdrImage hdr{16, 16, std::vector<float>(16 * 16 * 4, 0.5f)};
    writeExr((dir / "a.exr").string(), hdr);
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"a.exr", "a.png"}));
}

TEST(ImageWriter, UnwritableTargetsAreInputErrors)
{
    EXPECT_THROW(writePng("/nonexistent-folder/x.png", gradientLdr(16, 16)), InputError);
    EXPECT_THROW(ensureWritableDirectory("/proc/nebula-cannot-create"), InputError);
    const fs::path file = outputPath("plain-file");
    {
        std::ofstream(file.string()) << "x";
    }
    EXPECT_THROW(ensureWritableDirectory(file.string()), InputError);
}

TEST(ImageWriter, CorruptInputsAreInputErrors)
{
    const fs::path bad = outputPath("garbage.exr");
    {
        std::ofstream(bad.string(), std::ios::binary) << "not an exr file at all";
    }
    EXPECT_THROW(readExr(bad.string()), InputError);
    EXPECT_THROW(readPng(outputPath("does-not-exist.png")), InputError);
}

}  // namespace
}  // namespace nebula::test
