// Nebula files (HDF5): round trip, and the ways a file can be wrong.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "NebulaFileDamage.h"
#include "data/NebulaFile.h"
#include "data/NebulaGenerator.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;
using test::expectRejected;

std::string out(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
}

NebulaVolume smallNebula()
{
    // Generated once: every damaged-file test starts from it, and the generator is the slow part.
    static const NebulaVolume volume = [] {
        GeneratorParams params;
        params.resolution = 32;
        return generateNebula(params);
    }();
    return volume;
}

TEST(NebulaFile, RoundTripHoldsTheHalfRoundedVoxels)
{
    const NebulaVolume volume = smallNebula();
    const std::string path = out("roundtrip.nebula.h5");
    writeNebulaFile(path, volume, "test", "generated for a test");
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.volume.levels.size(), volume.levels.size());
    EXPECT_EQ(read.info.resolutions, (std::vector<int>{32, 16}));
    EXPECT_EQ(read.info.timeSteps, 1);
    EXPECT_EQ(read.info.provenance, "generated for a test");
    for (size_t l = 0; l < volume.levels.size(); ++l) {
        GridF density = volume.levels[l].density, emission = volume.levels[l].emission;
        quantizeToHalf(density);
        quantizeToHalf(emission);
        // Exactly equal: the file stores binary16, as the GPU texture does.
        EXPECT_EQ(read.volume.levels[l].density.values(), density.values());
        EXPECT_EQ(read.volume.levels[l].emission.values(), emission.values());
        EXPECT_TRUE(read.volume.levels[l].hasOiii());
    }
    EXPECT_FALSE(fs::exists(path + ".partial-" + std::to_string(::getpid())));
}

// Writes a valid file, then damages it with `damage(file id)` through the HDF5 API.
template <class Damage>
std::string damagedFile(const std::string& name, Damage damage)
{
    const std::string path = out(name);
    writeNebulaFile(path, smallNebula(), "test", "to be damaged");
    return test::damageInPlace(path, damage);
}

TEST(NebulaFile, RejectsMissingFileAndNonHdf5)
{
    expectRejected(out("nope.h5"), "cannot open");
    const std::string text = out("text.h5");
    std::ofstream(text) << "format = 1\n";
    expectRejected(text, "not an HDF5 file");
    const std::string empty = out("empty.h5");
    std::ofstream(empty).close();
    expectRejected(empty, "not an HDF5 file");
}

TEST(NebulaFile, RejectsTruncatedFile)
{
    const std::string path = out("truncated.nebula.h5");
    writeNebulaFile(path, smallNebula(), "test", "to be truncated");
    fs::resize_file(path, fs::file_size(path) / 2);
    const NebulaFileReadResult read = readNebulaFile(path);
    EXPECT_FALSE(read.ok());
    EXPECT_NE(read.error.find(path), std::string::npos) << read.error;
}

TEST(NebulaFile, RejectsWrongFormatAndVersion)
{
    expectRejected(damagedFile("format.h5", [](hid_t f) { H5Adelete(f, "format"); }),
                   "missing attribute 'format'");
    expectRejected(damagedFile("version.h5", [](hid_t f) { test::setFormatVersion(f, 7); }),
                   "format_version 7 is not supported");
}

TEST(NebulaFile, RejectsMissingChannelAndLevel)
{
    expectRejected(
        damagedFile("channel.h5", [](hid_t f) { H5Ldelete(f, "level_16/emission", H5P_DEFAULT); }),
        "/level_16/emission: missing dataset");
    expectRejected(damagedFile("level.h5", [](hid_t f) { H5Ldelete(f, "level_16", H5P_DEFAULT); }),
                   "/level_16: missing");
}

TEST(NebulaFile, RejectsWrongShapeAndBadValues)
{
    expectRejected(damagedFile("shape.h5",
                               [](hid_t f) {
                                   H5Ldelete(f, "level_16/density", H5P_DEFAULT);
                                   const hsize_t dims[4] = {1, 16, 16, 8};
                                   hid_t s = H5Screate_simple(4, dims, nullptr);
                                   hid_t d = H5Dcreate2(f, "level_16/density", H5T_IEEE_F32LE, s,
                                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
                                   H5Dclose(d);
                                   H5Sclose(s);
                               }),
                   "expected shape [1][16][16][16], got [1][16][16][8]");
    expectRejected(damagedFile("nan.h5",
                               [](hid_t f) {
                                   hid_t d = H5Dopen2(f, "level_16/density", H5P_DEFAULT);
                                   std::vector<float> v(16 * 16 * 16, 0.5f);
                                   v[5] = std::nanf("");
                                   H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                            v.data());
                                   H5Dclose(d);
                               }),
                   "voxel [0][0][0][5] is nan");
    expectRejected(damagedFile("int.h5",
                               [](hid_t f) {
                                   H5Ldelete(f, "level_16/emission", H5P_DEFAULT);
                                   const hsize_t dims[4] = {1, 16, 16, 16};
                                   hid_t s = H5Screate_simple(4, dims, nullptr);
                                   hid_t d = H5Dcreate2(f, "level_16/emission", H5T_STD_I32LE, s,
                                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
                                   H5Dclose(d);
                                   H5Sclose(s);
                               }),
                   "expected a floating-point dataset");
}

// Format version 2: the oiii channel, provenance, several time steps, and version 1 still read.

NebulaFileMetadata prepMetadata()
{
    NebulaFileMetadata m;
    m.creator = "test";
    m.description = "prep parameters";
    m.commandLine = "nebula prep 'in put.raw' --raw-dims 8,8,8 -o out.h5";
    m.source = "/data/in put.raw (raw float32)";
    return m;
}

TEST(NebulaFile, Version2RoundTripsOiiiAndProvenance)
{
    const NebulaVolume volume = smallNebula();
    ASSERT_TRUE(volume.finest().hasOiii());
    const std::string path = out("v2.nebula.h5");
    writeNebulaFile(path, volume, prepMetadata());
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.info.formatVersion, 2);
    EXPECT_EQ(read.info.channels, "density,emission,oiii");
    EXPECT_TRUE(read.info.hasOiii);
    EXPECT_EQ(read.info.commandLine, prepMetadata().commandLine);
    EXPECT_EQ(read.info.source, prepMetadata().source);
    EXPECT_EQ(read.info.provenance, "prep parameters");
    ASSERT_EQ(read.volume.levels.size(), volume.levels.size());
    for (size_t l = 0; l < volume.levels.size(); ++l) {
        GridF oiii = volume.levels[l].oiii;
        quantizeToHalf(oiii);
        EXPECT_EQ(read.volume.levels[l].oiii.values(), oiii.values()) << l;
    }
    // Without oiii the file says so, and reads back without it.
    NebulaVolume plain = volume;
    for (VolumeLevel& level : plain.levels) level.oiii = GridF();
    writeNebulaFile(path, plain, "test", "no oiii");
    const NebulaFileReadResult read2 = readNebulaFile(path);
    ASSERT_TRUE(read2.ok()) << read2.error;
    EXPECT_EQ(read2.info.channels, "density,emission");
    EXPECT_FALSE(read2.volume.finest().hasOiii());
    EXPECT_TRUE(read2.info.commandLine.empty());
}

// Makes a genuine version-1 file from a version-2 one: the layout v1 writers produced.
void downgradeToVersion1(hid_t f)
{
    long long v = 1;
    hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_LLONG, &v);
    H5Aclose(a);
    H5Adelete(f, "channels");
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 16);
    hid_t space = H5Screate(H5S_SCALAR);
    a = H5Acreate2(f, "channels", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, "density,emission");
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
    H5Ldelete(f, "level_32/oiii", H5P_DEFAULT);
    H5Ldelete(f, "level_16/oiii", H5P_DEFAULT);
}

TEST(NebulaFile, Version1FilesStillRead)
{
    const std::string path = damagedFile("v1.nebula.h5", downgradeToVersion1);
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.info.formatVersion, 1);
    EXPECT_FALSE(read.info.hasOiii);
    ASSERT_EQ(read.volume.levels.size(), 2u);
    EXPECT_FALSE(read.volume.finest().hasOiii());
    GridF density = smallNebula().finest().density;
    quantizeToHalf(density);
    EXPECT_EQ(read.volume.finest().density.values(), density.values());
    // Version 1 never had oiii: a v1 file claiming it is corrupt.
    expectRejected(damagedFile("v1-oiii.h5",
                               [](hid_t f) {
                                   long long v = 1;
                                   hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
                                   H5Awrite(a, H5T_NATIVE_LLONG, &v);
                                   H5Aclose(a);
                               }),
                   "expected 'density,emission' in format version 1");
}

TEST(NebulaFile, RejectsCorruptOiii)
{
    expectRejected(
        damagedFile("oiii-missing.h5", [](hid_t f) { H5Ldelete(f, "level_16/oiii", H5P_DEFAULT); }),
        "/level_16/oiii: missing dataset");
    expectRejected(damagedFile("oiii-nan.h5",
                               [](hid_t f) {
                                   hid_t d = H5Dopen2(f, "level_32/oiii", H5P_DEFAULT);
                                   std::vector<float> v(32 * 32 * 32, 0.0f);
                                   v[32 * 32 + 3] = -1.0f;
                                   H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                            v.data());
                                   H5Dclose(d);
                               }),
                   "/level_32/oiii: voxel [0][1][0][3] is -1");
    expectRejected(damagedFile("oiii-shape.h5",
                               [](hid_t f) {
                                   H5Ldelete(f, "level_16/oiii", H5P_DEFAULT);
                                   const hsize_t dims[4] = {1, 16, 8, 16};
                                   hid_t s = H5Screate_simple(4, dims, nullptr);
                                   hid_t d = H5Dcreate2(f, "level_16/oiii", H5T_IEEE_F32LE, s,
                                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
                                   H5Dclose(d);
                                   H5Sclose(s);
                               }),
                   "/level_16/oiii: expected shape [1][16][16][16], got [1][16][8][16]");
    // Present but not listed: the file contradicts itself.
    expectRejected(damagedFile("oiii-unlisted.h5",
                               [](hid_t f) {
                                   downgradeToVersion1(f);
                                   long long v = 2;
                                   hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
                                   H5Awrite(a, H5T_NATIVE_LLONG, &v);
                                   H5Aclose(a);
                                   const hsize_t dims[4] = {1, 16, 16, 16};
                                   hid_t s = H5Screate_simple(4, dims, nullptr);
                                   hid_t d = H5Dcreate2(f, "level_16/oiii", H5T_IEEE_F32LE, s,
                                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
                                   H5Dclose(d);
                                   H5Sclose(s);
                               }),
                   "/level_16/oiii: present, but /channels is 'density,emission'");
}

TEST(NebulaFile, WriterStoresTimeStepsAndLeavesNothingWhenUnfinished)
{
    NebulaVolume a = smallNebula(), b = a;
    for (VolumeLevel& level : b.levels)
        for (float& v : level.density.values()) v *= 0.5f;
    const std::string path = out("steps.nebula.h5");
    std::remove(path.c_str());
    {
        NebulaFileWriter writer(path, prepMetadata(), 2);
        writer.writeTimeStep(1, b);
        writer.writeTimeStep(0, a);
        writer.commit();
    }
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.info.timeSteps, 2);
    GridF density = a.finest().density;
    quantizeToHalf(density);
    EXPECT_EQ(read.volume.finest().density.values(), density.values());  // step 0 is a, not b

    const std::string unfinished = out("unfinished.nebula.h5");
    std::remove(unfinished.c_str());
    {
        NebulaFileWriter writer(unfinished, prepMetadata(), 2);
        writer.writeTimeStep(0, a);
        EXPECT_THROW(writer.commit(), std::runtime_error);  // step 1 never written
        NebulaVolume other = a;
        other.levels.pop_back();
        EXPECT_THROW(writer.writeTimeStep(1, other), std::runtime_error);  // other levels
    }
    EXPECT_FALSE(fs::exists(unfinished));
    EXPECT_FALSE(fs::exists(unfinished + ".partial-" + std::to_string(::getpid())));
}

}  // namespace
}  // namespace nebula
