// The small helpers every reader and writer goes through for hostile input (issue 15): the
// regular-file check, the memory budget, the temporaries' registry and stale sweep, the PNG
// structure check. The CLI tests (tests/cli/HostileInputTests.cmake) run them end to end.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "data/InputFile.h"
#include "data/MemoryBudget.h"
#include "data/PngCheck.h"
#include "data/TemporaryFiles.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;

std::string freshDir(const std::string& name)
{
    const std::string dir = std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeBytes(const std::string& path, const std::string& bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

bool contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

TEST(InputFile, RegularFilesPassEverythingElseIsNamed)
{
    const std::string dir = freshDir("input-file");
    writeBytes(dir + "/plain", "x");
    EXPECT_EQ(regularFileProblem(dir + "/plain"), "");
    ASSERT_EQ(::mkfifo((dir + "/pipe").c_str(), 0600), 0);
    EXPECT_EQ(regularFileProblem(dir + "/pipe"),
              dir + "/pipe: cannot open: is a FIFO (named pipe), not a regular file");
    EXPECT_EQ(nonRegularFileProblem(dir + "/pipe"), "is a FIFO (named pipe), not a regular file");
    EXPECT_TRUE(contains(regularFileProblem(dir), "is a directory"));
    EXPECT_TRUE(contains(regularFileProblem("/dev/null"), "is a character device"));
    EXPECT_TRUE(
        contains(regularFileProblem(dir + "/none"), "cannot open (No such file or directory)"));
    EXPECT_EQ(nonRegularFileProblem(dir + "/none"), "");  // the caller's open says that
}

TEST(MemoryBudget, SaturatesInsteadOfWrapping)
{
    const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
    EXPECT_EQ(saturatingMultiply(std::uint64_t(1) << 40, std::uint64_t(1) << 30), max);
    EXPECT_EQ(saturatingMultiply(1024, 1024), 1048576u);
    EXPECT_EQ(saturatingAdd(max, 1), max);
    EXPECT_EQ(formatMiB(1), "1 MiB");  // rounded up: never "0 MiB" for something
    EXPECT_EQ(formatMiB(std::uint64_t(3) << 20), "3 MiB");
    EXPECT_EQ(formatMiB(max), "more than 16 EiB");
}

TEST(MemoryBudget, EnvironmentOverridesAndBadValuesFallBack)
{
    const char* saved = std::getenv("NEBULA_MEMORY_BUDGET_MIB");
    const std::string keep = saved ? saved : "";
    ::setenv("NEBULA_MEMORY_BUDGET_MIB", "8", 1);
    EXPECT_EQ(memoryBudget().bytes, std::uint64_t(8) << 20);
    EXPECT_EQ(memoryBudgetProblem(std::uint64_t(8) << 20, "x"), "");
    EXPECT_EQ(memoryBudgetProblem((std::uint64_t(8) << 20) + 1, "the thing"),
              "the thing needs 9 MiB of memory; the budget is 8 MiB (NEBULA_MEMORY_BUDGET_MIB)");
    for (const char* bad : {"0", "-5", "lots", "12abc"}) {
        ::setenv("NEBULA_MEMORY_BUDGET_MIB", bad, 1);
        EXPECT_NE(memoryBudget().origin, "NEBULA_MEMORY_BUDGET_MIB") << bad;
        EXPECT_GT(memoryBudget().bytes, 0u) << bad;
    }
    if (saved)
        ::setenv("NEBULA_MEMORY_BUDGET_MIB", keep.c_str(), 1);
    else
        ::unsetenv("NEBULA_MEMORY_BUDGET_MIB");
}

TEST(TemporaryFiles, RegisteredPathsAreUnlinkedOnRequest)
{
    const std::string dir = freshDir("temporaries-registry");
    const std::string path = dir + "/out.h5" + temporaryMarker();
    writeBytes(path, "partial");
    {
        const TemporaryFileRegistration registration(path);
        EXPECT_EQ(unlinkRegisteredTemporaries(), 1);
        EXPECT_FALSE(fs::exists(path));
    }
    writeBytes(path, "partial");
    EXPECT_EQ(unlinkRegisteredTemporaries(), 0);  // unregistered when the registration went
    EXPECT_TRUE(fs::exists(path));
}

TEST(TemporaryFiles, StaleSweepRemovesOnlyDeadProcessesTemporaries)
{
    const std::string dir = freshDir("temporaries-stale");
    // 2147483646 is above any pid_max: never a live process.
    const std::string dead[] = {"a.h5.partial-2147483646", ".frame_0001.partial-2147483646.png"};
    const std::string kept[] = {"b.h5.partial-" + std::to_string(::getpid()),  // ours
                                "c.h5.partial-1",                              // init: alive
                                "d.h5.partial-2147483646.png.bak",  // not a temporary's name
                                "e.h5.partial-",
                                "f.h5.partial-12x",
                                "complete.h5"};
    for (const std::string& name : dead) writeBytes(dir + "/" + name, "x");
    for (const std::string& name : kept) writeBytes(dir + "/" + name, "x");
    const std::vector<std::string> removed = removeStaleTemporaries(dir);
    EXPECT_EQ(removed.size(), 2u);
    for (const std::string& name : dead) EXPECT_FALSE(fs::exists(dir + "/" + name)) << name;
    for (const std::string& name : kept) EXPECT_TRUE(fs::exists(dir + "/" + name)) << name;
}

// A 1x1 RGB PNG, as bytes (made with Python's zlib, so its CRCs are not ours).
std::string tinyPng()
{
    return std::string(
        "\x89PNG\r\n\x1a\n"
        "\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0\x90\x77\x53\xde"
        "\0\0\0\x0cIDAT\x78\xda\x63\xf8\xcf\xc0\0\0\x03\x01\x01\0\xf7\x03\x41\x43"
        "\0\0\0\0IEND\xae\x42\x60\x82",
        8 + 25 + 24 + 12);
}

TEST(PngCheck, SoundTruncatedCorruptAndOtherFiles)
{
    const std::string dir = freshDir("png-check");
    const std::string good = tinyPng();
    writeBytes(dir + "/good.png", good);
    const PngCheck ok = checkPngStructure(dir + "/good.png");
    EXPECT_TRUE(ok.isPng);
    EXPECT_EQ(ok.problem, "");
    EXPECT_EQ(ok.width, 1u);
    EXPECT_EQ(ok.height, 1u);
    for (size_t cut : {size_t(8), size_t(20), size_t(40), good.size() - 1}) {
        writeBytes(dir + "/cut.png", good.substr(0, cut));
        EXPECT_TRUE(contains(checkPngStructure(dir + "/cut.png").problem, "truncated PNG")) << cut;
    }
    std::string corrupt = good;
    corrupt[8 + 25 + 8 + 3] ^= 0x40;  // a byte of IDAT's data
    writeBytes(dir + "/crc.png", corrupt);
    EXPECT_EQ(checkPngStructure(dir + "/crc.png").problem,
              "corrupt PNG: CRC error in the IDAT chunk at byte 33");
    writeBytes(dir + "/jpeg.jpg", "\xff\xd8\xff\xe0 not checked here");
    const PngCheck other = checkPngStructure(dir + "/jpeg.jpg");
    EXPECT_FALSE(other.isPng);
    EXPECT_EQ(other.problem, "");
}

}  // namespace
}  // namespace nebula
