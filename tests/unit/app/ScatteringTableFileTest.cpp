// The scattering table's EXR file: exact round trip of values and parameters, and rejection of
// EXR files that are not tables. No GL context: unit tier, in the executable that links the app
// library (tests/CMakeLists.txt).

#include <string>

#include <gtest/gtest.h>

#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "app/ScatteringTableFile.h"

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
        EXPECT_NE(std::string(e.what()).find("nebula_table_version"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace nebula::test
