// Nebula files' optional stored star light (/illumination and /level_<n>/star_column_<s>,
// src/data/NebulaFile.h): the round trip (float64 star positions, float32 columns kept to the
// bit, names, method, source; per level, per step, and in the info-only read), that a stored
// column gives the field a fresh sweep gives to the bit (physics/star_transmittance.h), what the
// writer refuses (leaving nothing at the path), and the hostile files the reader rejects with a
// message naming the file and the dataset or attribute.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "NebulaFileDamage.h"
#include "data/NebulaFile.h"
#include "data/NebulaGenerator.h"
#include "physics/illumination.h"
#include "physics/star_transmittance.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;
using test::expectRejected;

std::string outPath(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/starlight-" + name;
}

std::string partialOf(const std::string& path)
{
    return path + ".partial-" + std::to_string(::getpid());
}

const NebulaVolume& plainNebula()
{
    // Generated once: the generator is the slow part.
    static const NebulaVolume volume = [] {
        GeneratorParams params;
        params.resolution = 32;
        return generateNebula(params);
    }();
    return volume;
}

DensityGridView viewOf(const GridF& grid)
{
    return {grid.nx(), grid.ny(), grid.nz(), grid.values().data()};
}

// One inside the cube, one outside it (allowed: its light enters unattenuated).
const std::vector<glm::dvec3>& starPositions()
{
    static const std::vector<glm::dvec3> positions{{0.3, 0.6, 0.5}, {1.4, -0.2, 0.5}};
    return positions;
}

GridF sweptColumn(const GridF& density, const glm::dvec3& star)
{
    GridF column(density.nx(), density.ny(), density.nz());
    column.values() = opticalColumnSweep(viewOf(density), star);
    return column;
}

// plainNebula with the two stars' columns on every level, swept through that level's density.
const NebulaVolume& litNebula()
{
    static const NebulaVolume volume = [] {
        NebulaVolume v = plainNebula();
        for (VolumeLevel& level : v.levels)
            for (const glm::dvec3& star : starPositions())
                level.starColumns.push_back(
                    {star, opticalDepthSweepMethod(), sweptColumn(level.density, star)});
        return v;
    }();
    return volume;
}

NebulaFileMetadata litMetadata()
{
    NebulaFileMetadata m;
    m.creator = "test";
    m.description = "stored star light";
    m.starNames = {"A", "B"};
    m.starLightSource = "test";
    return m;
}

bool bitwiseEqual(const std::vector<float>& a, const std::vector<float>& b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expectSameColumns(const VolumeLevel& read, const VolumeLevel& written, const std::string& what)
{
    ASSERT_EQ(read.starColumns.size(), written.starColumns.size()) << what;
    for (size_t s = 0; s < written.starColumns.size(); ++s) {
        const StoredStarColumn& r = read.starColumns[s];
        const StoredStarColumn& w = written.starColumns[s];
        EXPECT_EQ(r.positionTex.x, w.positionTex.x) << what << " star " << s;
        EXPECT_EQ(r.positionTex.y, w.positionTex.y) << what << " star " << s;
        EXPECT_EQ(r.positionTex.z, w.positionTex.z) << what << " star " << s;
        EXPECT_EQ(r.method, w.method) << what << " star " << s;
        EXPECT_EQ(r.column.nx(), w.column.nx()) << what << " star " << s;
        EXPECT_EQ(r.column.ny(), w.column.ny()) << what << " star " << s;
        EXPECT_EQ(r.column.nz(), w.column.nz()) << what << " star " << s;
        EXPECT_TRUE(bitwiseEqual(r.column.values(), w.column.values())) << what << " star " << s;
    }
}

// --- Round trip -------------------------------------------------------------------------------

TEST(NebulaFileStarLight, ColumnsAreWorthStoringAsFloat32)
{
    // The columns are not binary16 values already: a writer rounding them would fail the round
    // trip below. And they are not trivial (some light is absorbed).
    const GridF& column = litNebula().finest().starColumns[0].column;
    GridF rounded = column;
    quantizeToHalf(rounded);
    EXPECT_FALSE(bitwiseEqual(rounded.values(), column.values()));
    float largest = 0.0f;
    for (float v : column.values()) largest = std::max(largest, v);
    EXPECT_GT(largest, 0.01f);
}

TEST(NebulaFileStarLight, RoundTripKeepsStarsAndColumnsToTheBit)
{
    const NebulaVolume& volume = litNebula();
    const std::string path = outPath("roundtrip.nebula.h5");
    writeNebulaFile(path, volume, litMetadata());
    EXPECT_FALSE(fs::exists(partialOf(path)));

    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.info.storedStars.size(), 2u);
    for (size_t s = 0; s < 2; ++s) {
        // float64 in the file: 0.3 and 0.6 come back exactly, not as the nearest float32.
        EXPECT_EQ(read.info.storedStars[s].positionTex.x, starPositions()[s].x) << s;
        EXPECT_EQ(read.info.storedStars[s].positionTex.y, starPositions()[s].y) << s;
        EXPECT_EQ(read.info.storedStars[s].positionTex.z, starPositions()[s].z) << s;
    }
    EXPECT_EQ(read.info.storedStars[0].name, "A");
    EXPECT_EQ(read.info.storedStars[1].name, "B");
    EXPECT_EQ(read.info.starLightMethod, opticalDepthSweepMethod());
    EXPECT_EQ(read.info.starLightSource, "test");
    EXPECT_EQ(read.info.resolutions, (std::vector<int>{32, 16}));
    ASSERT_EQ(read.volume.levels.size(), volume.levels.size());
    for (size_t l = 0; l < volume.levels.size(); ++l)
        expectSameColumns(read.volume.levels[l], volume.levels[l], "level " + std::to_string(l));

    // One level alone brings that level's columns.
    const NebulaFileReadResult level16 = readNebulaFileLevel(path, 0, 16);
    ASSERT_TRUE(level16.ok()) << level16.error;
    ASSERT_EQ(level16.volume.levels.size(), 1u);
    EXPECT_EQ(level16.volume.levels[0].resolution(), 16);
    expectSameColumns(level16.volume.levels[0], volume.levels[1], "readNebulaFileLevel 16");

    // The info read lists the stars but reads no voxels.
    const NebulaFileReadResult info = readNebulaFileInfo(path);
    ASSERT_TRUE(info.ok()) << info.error;
    EXPECT_TRUE(info.volume.levels.empty());
    ASSERT_EQ(info.info.storedStars.size(), 2u);
    EXPECT_EQ(info.info.storedStars[1].positionTex, starPositions()[1]);
    EXPECT_EQ(info.info.storedStars[1].name, "B");
    EXPECT_EQ(info.info.starLightMethod, opticalDepthSweepMethod());
}

TEST(NebulaFileStarLight, WithoutNamesOrSourceTheyReadEmpty)
{
    NebulaFileMetadata m = litMetadata();
    m.starNames.clear();
    m.starLightSource.clear();
    const std::string path = outPath("unnamed.nebula.h5");
    writeNebulaFile(path, litNebula(), m);
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.info.storedStars.size(), 2u);
    EXPECT_EQ(read.info.storedStars[0].name, "");
    EXPECT_EQ(read.info.storedStars[1].name, "");
    EXPECT_EQ(read.info.starLightSource, "");
    EXPECT_EQ(read.info.starLightMethod, opticalDepthSweepMethod());
}

TEST(NebulaFileStarLight, FileWithoutColumnsIsTheFormatAsBefore)
{
    const std::string path = outPath("plain.nebula.h5");
    writeNebulaFile(path, plainNebula(), "test", "no star light");
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_TRUE(read.info.storedStars.empty());
    EXPECT_TRUE(read.info.starLightMethod.empty());
    EXPECT_TRUE(read.info.starLightSource.empty());
    ASSERT_EQ(read.volume.levels.size(), 2u);
    for (const VolumeLevel& level : read.volume.levels) EXPECT_TRUE(level.starColumns.empty());
    // Nothing of the new layout is written.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    EXPECT_LE(H5Lexists(file, "illumination", H5P_DEFAULT), 0);
    EXPECT_LE(H5Lexists(file, "level_32/star_column_0", H5P_DEFAULT), 0);
    H5Fclose(file);
}

TEST(NebulaFileStarLight, TimeStepsStoreTheirOwnColumns)
{
    // Step 1: the same stars, other columns (the density changed).
    NebulaVolume step1 = litNebula();
    for (VolumeLevel& level : step1.levels)
        for (StoredStarColumn& star : level.starColumns)
            for (float& v : star.column.values()) v *= 0.5f;
    const std::string path = outPath("steps.nebula.h5");
    {
        NebulaFileWriter writer(path, litMetadata(), 2);
        writer.writeTimeStep(0, litNebula());
        writer.writeTimeStep(1, step1);
        writer.commit();
    }
    const NebulaFileReadResult read0 = readNebulaFileTimeStep(path, 0);
    const NebulaFileReadResult read1 = readNebulaFileTimeStep(path, 1);
    ASSERT_TRUE(read0.ok()) << read0.error;
    ASSERT_TRUE(read1.ok()) << read1.error;
    ASSERT_EQ(read1.volume.levels.size(), 2u);
    for (size_t l = 0; l < 2; ++l) {
        expectSameColumns(read0.volume.levels[l], litNebula().levels[l],
                          "step 0 level " + std::to_string(l));
        expectSameColumns(read1.volume.levels[l], step1.levels[l],
                          "step 1 level " + std::to_string(l));
    }
    const NebulaFileReadResult level = readNebulaFileLevel(path, 1, 32);
    ASSERT_TRUE(level.ok()) << level.error;
    expectSameColumns(level.volume.levels.at(0), step1.levels[0], "readNebulaFileLevel step 1");
}

TEST(NebulaFileStarLight, SixteenStarsAreStored)
{
    NebulaVolume volume = plainNebula();
    for (VolumeLevel& level : volume.levels)
        for (int s = 0; s < kNebulaFileMaxStoredStars; ++s) {
            const int n = level.resolution();
            level.starColumns.push_back(
                {glm::dvec3(0.1 * s, 0.5, -999.0), "m", GridF(n, n, n, float(s))});
        }
    const std::string path = outPath("sixteen.nebula.h5");
    writeNebulaFile(path, volume, "test", "the most stars");
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.info.storedStars.size(), size_t(kNebulaFileMaxStoredStars));
    EXPECT_EQ(read.info.storedStars[15].positionTex, glm::dvec3(0.1 * 15, 0.5, -999.0));
    ASSERT_EQ(read.volume.levels.size(), 2u);
    expectSameColumns(read.volume.levels[1], volume.levels[1], "level 16");
}

// --- Physics: a stored column is the swept field ----------------------------------------------

TEST(NebulaFileStarLight, ColumnGivesTheSweptTransmittanceToTheBit)
{
    const GridF& density = plainNebula().finest().density;
    const glm::dvec3 relativeExtinction(1.3, 1.0, 0.75);
    const std::string path = outPath("physics.nebula.h5");
    writeNebulaFile(path, litNebula(), litMetadata());
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    for (size_t s = 0; s < starPositions().size(); ++s) {
        const glm::dvec3 star = starPositions()[s];
        const StarTransmittanceField swept =
            computeStarTransmittance(viewOf(density), star, 3.0, 0.6, relativeExtinction);
        const StarTransmittanceField fromColumn = starTransmittanceFromColumn(
            opticalColumnSweep(viewOf(density), star), 32, 32, 32, 3.0, 0.6, relativeExtinction);
        EXPECT_EQ(fromColumn.nx, 32);
        EXPECT_EQ(fromColumn.ny, 32);
        EXPECT_EQ(fromColumn.nz, 32);
        EXPECT_EQ(fromColumn.relativeExtinction, relativeExtinction);
        ASSERT_EQ(swept.opticalDepthV.size(), size_t(32 * 32 * 32));
        EXPECT_TRUE(bitwiseEqual(fromColumn.opticalDepthV, swept.opticalDepthV)) << "star " << s;
        // The field is not trivial: the dust absorbs.
        float largest = 0.0f;
        for (float tau : swept.opticalDepthV) largest = std::max(largest, tau);
        EXPECT_GT(largest, 0.1f) << "star " << s;

        // The same from the column as the file returns it.
        const StoredStarColumn& stored = read.volume.finest().starColumns.at(s);
        const StarTransmittanceField fromFile = starTransmittanceFromColumn(
            stored.column.values(), stored.column.nx(), stored.column.ny(), stored.column.nz(), 3.0,
            0.6, relativeExtinction);
        EXPECT_TRUE(bitwiseEqual(fromFile.opticalDepthV, swept.opticalDepthV)) << "star " << s;
    }
}

// --- Writer refusals --------------------------------------------------------------------------

// Writing `volume` must throw std::runtime_error naming the path and `fragment`, and leave
// neither the file nor its temporary.
void expectWriteRefused(const std::string& name, const NebulaVolume& volume,
                        const NebulaFileMetadata& metadata, const std::string& fragment)
{
    const std::string path = outPath(name);
    std::remove(path.c_str());
    try {
        writeNebulaFile(path, volume, metadata);
        ADD_FAILURE() << name << ": written, expected a refusal";
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path), std::string::npos) << message;
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
    }
    EXPECT_FALSE(fs::exists(path)) << name;
    EXPECT_FALSE(fs::exists(partialOf(path))) << name;
}

NebulaFileMetadata plainMetadata()
{
    NebulaFileMetadata m;
    m.creator = "test";
    m.description = "no star light";
    return m;
}

NebulaFileMetadata unnamedMetadata()
{
    NebulaFileMetadata m = litMetadata();
    m.starNames.clear();
    return m;
}

const char* const kNotOnEveryLevel =
    "star columns must be of the same stars and method on every level";

TEST(NebulaFileStarLight, WriterRefusesColumnsNotOnEveryLevel)
{
    NebulaVolume finestOnly = litNebula();
    finestOnly.levels[1].starColumns.clear();
    expectWriteRefused("finest-only.h5", finestOnly, litMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
    NebulaVolume coarseOnly = litNebula();
    coarseOnly.levels[0].starColumns.clear();
    expectWriteRefused("coarse-only.h5", coarseOnly, unnamedMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
    NebulaVolume oneFewer = litNebula();
    oneFewer.levels[1].starColumns.pop_back();
    expectWriteRefused("one-fewer.h5", oneFewer, litMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
}

TEST(NebulaFileStarLight, WriterRefusesOtherStarsOrMethodOnALevel)
{
    NebulaVolume moved = litNebula();
    moved.levels[1].starColumns[1].positionTex.z = 0.6;
    expectWriteRefused("moved.h5", moved, litMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
    NebulaVolume swapped = litNebula();
    std::swap(swapped.levels[1].starColumns[0], swapped.levels[1].starColumns[1]);
    expectWriteRefused("swapped.h5", swapped, litMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
    NebulaVolume otherMethod = litNebula();
    otherMethod.levels[1].starColumns[0].method = "brute force";
    expectWriteRefused("other-method.h5", otherMethod, litMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
    NebulaVolume mixedMethods = litNebula();  // the stars of one level by different methods
    for (VolumeLevel& level : mixedMethods.levels) level.starColumns[1].method = "brute force";
    expectWriteRefused("mixed-methods.h5", mixedMethods, litMetadata(),
                       "level 32: " + std::string(kNotOnEveryLevel));
}

TEST(NebulaFileStarLight, WriterRefusesColumnOfTheWrongShape)
{
    NebulaVolume coarse = litNebula();
    coarse.levels[1].starColumns[0].column = GridF(16, 16, 8);
    expectWriteRefused("shape-16.h5", coarse, litMetadata(),
                       "level 16: " + std::string(kNotOnEveryLevel));
    NebulaVolume finest = litNebula();
    finest.levels[0].starColumns[1].column = GridF(32, 16, 32);
    expectWriteRefused("shape-32.h5", finest, litMetadata(),
                       "level 32: " + std::string(kNotOnEveryLevel));
    NebulaVolume empty = litNebula();
    empty.levels[0].starColumns[0].column = GridF();
    expectWriteRefused("shape-empty.h5", empty, litMetadata(),
                       "level 32: " + std::string(kNotOnEveryLevel));
}

TEST(NebulaFileStarLight, WriterRefusesEmptyMethod)
{
    // The same (empty) method everywhere: only its emptiness is wrong.
    NebulaVolume volume = litNebula();
    for (VolumeLevel& level : volume.levels)
        for (StoredStarColumn& star : level.starColumns) star.method.clear();
    expectWriteRefused("empty-method.h5", volume, litMetadata(),
                       "level 32: " + std::string(kNotOnEveryLevel));
}

TEST(NebulaFileStarLight, WriterRefusesTooManyStars)
{
    NebulaVolume volume = plainNebula();
    for (VolumeLevel& level : volume.levels)
        for (int s = 0; s <= kNebulaFileMaxStoredStars; ++s) {
            const int n = level.resolution();
            level.starColumns.push_back({glm::dvec3(0.05 * s, 0.5, 0.5), "m", GridF(n, n, n)});
        }
    expectWriteRefused("too-many.h5", volume, unnamedMetadata(),
                       "star columns of 17 stars; at most 16 are stored");
}

TEST(NebulaFileStarLight, WriterRefusesNamesNotOnePerStar)
{
    NebulaFileMetadata one = litMetadata();
    one.starNames = {"A"};
    expectWriteRefused("names-1.h5", litNebula(), one, "star names: 1 for 2 stored star(s)");
    NebulaFileMetadata three = litMetadata();
    three.starNames = {"A", "B", "C"};
    expectWriteRefused("names-3.h5", litNebula(), three, "star names: 3 for 2 stored star(s)");
    expectWriteRefused("names-no-stars.h5", plainNebula(), litMetadata(),
                       "star names: 2 for 0 stored star(s)");
}

// What the reader refuses is never written: a star too far or not finite, a name with a line
// break (names are stored one per line), a column voxel that is negative or NaN.
TEST(NebulaFileStarLight, WriterRefusesWhatTheReaderWouldReject)
{
    NebulaVolume far = litNebula();
    for (VolumeLevel& level : far.levels) level.starColumns[0].positionTex.x = 1e9;
    expectWriteRefused("far.h5", far, litMetadata(),
                       "expected finite and within +-1000 cube edges");
    NebulaVolume nan = litNebula();
    for (VolumeLevel& level : nan.levels) level.starColumns[1].positionTex.y = std::nan("");
    expectWriteRefused("nan-position.h5", nan, litMetadata(),
                       "expected finite and within +-1000 cube edges");
    NebulaFileMetadata broken = litMetadata();
    broken.starNames[1] = "B\nC";
    expectWriteRefused("name-break.h5", litNebula(), broken, "without line breaks");
    for (const float bad : {-0.5f, float(std::nan(""))}) {
        NebulaVolume volume = litNebula();
        volume.levels[1].starColumns[0].column.values()[17] = bad;
        expectWriteRefused("bad-column.h5", volume, litMetadata(),
                           "level 16: a star column holds " + std::to_string(bad));
    }
}

TEST(NebulaFileStarLight, WriterRefusesASecondStepWithOtherStars)
{
    NebulaVolume moved = litNebula();
    for (VolumeLevel& level : moved.levels) level.starColumns[1].positionTex = {1.4, -0.2, 0.25};
    NebulaVolume otherMethod = litNebula();
    for (VolumeLevel& level : otherMethod.levels)
        for (StoredStarColumn& star : level.starColumns) star.method = "brute force";
    NebulaVolume fewer = litNebula();
    for (VolumeLevel& level : fewer.levels) level.starColumns.pop_back();
    const std::string path = outPath("steps-other-stars.h5");
    std::remove(path.c_str());
    {
        NebulaFileWriter writer(path, unnamedMetadata(), 2);
        writer.writeTimeStep(0, litNebula());
        const std::vector<const NebulaVolume*> others{&moved, &otherMethod, &fewer, &plainNebula()};
        for (const NebulaVolume* other : others) {
            try {
                writer.writeTimeStep(1, *other);
                ADD_FAILURE() << "step 1 with other stars written";
            } catch (const std::runtime_error& e) {
                const std::string message = e.what();
                EXPECT_NE(message.find(path), std::string::npos) << message;
                EXPECT_NE(message.find("time step 1 stores other stars' light than the first"),
                          std::string::npos)
                    << message;
            }
        }
        EXPECT_THROW(writer.commit(), std::runtime_error);  // step 1 never written
    }
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(partialOf(path)));

    // Likewise when the first step stores none and the second some.
    {
        NebulaFileWriter writer(path, unnamedMetadata(), 2);
        writer.writeTimeStep(0, plainNebula());
        EXPECT_THROW(writer.writeTimeStep(1, litNebula()), std::runtime_error);
    }
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(partialOf(path)));
}

// --- Hostile files ----------------------------------------------------------------------------

// Writes `volume` to a file, then damages it with `damage(file id)` through the HDF5 API.
template <class Damage>
std::string damaged(const std::string& name, const NebulaVolume& volume,
                    const NebulaFileMetadata& metadata, Damage damage)
{
    const std::string path = outPath(name);
    writeNebulaFile(path, volume, metadata);
    return test::damageInPlace(path, damage);
}

template <class Damage>
std::string damagedLit(const std::string& name, Damage damage)
{
    return damaged(name, litNebula(), litMetadata(), damage);
}

// (Re)creates dataset `name` of `type` and shape `dims`, deleting what was there.
void replaceDataset(hid_t file, const char* name, hid_t type, const std::vector<hsize_t>& dims)
{
    if (H5Lexists(file, name, H5P_DEFAULT) > 0) H5Ldelete(file, name, H5P_DEFAULT);
    hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    hid_t dataset = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(dataset, 0) << name;
    H5Dclose(dataset);
    H5Sclose(space);
}

// Writes one voxel [0][z][y][x] of a 4D float dataset (a hyperslab of one element).
void writeVoxel(hid_t file, const char* name, hsize_t z, hsize_t y, hsize_t x, float value)
{
    hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
    hid_t space = H5Dget_space(dataset);
    const hsize_t start[4] = {0, z, y, x};
    const hsize_t count[4] = {1, 1, 1, 1};
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    hid_t memory = H5Screate_simple(4, count, nullptr);
    EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_FLOAT, memory, space, H5P_DEFAULT, &value), 0) << name;
    H5Sclose(memory);
    H5Sclose(space);
    H5Dclose(dataset);
}

void writePositions(hid_t file, const std::vector<double>& xyz)
{
    hid_t dataset = H5Dopen2(file, "illumination/star_position", H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz.data()), 0);
    H5Dclose(dataset);
}

void replaceStringAttribute(hid_t file, const char* object, const char* name,
                            const std::string& value)
{
    hid_t group = H5Oopen(file, object, H5P_DEFAULT);
    if (H5Aexists(group, name) > 0) H5Adelete(group, name);
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t attribute = H5Acreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attribute, type, value.c_str()), 0) << name;
    H5Aclose(attribute);
    H5Sclose(space);
    H5Tclose(type);
    H5Oclose(group);
}

TEST(NebulaFileStarLight, RejectsMissingOrExtraColumns)
{
    const std::string missing = damagedLit(
        "missing.h5", [](hid_t f) { H5Ldelete(f, "level_16/star_column_1", H5P_DEFAULT); });
    expectRejected(missing,
                   "/level_16/star_column_1: missing dataset (/illumination lists 2 star(s))");
    // The structure is checked by the info read too.
    EXPECT_FALSE(readNebulaFileInfo(missing).ok());
    // And by a read of another level.
    EXPECT_FALSE(readNebulaFileLevel(missing, 0, 32).ok());

    expectRejected(
        damagedLit("extra.h5",
                   [](hid_t f) {
                       replaceDataset(f, "level_32/star_column_2", H5T_IEEE_F32LE, {1, 32, 32, 32});
                   }),
        "/level_32/star_column_2: present, but /illumination lists 2 star(s)");
    expectRejected(
        damaged("unlisted.h5", plainNebula(), plainMetadata(),
                [](hid_t f) {
                    replaceDataset(f, "level_16/star_column_0", H5T_IEEE_F32LE, {1, 16, 16, 16});
                }),
        "/level_16/star_column_0: present, but the file has no /illumination");
    // Any stray index, not only the one after the last star.
    expectRejected(
        damagedLit("stray.h5",
                   [](hid_t f) {
                       replaceDataset(f, "level_16/star_column_7", H5T_IEEE_F32LE, {1, 16, 16, 16});
                   }),
        "/level_16/star_column_7: present, but /illumination lists 2 star(s)");
    // Stored star light came with version 2: a version-1 file holding it says two things.
    expectRejected(damagedLit("version-1.h5",
                              [](hid_t f) {
                                  test::setFormatVersion(f, 1);
                                  replaceStringAttribute(f, "/", "channels", "density,emission");
                                  for (const char* level : {"level_32/oiii", "level_16/oiii"})
                                      if (H5Lexists(f, level, H5P_DEFAULT) > 0)
                                          H5Ldelete(f, level, H5P_DEFAULT);
                              }),
                   "/illumination: present, but format_version is 1");
    // Columns without the group that lists them.
    expectRejected(
        damagedLit("no-group.h5", [](hid_t f) { H5Ldelete(f, "illumination", H5P_DEFAULT); }),
        "/level_32/star_column_0: present, but the file has no /illumination");
}

TEST(NebulaFileStarLight, RejectsBadStarPositions)
{
    expectRejected(
        damagedLit("position-shape.h5",
                   [](hid_t f) {
                       replaceDataset(f, "illumination/star_position", H5T_IEEE_F64LE, {2, 2});
                   }),
        "/illumination/star_position: expected floats of shape [S][3]");
    expectRejected(
        damagedLit(
            "position-1d.h5",
            [](hid_t f) { replaceDataset(f, "illumination/star_position", H5T_IEEE_F64LE, {6}); }),
        "/illumination/star_position: expected floats of shape [S][3]");
    expectRejected(
        damagedLit("position-int.h5",
                   [](hid_t f) {
                       replaceDataset(f, "illumination/star_position", H5T_STD_I32LE, {2, 3});
                   }),
        "/illumination/star_position: expected floats of shape [S][3]");
    expectRejected(
        damagedLit("position-missing.h5",
                   [](hid_t f) { H5Ldelete(f, "illumination/star_position", H5P_DEFAULT); }),
        "/illumination/star_position: missing dataset");
    expectRejected(
        damagedLit("position-nan.h5",
                   [](hid_t f) {
                       writePositions(f, {0.3, 0.6, 0.5, 1.4, -0.2, std::nan("")});
                   }),
        "/illumination/star_position: value [1][2] is nan; expected a finite coordinate");
    expectRejected(
        damagedLit("position-far.h5",
                   [](hid_t f) {
                       writePositions(f, {0.3, 1e9, 0.5, 1.4, -0.2, 0.5});
                   }),
        "/illumination/star_position: value [0][1] is 1000000000.000000; expected a finite "
        "coordinate within +-1000 cube edges");
    // 1000 cube edges is the limit, still a star.
    const std::string atLimit = damagedLit("position-limit.h5", [](hid_t f) {
        writePositions(f, {0.3, 0.6, 0.5, -1000.0, -0.2, 1000.0});
    });
    const NebulaFileReadResult read = readNebulaFile(atLimit);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.info.storedStars.at(1).positionTex, glm::dvec3(-1000.0, -0.2, 1000.0));
    EXPECT_EQ(read.volume.finest().starColumns.at(1).positionTex,
              glm::dvec3(-1000.0, -0.2, 1000.0));
}

TEST(NebulaFileStarLight, RejectsBadIlluminationAttributes)
{
    expectRejected(
        damagedLit("method-missing.h5",
                   [](hid_t f) { H5Adelete_by_name(f, "illumination", "method", H5P_DEFAULT); }),
        "/illumination: missing attribute 'method'");
    expectRejected(
        damagedLit("method-empty.h5",
                   [](hid_t f) { replaceStringAttribute(f, "illumination", "method", ""); }),
        "/illumination: attribute 'method' is empty");
    expectRejected(
        damagedLit(
            "names-3.h5",
            [](hid_t f) { replaceStringAttribute(f, "illumination", "star_names", "A\nB\nC"); }),
        "/illumination: attribute 'star_names' has 3 line(s), expected one per star (2)");
    expectRejected(
        damagedLit("names-1.h5",
                   [](hid_t f) { replaceStringAttribute(f, "illumination", "star_names", "A"); }),
        "/illumination: attribute 'star_names' has 1 line(s), expected one per star (2)");
    expectRejected(damagedLit("not-a-group.h5",
                              [](hid_t f) {
                                  H5Ldelete(f, "illumination", H5P_DEFAULT);
                                  replaceDataset(f, "illumination", H5T_IEEE_F64LE, {2, 3});
                              }),
                   "/illumination: not a group");
}

TEST(NebulaFileStarLight, RejectsBadColumnVoxelsAndShapes)
{
    expectRejected(
        damagedLit(
            "column-nan.h5",
            [](hid_t f) { writeVoxel(f, "level_32/star_column_0", 3, 2, 1, std::nanf("")); }),
        "/level_32/star_column_0: voxel [0][3][2][1] is nan; expected a finite value >= 0");
    expectRejected(
        damagedLit("column-negative.h5",
                   [](hid_t f) { writeVoxel(f, "level_16/star_column_1", 15, 0, 7, -0.5f); }),
        "/level_16/star_column_1: voxel [0][15][0][7] is -0.500000; expected a finite value >= 0");
    expectRejected(damagedLit("column-inf.h5",
                              [](hid_t f) {
                                  writeVoxel(f, "level_16/star_column_0", 0, 0, 0,
                                             std::numeric_limits<float>::infinity());
                              }),
                   "/level_16/star_column_0: voxel [0][0][0][0] is inf");
    expectRejected(
        damagedLit("column-shape.h5",
                   [](hid_t f) {
                       replaceDataset(f, "level_16/star_column_0", H5T_IEEE_F32LE, {1, 16, 16, 8});
                   }),
        "/level_16/star_column_0: expected shape [1][16][16][16], got [1][16][16][8]");
    expectRejected(
        damagedLit("column-3d.h5",
                   [](hid_t f) {
                       replaceDataset(f, "level_32/star_column_1", H5T_IEEE_F32LE, {32, 32, 32});
                   }),
        "/level_32/star_column_1: expected 4 dimensions [time][z][y][x]");
    expectRejected(
        damagedLit("column-int.h5",
                   [](hid_t f) {
                       replaceDataset(f, "level_32/star_column_1", H5T_STD_I32LE, {1, 32, 32, 32});
                   }),
        "/level_32/star_column_1: expected a floating-point dataset");
    // A column of another (float) type is read through HDF5's conversion: binary64 is fine.
    const std::string f64 = damagedLit("column-f64.h5", [](hid_t f) {
        replaceDataset(f, "level_16/star_column_0", H5T_IEEE_F64LE, {1, 16, 16, 16});
        // One voxel written, so the dataset has storage: one never written at all is refused
        // as an incomplete file.
        writeVoxel(f, "level_16/star_column_0", 0, 0, 0, 0.0f);
    });
    const NebulaFileReadResult read = readNebulaFile(f64);
    ASSERT_TRUE(read.ok()) << read.error;
    for (float v : read.volume.levels.at(1).starColumns.at(0).column.values()) ASSERT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace nebula
