// Reading simulation volumes for `nebula prep`: raw bricks of every type and byte order, HDF5
// datasets of any numeric type, and the ways such input goes wrong. Real files, written here.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "data/Hdf5VolumeReader.h"
#include "data/RawVolumeReader.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;

std::string out(const std::string& name)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
}

// Expects `f` to throw VolumeImportError whose message contains every fragment.
void expectImportError(const std::function<void()>& f, const std::vector<std::string>& fragments)
{
    try {
        f();
        ADD_FAILURE() << "no VolumeImportError; expected one with '" << fragments.front() << "'";
    } catch (const VolumeImportError& e) {
        for (const std::string& fragment : fragments)
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
                << "message: " << e.what() << "\nlacks: " << fragment;
    }
}

// Element bytes of `value` as `T`, in the given byte order.
template <class T>
void appendElement(std::string& bytes, double value, bool bigEndian)
{
    const T v = T(value);
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const uint16_t probe = 1;
    const bool hostLittle = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    if (bigEndian == hostLittle)
        for (size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(b[k], b[sizeof(T) - 1 - k]);
    bytes.append(reinterpret_cast<const char*>(b), sizeof(T));
}

void writeBytes(const std::string& path, const std::string& bytes)
{
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// Values that every type holds exactly, at the ends of each type's range where that matters.
double testValue(RawElementType type, size_t i)
{
    switch (type) {
        case RawElementType::UInt8:
            return double((i * 37) % 256);
        case RawElementType::UInt16:
            return i == 0 ? 65535.0 : double((i * 997) % 65536);
        case RawElementType::Int16:
            return i == 0 ? -32768.0 : double(int(i * 331 % 65536) - 32768);
        case RawElementType::Float32:
            return 0.25 * double(i) - 3.0;
        case RawElementType::Float64:
            return 0.1 * double(i) - 1.0;  // rounded to float on reading
    }
    return 0.0;
}

TEST(RawVolumeReader, RoundTripsEveryTypeAndByteOrderWithXFastest)
{
    const int nx = 5, ny = 3, nz = 2;
    for (RawElementType type :
         {RawElementType::UInt8, RawElementType::UInt16, RawElementType::Int16,
          RawElementType::Float32, RawElementType::Float64}) {
        for (bool big : {false, true}) {
            std::string bytes = "HEADER!";  // 7 bytes to skip: an odd offset on purpose
            for (size_t i = 0; i < size_t(nx) * ny * nz; ++i) {
                const double v = testValue(type, i);
                switch (type) {
                    case RawElementType::UInt8:
                        appendElement<uint8_t>(bytes, v, big);
                        break;
                    case RawElementType::UInt16:
                        appendElement<uint16_t>(bytes, v, big);
                        break;
                    case RawElementType::Int16:
                        appendElement<int16_t>(bytes, v, big);
                        break;
                    case RawElementType::Float32:
                        appendElement<float>(bytes, v, big);
                        break;
                    case RawElementType::Float64:
                        appendElement<double>(bytes, v, big);
                        break;
                }
            }
            const std::string path =
                out(std::string("raw-") + rawElementTypeName(type) + (big ? "-be" : "-le"));
            writeBytes(path, bytes);
            RawVolumeLayout layout;
            layout.nx = nx, layout.ny = ny, layout.nz = nz;
            layout.type = type;
            layout.byteOrder = big ? ByteOrder::Big : ByteOrder::Little;
            layout.headerBytes = 7;
            const GridF grid = readRawVolume(path, layout);
            ASSERT_EQ(grid.nx(), nx);
            ASSERT_EQ(grid.nz(), nz);
            for (int z = 0; z < nz; ++z)
                for (int y = 0; y < ny; ++y)
                    for (int x = 0; x < nx; ++x)
                        ASSERT_EQ(grid.at(x, y, z),
                                  float(testValue(type, size_t((z * ny + y) * nx + x))))
                            << rawElementTypeName(type) << (big ? " big" : " little") << " at " << x
                            << "," << y << "," << z;
            // Read in the wrong byte order, multi-byte values must come out different.
            if (rawElementSize(type) > 1) {
                layout.byteOrder = big ? ByteOrder::Little : ByteOrder::Big;
                EXPECT_NE(readRawVolume(path, layout).values(), grid.values())
                    << rawElementTypeName(type);
            }
        }
    }
}

TEST(RawVolumeReader, ParsesTypeAndByteOrderNames)
{
    RawElementType type = RawElementType::UInt8;
    EXPECT_TRUE(parseRawElementType("float64", type));
    EXPECT_EQ(type, RawElementType::Float64);
    EXPECT_FALSE(parseRawElementType("double", type));
    ByteOrder order = ByteOrder::Little;
    EXPECT_TRUE(parseByteOrder("big", order));
    EXPECT_EQ(order, ByteOrder::Big);
    EXPECT_FALSE(parseByteOrder("BE", order));
}

TEST(RawVolumeReader, SizeMismatchNamesFileAndExpectedAndActualBytes)
{
    const std::string path = out("raw-truncated.f32");
    writeBytes(path, std::string(4 * 4 * 4 * 4 - 3, '\0'));  // a 4^3 float32 brick, truncated
    RawVolumeLayout layout;
    layout.nx = layout.ny = layout.nz = 4;
    expectImportError([&] { readRawVolume(path, layout); },
                      {path, "file is 253 bytes", "expected 256", "4x4x4 x 4 bytes (float32)"});
    // The right size for other dims is still the wrong file for these.
    layout.nz = 5;
    expectImportError([&] { readRawVolume(path, layout); }, {"expected 320"});
    layout.nz = 4;
    layout.headerBytes = 16;
    expectImportError([&] { readRawVolume(path, layout); }, {"expected 272 = 16 header"});
}

TEST(RawVolumeReader, RejectsAbsurdDimsAndMissingFile)
{
    const std::string path = out("raw-small.u8");
    writeBytes(path, std::string(8, '\1'));
    RawVolumeLayout layout;
    layout.type = RawElementType::UInt8;
    layout.nx = 2048, layout.ny = 1, layout.nz = 1;
    expectImportError([&] { readRawVolume(path, layout); },
                      {path, "x size 2048 is outside 1..1024"});
    layout.nx = 2, layout.ny = 0, layout.nz = 4;
    expectImportError([&] { readRawVolume(path, layout); }, {"y size 0"});
    layout.ny = 2, layout.nz = 2;
    EXPECT_EQ(readRawVolume(path, layout).values(), std::vector<float>(8, 1.0f));
    expectImportError([&] { readRawVolume(out("no-such.raw"), layout); },
                      {"no-such.raw", "cannot open"});
    expectImportError([&] { readRawVolume(NEBULA_TEST_OUTPUT_DIR, layout); }, {"cannot open"});
}

TEST(VolumeImport, RejectsNonFiniteAndNegativeValuesNamingTheVoxel)
{
    GridF grid(3, 2, 2, 1.0f);
    grid.at(2, 1, 0) = std::nanf("");
    expectImportError(
        [&] { checkImportValues(grid, "cloud.raw (density)", NegativeValues::Clamp); },
        {"cloud.raw (density)", "voxel (x 2, y 1, z 0) is nan"});
    grid.at(2, 1, 0) = std::numeric_limits<float>::infinity();
    expectImportError([&] { checkImportValues(grid, "w", NegativeValues::Clamp); }, {"is inf"});
    grid.at(2, 1, 0) = -0.5f;
    expectImportError([&] { checkImportValues(grid, "w", NegativeValues::Reject); },
                      {"voxel (x 2, y 1, z 0) is -0.5", "--negative clamp"});
    EXPECT_EQ(checkImportValues(grid, "w", NegativeValues::Clamp), 1u);
    EXPECT_EQ(grid.at(2, 1, 0), 0.0f);
    EXPECT_EQ(grid.at(1, 1, 0), 1.0f);
    EXPECT_EQ(checkImportValues(grid, "w", NegativeValues::Reject), 0u);
    expectImportError([] { checkImportDims("f", 1024, 1024, 1025); }, {"z size 1025"});
    EXPECT_NO_THROW(checkImportDims("f", 1024, 1024, 1024));
}

// HDF5 fixtures, written through the C API as a simulation code would.
class Hdf5Fixture {
public:
    explicit Hdf5Fixture(const std::string& name) : path(out(name))
    {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    }
    ~Hdf5Fixture() { close(); }
    void close()
    {
        if (file >= 0) H5Fclose(file);
        file = -1;
    }
    // A dataset of file type `type` holding `values` (converted from double by HDF5).
    void dataset(const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                 const std::vector<double>& values)
    {
        hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
        H5Pset_create_intermediate_group(lcpl, 1);
        hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
        hid_t d = H5Dcreate2(file, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
        ASSERT_GE(d, 0) << name;
        ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
        H5Dclose(d);
        H5Sclose(space);
        H5Pclose(lcpl);
    }
    std::string path;
    hid_t file = -1;
};

std::vector<double> ramp(size_t n, double scale = 1.0)
{
    std::vector<double> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = double(i) * scale;
    return v;
}

TEST(Hdf5VolumeReader, Reads3DOfAnyNumericTypeWithTheLastAxisAsX)
{
    Hdf5Fixture h5("import-types.h5");
    // [z][y][x] = [2][3][4]: value = index, so the axis order is checked by the values.
    h5.dataset("/fields/rho_f64", H5T_IEEE_F64BE, {2, 3, 4}, ramp(24, 0.5));
    h5.dataset("/fields/rho_i16", H5T_STD_I16LE, {2, 3, 4}, ramp(24));
    h5.dataset("/fields/rho_u8", H5T_STD_U8LE, {2, 3, 4}, ramp(24, 10.0));
    h5.close();
    for (const auto& [name, scale] : std::vector<std::pair<std::string, double>>{
             {"/fields/rho_f64", 0.5}, {"fields/rho_i16", 1.0}, {"/fields/rho_u8", 10.0}}) {
        const Hdf5VolumeShape shape = inspectHdf5Volume(h5.path, name);
        EXPECT_FALSE(shape.hasTimeAxis);
        EXPECT_EQ(shape.timeSteps, 1);
        const GridF grid = readHdf5Volume(h5.path, name);
        ASSERT_EQ(grid.nx(), 4) << name;
        ASSERT_EQ(grid.ny(), 3);
        ASSERT_EQ(grid.nz(), 2);
        EXPECT_EQ(grid.at(3, 0, 0), float(3 * scale)) << name;
        EXPECT_EQ(grid.at(0, 1, 0), float(4 * scale)) << name;
        EXPECT_EQ(grid.at(1, 2, 1), float(21 * scale)) << name;
    }
}

TEST(Hdf5VolumeReader, Reads4DTimeStepsAndRejectsOnesThatDoNotExist)
{
    Hdf5Fixture h5("import-4d.h5");
    h5.dataset("density", H5T_IEEE_F32LE, {3, 2, 2, 2}, ramp(24));
    h5.close();
    const Hdf5VolumeShape shape = inspectHdf5Volume(h5.path, "/density");
    EXPECT_TRUE(shape.hasTimeAxis);
    EXPECT_EQ(shape.timeSteps, 3);
    EXPECT_EQ(readHdf5Volume(h5.path, "/density", 0).at(0, 0, 0), 0.0f);
    EXPECT_EQ(readHdf5Volume(h5.path, "/density", 2).at(0, 0, 0), 16.0f);
    EXPECT_EQ(readHdf5Volume(h5.path, "/density", 2).at(1, 1, 1), 23.0f);
    expectImportError([&] { readHdf5Volume(h5.path, "/density", 3); },
                      {h5.path + ":/density", "time step 3 does not exist", "has 3 (0..2)"});
    EXPECT_EQ(findOnlyHdf5Volume(h5.path), "/density");
}

TEST(Hdf5VolumeReader, MissingDatasetListsTheDatasetsThatExist)
{
    Hdf5Fixture h5("import-missing.h5");
    h5.dataset("/sim/rho", H5T_IEEE_F32LE, {2, 2, 2}, ramp(8));
    h5.dataset("/sim/temperature", H5T_IEEE_F32LE, {2, 2, 2}, ramp(8));
    h5.close();
    expectImportError(
        [&] { readHdf5Volume(h5.path, "/density"); },
        {h5.path, "no dataset '/density'", "/sim/rho [2][2][2] float32", "/sim/temperature"});
    // A missing group along the path is the same error, not an HDF5 failure.
    expectImportError([&] { inspectHdf5Volume(h5.path, "/a/b/rho"); }, {"no dataset '/a/b/rho'"});
    expectImportError([&] { inspectHdf5Volume(h5.path, "/sim"); }, {"/sim: not a dataset"});
    expectImportError([&] { findOnlyHdf5Volume(h5.path); },
                      {"several volume datasets", "--dataset", "/sim/rho"});
}

TEST(Hdf5VolumeReader, RejectsWrongRankWrongTypeAndAbsurdSize)
{
    Hdf5Fixture h5("import-bad.h5");
    h5.dataset("/plane", H5T_IEEE_F32LE, {4, 4}, ramp(16));
    h5.dataset("/five", H5T_IEEE_F32LE, {1, 1, 2, 2, 2}, ramp(8));
    // Declared huge but never written: the shape alone must be refused, not allocated.
    {
        const hsize_t dims[3] = {4096, 4, 4};
        hid_t space = H5Screate_simple(3, dims, nullptr);
        hid_t d = H5Dcreate2(h5.file, "/huge", H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT);
        H5Dclose(d);
        H5Sclose(space);
        hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, 8);
        const hsize_t sdims[3] = {2, 2, 2};
        space = H5Screate_simple(3, sdims, nullptr);
        d = H5Dcreate2(h5.file, "/names", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dclose(d);
        H5Sclose(space);
        H5Tclose(type);
    }
    h5.close();
    expectImportError(
        [&] { readHdf5Volume(h5.path, "/plane"); },
        {h5.path + ":/plane", "2 dimensions [4][4]", "expected 3 [z][y][x] or 4 [t][z][y][x]"});
    expectImportError([&] { readHdf5Volume(h5.path, "/five"); }, {"5 dimensions"});
    expectImportError([&] { readHdf5Volume(h5.path, "/huge"); }, {":/huge", "z size 4096"});
    expectImportError([&] { readHdf5Volume(h5.path, "/names"); },
                      {":/names", "type string", "expected an integer or floating-point dataset"});
    expectImportError([&] { findOnlyHdf5Volume(h5.path); },
                      {"no 3D or 4D numeric dataset", "/plane [4][4]"});
}

TEST(Hdf5VolumeReader, RejectsNonHdf5AndTruncatedFilesWithoutCrashing)
{
    const std::string text = out("import-text.h5");
    writeBytes(text, "not hdf5 at all\n");
    expectImportError([&] { readHdf5Volume(text, "/d"); }, {text, "not an HDF5 file"});
    expectImportError([&] { listHdf5Datasets(out("import-none.h5")); }, {"cannot open"});

    Hdf5Fixture h5("import-truncated.h5");
    h5.dataset("/rho", H5T_IEEE_F32LE, {32, 32, 32}, ramp(32 * 32 * 32, 1e-3));
    h5.close();
    // Cut through the data (HDF5 writes metadata at the start and the raw data after it) and,
    // separately, through the metadata: both must end in an error, never a crash.
    for (const double keep : {0.6, 0.002}) {
        const std::string cut = out("import-truncated-" + std::to_string(int(keep * 1000)) + ".h5");
        fs::copy_file(h5.path, cut, fs::copy_options::overwrite_existing);
        fs::resize_file(cut, uintmax_t(double(fs::file_size(cut)) * keep));
        expectImportError([&] { readHdf5Volume(cut, "/rho"); }, {cut});
    }
}

}  // namespace
}  // namespace nebula
