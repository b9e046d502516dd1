// Nebula files with many time steps: every step round-trips, the optional /time_myr dataset is
// written, read and validated, and files without it still read.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "data/HiiRegionGenerator.h"
#include "data/NebulaFile.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;

std::string out(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
}

NebulaFileMetadata metadata(const std::vector<double>& times)
{
    NebulaFileMetadata m;
    m.creator = "test";
    m.description = "time steps";
    m.timesMyr = times;
    return m;
}

void expectSameAsWritten(const NebulaVolume& written, const NebulaVolume& read)
{
    ASSERT_EQ(read.levels.size(), written.levels.size());
    for (size_t l = 0; l < written.levels.size(); ++l) {
        VolumeLevel expected = written.levels[l];
        quantizeToHalf(expected.density);
        quantizeToHalf(expected.emission);
        quantizeToHalf(expected.oiii);
        // Exactly the half-rounded values: each step is its own hyperslab, nothing mixes.
        EXPECT_EQ(read.levels[l].density.values(), expected.density.values()) << "level " << l;
        EXPECT_EQ(read.levels[l].emission.values(), expected.emission.values()) << "level " << l;
        EXPECT_EQ(read.levels[l].oiii.values(), expected.oiii.values()) << "level " << l;
    }
}

TEST(NebulaFileTimeSteps, ManyStepsOfTheHiiRegionRoundTrip)
{
    HiiRegionParams p;
    p.resolution = 32;
    const HiiRegionGenerator gen(p);
    const std::vector<double> times = hiiTimeStepsMyr(12, 0.0, 0.5);
    const std::string path = out("hii-steps.nebula.h5");
    std::remove(path.c_str());
    std::vector<NebulaVolume> steps;
    {
        NebulaFileWriter writer(path, metadata(times), int(times.size()));
        for (size_t i = 0; i < times.size(); ++i) {
            steps.push_back(gen.generate(times[i]));
            writer.writeTimeStep(int(i), steps.back());
        }
        writer.commit();
    }
    const NebulaFileReadResult info = readNebulaFileInfo(path);
    ASSERT_TRUE(info.ok()) << info.error;
    EXPECT_EQ(info.info.timeSteps, 12);
    EXPECT_EQ(info.info.timesMyr, times);  // float64 in the file: exact
    for (int i = 0; i < 12; ++i) {
        const NebulaFileReadResult read = readNebulaFileTimeStep(path, i);
        ASSERT_TRUE(read.ok()) << read.error;
        expectSameAsWritten(steps[size_t(i)], read.volume);
    }
    // readNebulaFile is step 0; a step past the end is an error naming the file and the count.
    expectSameAsWritten(steps[0], readNebulaFile(path).volume);
    const NebulaFileReadResult past = readNebulaFileTimeStep(path, 12);
    EXPECT_FALSE(past.ok());
    EXPECT_NE(past.error.find(path), std::string::npos) << past.error;
    EXPECT_NE(past.error.find("time step 12"), std::string::npos) << past.error;
    EXPECT_NE(past.error.find("0..11"), std::string::npos) << past.error;
}

TEST(NebulaFileTimeSteps, FilesWithoutTimesStillRead)
{
    HiiRegionParams p;
    p.resolution = 16;
    const NebulaVolume v = HiiRegionGenerator(p).generate(0.1);
    const std::string path = out("no-times.nebula.h5");
    {
        NebulaFileWriter writer(path, metadata({}), 2);
        writer.writeTimeStep(0, v);
        writer.writeTimeStep(1, v);
        writer.commit();
    }
    const NebulaFileReadResult read = readNebulaFileTimeStep(path, 1);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_TRUE(read.info.timesMyr.empty());
    expectSameAsWritten(v, read.volume);
}

TEST(NebulaFileTimeSteps, WriterRejectsTimesThatAreNotOnePerStepAndIncreasing)
{
    const std::string path = out("bad-times.nebula.h5");
    EXPECT_THROW(NebulaFileWriter(path, metadata({0.0, 0.1}), 3), std::runtime_error);
    EXPECT_THROW(NebulaFileWriter(path, metadata({0.0, 0.2, 0.1}), 3), std::runtime_error);
    EXPECT_THROW(NebulaFileWriter(path, metadata({0.0, 0.0, 0.1}), 3), std::runtime_error);
    EXPECT_FALSE(fs::exists(path));
}

TEST(NebulaFileTimeSteps, ReaderRejectsADamagedTimeDataset)
{
    HiiRegionParams p;
    p.resolution = 16;
    const NebulaVolume v = HiiRegionGenerator(p).generate(0.1);
    auto damaged = [&](const std::string& name, const std::vector<double>& times) {
        const std::string path = out(name);
        {
            NebulaFileWriter writer(path, metadata({0.0, 1.0}), 2);
            writer.writeTimeStep(0, v);
            writer.writeTimeStep(1, v);
            writer.commit();
        }
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        H5Ldelete(file, "time_myr", H5P_DEFAULT);
        const hsize_t dims[1] = {hsize_t(times.size())};
        const hid_t space = H5Screate_simple(1, dims, nullptr);
        const hid_t set = H5Dcreate2(file, "time_myr", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, times.data());
        H5Dclose(set);
        H5Sclose(space);
        H5Fclose(file);
        return readNebulaFileInfo(path);
    };
    const NebulaFileReadResult shape = damaged("times-shape.nebula.h5", {0.0, 1.0, 2.0});
    EXPECT_FALSE(shape.ok());
    EXPECT_NE(shape.error.find("/time_myr: expected floats of shape [2]"), std::string::npos)
        << shape.error;
    const NebulaFileReadResult order = damaged("times-order.nebula.h5", {1.0, 0.5});
    EXPECT_FALSE(order.ok());
    EXPECT_NE(order.error.find("strictly increasing"), std::string::npos) << order.error;
}

}  // namespace
}  // namespace nebula
