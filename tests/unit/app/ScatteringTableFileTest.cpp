// The scattering table's EXR file: exact round trip of values and parameters, and rejection of
// EXR files that are not tables. No GL context: unit tier, in the executable that links the app
// library (tests/CMakeLists.txt).

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "data/ScatteringTableFile.h"

namespace nebula::test {
namespace {

std::string outputPath(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
}

TEST(ScatteringTableFile, RoundTripIsExact)
{
    ScatteringTableParams params;
    params.tauBins = 5;
    params.thetaBins = 12;
    params.photonsPerTau = 16384;
    params.seed = 9;
    const ScatteringTable table = buildScatteringTable(params);
    const std::string path = outputPath("table.exr");
    writeScatteringTableExr(path, table);
    const ScatteringTable back = readScatteringTableExr(path);
    EXPECT_EQ(back.P, table.P);  // 32-bit float channels: bit-exact
    EXPECT_EQ(back.standardError, table.standardError);
    ASSERT_EQ(back.tau.size(), table.tau.size());
    for (size_t i = 0; i < table.tau.size(); ++i)
        EXPECT_FLOAT_EQ(float(back.tau[i]), float(table.tau[i]));  // stored as float
    EXPECT_EQ(back.params.g, table.params.g);
    EXPECT_EQ(back.params.albedo, table.params.albedo);
    EXPECT_EQ(back.params.seed, table.params.seed);
    EXPECT_EQ(back.photonsPerRow, table.photonsPerRow);
    // The lookup a renderer does must give the same answer from the file.
    EXPECT_EQ(back.lookup(0.05, 0.3), table.lookup(0.05, 0.3));
    // Everything the renderer's band table reads (reflection_optics.h Q_1 = P_1 / S_1): the
    // first-order histogram bit-exact, the per-order escape fractions and tallies as float.
    EXPECT_EQ(back.firstOrderP, table.firstOrderP);
    ASSERT_EQ(back.escapedByOrder.size(), table.escapedByOrder.size());
    for (size_t i = 0; i < table.escapedByOrder.size(); ++i)
        EXPECT_EQ(back.escapedByOrder[i], double(float(table.escapedByOrder[i])));
    for (size_t i = 0; i < table.absorbed.size(); ++i) {
        EXPECT_EQ(back.absorbed[i], double(float(table.absorbed[i])));
        EXPECT_EQ(back.scattered[i], double(float(table.scattered[i])));
        EXPECT_EQ(back.unscattered[i], double(float(table.unscattered[i])));
    }
}

// A version-1 file (no P1, no per-order tallies) was read as if complete and drew Q = P / tau:
// refused, with a message that says how to make a new one.
TEST(ScatteringTableFile, AVersionOneTableIsRefusedNotMisread)
{
    ScatteringTableParams params;
    params.tauBins = 3;
    params.thetaBins = 8;
    params.photonsPerTau = 16384;
    const std::string path = outputPath("table-v1.exr");
    {
        Imf::Header header(params.thetaBins, params.tauBins);
        header.channels().insert("P", Imf::Channel(Imf::FLOAT));
        header.channels().insert("P_error", Imf::Channel(Imf::FLOAT));
        header.insert("nebula_table_version", Imf::IntAttribute(1));
        std::vector<float> zeros(size_t(params.thetaBins) * params.tauBins, 0.0f);
        Imf::FrameBuffer frame;
        const size_t xStride = sizeof(float), yStride = xStride * params.thetaBins;
        frame.insert("P", Imf::Slice(Imf::FLOAT, (char*)zeros.data(), xStride, yStride));
        frame.insert("P_error", Imf::Slice(Imf::FLOAT, (char*)zeros.data(), xStride, yStride));
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(frame);
        file.writePixels(params.tauBins);
    }
    try {
        readScatteringTableExr(path);
        FAIL() << "read a version-1 table";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("nebula_table_version 1, expected 2"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("nebula table"), std::string::npos) << e.what();
    }
}

// The writer refuses a table that lacks what the reader requires (a table made by hand).
TEST(ScatteringTableFile, ATableWithoutItsTalliesIsNotWritten)
{
    ScatteringTable table;
    table.params.tauBins = 2;
    table.params.thetaBins = 4;
    table.tau = {0.1, 1.0};
    table.P.assign(8, 0.1f);
    table.standardError.assign(8, 0.0f);
    EXPECT_THROW(writeScatteringTableExr(outputPath("table-by-hand.exr"), table),
                 std::invalid_argument);
}

TEST(ScatteringTableFile, AnImageIsNotATable)
{
    HdrImage image{16, 8, std::vector<float>(16 * 8 * 4, 1.0f)};
    const std::string path = outputPath("not-a-table.exr");
    writeExr(path, image);
    try {
        readScatteringTableExr(path);
        FAIL() << "accepted an ordinary image";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("nebula_table_version"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace nebula::test
