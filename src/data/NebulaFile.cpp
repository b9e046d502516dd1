#include "data/NebulaFile.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "data/Hdf5Handle.h"
#include "data/Hdf5StorageCheck.h"
#include "data/InputFile.h"
#include "data/MemoryBudget.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace {

using Handle = Hdf5Handle;

// Thrown inside the reader and writer; carries the message users see.
struct FileProblem : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// IEEE 754 binary16, little-endian: HDF5 1.10 has no predefined half type, so derive it.
Handle halfType()
{
    hid_t t = H5Tcopy(H5T_IEEE_F32LE);
    H5Tset_fields(t, 15, 10, 5, 0, 10);
    H5Tset_size(t, 2);
    H5Tset_ebias(t, 15);
    return Handle(t, H5Tclose);
}

void writeStringAttribute(hid_t object, const char* name, const std::string& value)
{
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), value.empty() ? 1 : value.size());
    H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                     H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), value.c_str()) < 0)
        throw FileProblem(std::string("cannot write attribute ") + name);
}

void writeIntAttribute(hid_t object, const char* name, long long value)
{
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attribute(H5Acreate2(object, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                     H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value) < 0)
        throw FileProblem(std::string("cannot write attribute ") + name);
}

std::string readStringAttribute(hid_t object, const std::string& where, const char* name)
{
    if (H5Aexists(object, name) <= 0)
        throw FileProblem(where + ": missing attribute '" + name + "'");
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    // One string, not an array of them: H5Aread writes every element into our buffer.
    if (H5Tget_class(type.get()) != H5T_STRING || H5Sget_simple_extent_npoints(space.get()) != 1)
        throw FileProblem(where + ": attribute '" + name + "' is not a string");
    constexpr size_t kMaxLength = size_t(1) << 20;
    if (H5Tis_variable_str(type.get()) > 0) {
        // What h5py writes for a Python str (variable-length UTF-8): HDF5 allocates the text.
        Handle memType(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(memType.get(), H5T_VARIABLE);
        H5Tset_cset(memType.get(), H5Tget_cset(type.get()));
        char* text = nullptr;
        if (H5Aread(attribute.get(), memType.get(), &text) < 0)
            throw FileProblem(where + ": cannot read attribute '" + name + "'");
        const std::string value = text ? std::string(text, strnlen(text, kMaxLength + 1)) : "";
        H5free_memory(text);
        if (value.size() > kMaxLength)
            throw FileProblem(where + ": attribute '" + name + "' has an absurd length");
        return value;
    }
    const size_t size = H5Tget_size(type.get());
    if (size == 0 || size > kMaxLength)
        throw FileProblem(where + ": attribute '" + name + "' has an absurd length");
    // Fixed length, null-terminated (ours) or null-padded (h5py's np.bytes_, full to the last
    // byte): read into one byte more, NULLTERM, so the conversion never drops the last character
    // to make room for the terminator.
    std::string value(size + 1, '\0');
    Handle memType(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memType.get(), size + 1);
    H5Tset_strpad(memType.get(), H5T_STR_NULLTERM);
    H5Tset_cset(memType.get(), H5Tget_cset(type.get()));
    if (H5Aread(attribute.get(), memType.get(), value.data()) < 0)
        throw FileProblem(where + ": cannot read attribute '" + name + "'");
    value.resize(std::strlen(value.c_str()));
    return value;
}

long long readIntAttribute(hid_t object, const std::string& where, const char* name)
{
    if (H5Aexists(object, name) <= 0)
        throw FileProblem(where + ": missing attribute '" + name + "'");
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    if (H5Tget_class(type.get()) != H5T_INTEGER || H5Sget_simple_extent_npoints(space.get()) != 1)
        throw FileProblem(where + ": attribute '" + name + "' must be one integer");
    long long value = 0;
    if (H5Aread(attribute.get(), H5T_NATIVE_LLONG, &value) < 0)
        throw FileProblem(where + ": cannot read attribute '" + name + "'");
    return value;
}

// Optional string attribute (version 2's command_line, source): empty when absent.
std::string readOptionalStringAttribute(hid_t object, const std::string& where, const char* name)
{
    if (H5Aexists(object, name) <= 0) return std::string();
    return readStringAttribute(object, where, name);
}

enum Channel { Density, Emission, Oiii, ChannelCount };
const char* const kChannelNames[ChannelCount] = {"density", "emission", "oiii"};
const char* const kChannelUnits[ChannelCount] = {
    "relative dust/gas density (1 ~ dense gas), >= 0", "relative ionised-gas emissivity, >= 0",
    "relative [OIII] 500.7 nm emissivity (the inner, highly ionised zone), >= 0"};
const char* const kChannelsWithoutOiii = "density,emission";
const char* const kChannelsWithOiii = "density,emission,oiii";

const GridF& channelGrid(const VolumeLevel& level, int channel)
{
    return channel == Density ? level.density : channel == Emission ? level.emission : level.oiii;
}

// One step of the 4D dataset `datasetName` of a level group: [time][n][n][n], any float type,
// every voxel finite and >= 0.
GridF readLevelGrid(hid_t group, const std::string& where, const std::string& datasetName, int n,
                    int timeSteps, int step)
{
    const std::string name = where + "/" + datasetName;
    if (H5Lexists(group, datasetName.c_str(), H5P_DEFAULT) <= 0)
        throw FileProblem(name + ": missing dataset");
    Handle dataset(H5Dopen2(group, datasetName.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) throw FileProblem(name + ": not a dataset");
    Handle type(H5Dget_type(dataset.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_FLOAT)
        throw FileProblem(name + ": expected a floating-point dataset");
    Handle space(H5Dget_space(dataset.get()), H5Sclose);
    hsize_t dims[4] = {0, 0, 0, 0};
    if (H5Sget_simple_extent_ndims(space.get()) != 4 ||
        H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 4)
        throw FileProblem(name + ": expected 4 dimensions [time][z][y][x]");
    if (dims[0] != hsize_t(timeSteps) || dims[1] != hsize_t(n) || dims[2] != hsize_t(n) ||
        dims[3] != hsize_t(n))
        throw FileProblem(name + ": expected shape [" + std::to_string(timeSteps) + "][" +
                          std::to_string(n) + "][" + std::to_string(n) + "][" + std::to_string(n) +
                          "], got [" + std::to_string(dims[0]) + "][" + std::to_string(dims[1]) +
                          "][" + std::to_string(dims[2]) + "][" + std::to_string(dims[3]) + "]");
    // Created but never written (chunked, no chunk stored): HDF5 would hand back fill values,
    // after we allocated the whole grid for them. That is an incomplete file, not a nebula of 0.
    const hsize_t stored = H5Dget_storage_size(dataset.get());
    if (stored == 0)
        throw FileProblem(name +
                          ": holds no data (the dataset was created but never written: "
                          "an incomplete file?)");
    // The stored size is the sum of what the chunk index declares for each chunk, and HDF5
    // allocates a filtered chunk's buffer at its declared size before reading it (a 39 KB file
    // whose index declared a 4 GB chunk: found by fuzzing, regressions/nebula_file/). Chunks lie
    // inside the file, so a sound file stores no more than its own size.
    hsize_t fileSize = 0;
    const Handle fileId(H5Iget_file_id(dataset.get()), H5Fclose);
    if (fileId.valid() && H5Fget_filesize(fileId.get(), &fileSize) >= 0 && stored > fileSize)
        throw FileProblem(name + ": its chunk index declares " + std::to_string(stored) +
                          " bytes of data in a file of " + std::to_string(fileSize) +
                          " bytes (corrupt file?)");
    // One time step: a hyperslab [step][..][..][..].
    const hsize_t start[4] = {hsize_t(step), 0, 0, 0};
    const hsize_t count[4] = {1, hsize_t(n), hsize_t(n), hsize_t(n)};
    H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    if (const std::string problem = hdf5StorageProblem(dataset.get(), 4, start, count);
        !problem.empty())
        throw FileProblem(name + ": " + problem);
    Handle memory(H5Screate_simple(4, count, nullptr), H5Sclose);
    GridF grid(n, n, n);
    // Our own binary16 (what every writer of ours stores) is read as its bits and widened here:
    // HDF5's soft half-to-float conversion costs ~5x the whole read, which streaming time steps
    // pay on every step. Other float types go through HDF5's conversion.
    Handle half = halfType();
    if (H5Tequal(type.get(), half.get()) > 0) {
        std::vector<uint16_t> bits(grid.values().size());
        if (H5Dread(dataset.get(), half.get(), memory.get(), space.get(), H5P_DEFAULT,
                    bits.data()) < 0)
            throw FileProblem(name + ": cannot read the voxels (truncated or corrupt file?)");
        float* values = grid.values().data();
        for (size_t i = 0; i < bits.size(); ++i) values[i] = halfBitsToFloat(bits[i]);
    } else if (H5Dread(dataset.get(), H5T_NATIVE_FLOAT, memory.get(), space.get(), H5P_DEFAULT,
                       grid.values().data()) < 0) {
        throw FileProblem(name + ": cannot read the voxels (truncated or corrupt file?)");
    }
    for (size_t i = 0; i < grid.values().size(); ++i) {
        const float v = grid.values()[i];
        if (!std::isfinite(v) || v < 0.0f) {
            const size_t x = i % n, y = (i / n) % n, z = i / (size_t(n) * n);
            throw FileProblem(name + ": voxel [" + std::to_string(step) + "][" + std::to_string(z) +
                              "][" + std::to_string(y) + "][" + std::to_string(x) + "] is " +
                              std::to_string(v) + "; expected a finite value >= 0");
        }
    }
    return grid;
}

GridF readChannel(hid_t group, const std::string& where, int channel, int n, int timeSteps,
                  int step = 0)
{
    return readLevelGrid(group, where, kChannelNames[channel], n, timeSteps, step);
}

std::string starColumnName(int star) { return "star_column_" + std::to_string(star); }

const char* const kStarColumnUnits =
    "optical column: integral of the relative density along the straight path from the star to "
    "the voxel centre, path length in cube edges; tau_opt,V = density_scale / albedo x this";

std::vector<std::string> splitLines(const std::string& text)
{
    std::vector<std::string> lines;
    size_t start = 0;
    for (;;) {
        const size_t end = text.find('\n', start);
        lines.push_back(text.substr(start, end - start));
        if (end == std::string::npos) return lines;
        start = end + 1;
    }
}

// The optional /illumination group: the stored stars, the method and the source; info's fields
// stay empty when it is absent. A wrong one is an error like any other.
void readStoredStars(hid_t file, NebulaFileInfo& info)
{
    const char* name = "illumination";
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return;
    const std::string where = "/illumination";
    Handle group(H5Gopen2(file, name, H5P_DEFAULT), H5Gclose);
    if (!group.valid()) throw FileProblem(where + ": not a group");
    const std::string method = readStringAttribute(group.get(), where, "method");
    if (method.empty()) throw FileProblem(where + ": attribute 'method' is empty");
    const std::string positions = where + "/star_position";
    if (H5Lexists(group.get(), "star_position", H5P_DEFAULT) <= 0)
        throw FileProblem(positions + ": missing dataset");
    Handle dataset(H5Dopen2(group.get(), "star_position", H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) throw FileProblem(positions + ": not a dataset");
    Handle type(H5Dget_type(dataset.get()), H5Tclose);
    Handle space(H5Dget_space(dataset.get()), H5Sclose);
    hsize_t dims[2] = {0, 0};
    if (H5Tget_class(type.get()) != H5T_FLOAT || H5Sget_simple_extent_ndims(space.get()) != 2 ||
        H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 2 || dims[1] != 3 || dims[0] < 1 ||
        dims[0] > hsize_t(kNebulaFileMaxStoredStars))
        throw FileProblem(positions +
                          ": expected floats of shape [S][3] (x, y, z of each star), S in 1.." +
                          std::to_string(kNebulaFileMaxStoredStars));
    const hsize_t origin[2] = {0, 0};
    if (const std::string problem = hdf5StorageProblem(dataset.get(), 2, origin, dims);
        !problem.empty())
        throw FileProblem(positions + ": " + problem);
    std::vector<double> xyz(size_t(dims[0]) * 3);
    if (H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz.data()) < 0)
        throw FileProblem(positions + ": cannot read");
    for (size_t i = 0; i < xyz.size(); ++i)
        if (!std::isfinite(xyz[i]) || std::abs(xyz[i]) > kNebulaFileMaxStarCoordinate)
            throw FileProblem(positions + ": value [" + std::to_string(i / 3) + "][" +
                              std::to_string(i % 3) + "] is " + std::to_string(xyz[i]) +
                              "; expected a finite coordinate within +-" +
                              std::to_string(int(kNebulaFileMaxStarCoordinate)) + " cube edges");
    std::vector<std::string> names;
    if (H5Aexists(group.get(), "star_names") > 0) {
        names = splitLines(readStringAttribute(group.get(), where, "star_names"));
        if (names.size() != dims[0])
            throw FileProblem(where + ": attribute 'star_names' has " +
                              std::to_string(names.size()) + " line(s), expected one per star (" +
                              std::to_string(dims[0]) + ")");
    }
    for (size_t s = 0; s < dims[0]; ++s)
        info.storedStars.push_back({glm::dvec3(xyz[s * 3], xyz[s * 3 + 1], xyz[s * 3 + 2]),
                                    names.empty() ? "" : names[s]});
    info.starLightMethod = method;
    info.starLightSource = readOptionalStringAttribute(group.get(), where, "source");
}

// The star columns of one level: exactly one per stored star, none without /illumination (a
// star_column_<k> for k >= S is a file that says two things, like an unlisted oiii).
void checkStarColumnsPresent(hid_t group, const std::string& where, const NebulaFileInfo& info)
{
    const int stars = int(info.storedStars.size());
    for (int s = 0; s < stars; ++s)
        if (H5Lexists(group, starColumnName(s).c_str(), H5P_DEFAULT) <= 0)
            throw FileProblem(where + "/" + starColumnName(s) +
                              ": missing dataset (/illumination lists " + std::to_string(stars) +
                              " star(s))");
    H5G_info_t groupInfo{};
    if (H5Gget_info(group, &groupInfo) < 0) throw FileProblem(where + ": cannot list its datasets");
    // A level holds 2 or 3 channels and at most 16 columns; thousands of links is a hostile file.
    constexpr hsize_t kMaxLinks = 1024;
    if (groupInfo.nlinks > kMaxLinks)
        throw FileProblem(where + ": " + std::to_string(groupInfo.nlinks) +
                          " entries, expected at most " + std::to_string(kMaxLinks));
    const std::string prefix = "star_column_";
    for (hsize_t i = 0; i < groupInfo.nlinks; ++i) {
        char name[64] = {};
        const ssize_t length = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name,
                                                  sizeof name, H5P_DEFAULT);
        if (length < 0 || size_t(length) >= sizeof name) continue;  // not a column name: too long
        const std::string entry(name);
        if (entry.compare(0, prefix.size(), prefix) != 0) continue;
        bool listed = false;
        for (int s = 0; s < stars && !listed; ++s) listed = entry == starColumnName(s);
        if (!listed)
            throw FileProblem(where + "/" + entry + ": present, but " +
                              (stars == 0
                                   ? std::string("the file has no /illumination")
                                   : "/illumination lists " + std::to_string(stars) + " star(s)"));
    }
}

// The optional /time_myr dataset: empty when absent; a wrong one is an error like any other.
std::vector<double> readTimes(hid_t file, int timeSteps)
{
    const char* name = "time_myr";
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return {};
    Handle dataset(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) throw FileProblem("/time_myr: not a dataset");
    Handle type(H5Dget_type(dataset.get()), H5Tclose);
    Handle space(H5Dget_space(dataset.get()), H5Sclose);
    hsize_t dims[1] = {0};
    if (H5Tget_class(type.get()) != H5T_FLOAT || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 1 || dims[0] != hsize_t(timeSteps))
        throw FileProblem("/time_myr: expected floats of shape [" + std::to_string(timeSteps) +
                          "] (one per time step)");
    const hsize_t origin[1] = {0};
    if (const std::string problem = hdf5StorageProblem(dataset.get(), 1, origin, dims);
        !problem.empty())
        throw FileProblem("/time_myr: " + problem);
    std::vector<double> times(static_cast<size_t>(timeSteps), 0.0);
    if (H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, times.data()) < 0)
        throw FileProblem("/time_myr: cannot read");
    for (size_t i = 0; i < times.size(); ++i)
        if (!std::isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1])))
            throw FileProblem("/time_myr: value [" + std::to_string(i) + "] is " +
                              std::to_string(times[i]) +
                              "; expected finite and strictly increasing");
    return times;
}

// voxels: read voxel data; onlyResolution > 0: of that level alone (every level is still
// checked for its structure).
NebulaFileReadResult read(const std::string& path, bool voxels, int step = 0,
                          int onlyResolution = 0)
{
    const Hdf5Lock lock;
    NebulaFileReadResult result;
    silenceHdf5Errors();
    try {
        const std::string special = nonRegularFileProblem(path);
        if (!special.empty()) throw FileProblem("cannot open: " + special);
        if (!looksLikeHdf5(path)) {
            std::ifstream probe(path, std::ios::binary);
            throw FileProblem(probe ? std::string("not an HDF5 file (no HDF5 signature)")
                                    : std::string("cannot open: ") + std::strerror(errno));
        }
        Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
        if (!file.valid()) throw FileProblem("cannot open as HDF5 (truncated or corrupt?)");
        const std::string format = readStringAttribute(file.get(), "/", "format");
        if (format != kNebulaFileFormat)
            throw FileProblem("/: attribute 'format' is '" + format + "', expected '" +
                              kNebulaFileFormat + "'");
        NebulaFileInfo& info = result.info;
        const long long version = readIntAttribute(file.get(), "/", "format_version");
        if (version < kNebulaFileOldestVersion || version > kNebulaFileVersion)
            throw FileProblem("/: format_version " + std::to_string(version) +
                              " is not supported; this build reads versions " +
                              std::to_string(kNebulaFileOldestVersion) + ".." +
                              std::to_string(kNebulaFileVersion));
        info.formatVersion = int(version);
        const long long steps = readIntAttribute(file.get(), "/", "time_steps");
        if (steps < 1 || steps > kNebulaFileMaxTimeSteps)
            throw FileProblem("/: time_steps " + std::to_string(steps) + ", expected 1.." +
                              std::to_string(kNebulaFileMaxTimeSteps));
        info.timeSteps = int(steps);
        if (step < 0 || step >= info.timeSteps)
            throw FileProblem("time step " + std::to_string(step) + " requested, the file has " +
                              std::to_string(info.timeSteps) + " (0.." +
                              std::to_string(info.timeSteps - 1) + ")");
        info.timesMyr = readTimes(file.get(), info.timeSteps);
        readStoredStars(file.get(), info);
        if (info.formatVersion == 1 && !info.storedStars.empty())
            throw FileProblem(
                "/illumination: present, but format_version is 1 (stored star light "
                "came with version 2)");
        info.channels = readStringAttribute(file.get(), "/", "channels");
        if (info.formatVersion == 1 && info.channels != kChannelsWithoutOiii)
            throw FileProblem("/: channels '" + info.channels + "', expected '" +
                              kChannelsWithoutOiii + "' in format version 1");
        if (info.channels != kChannelsWithoutOiii && info.channels != kChannelsWithOiii)
            throw FileProblem("/: channels '" + info.channels + "', expected '" +
                              kChannelsWithoutOiii + "' or '" + kChannelsWithOiii + "'");
        info.hasOiii = info.channels == kChannelsWithOiii;
        info.creator = readStringAttribute(file.get(), "/", "creator");
        info.provenance = readStringAttribute(file.get(), "/", "provenance");
        if (info.formatVersion >= 2) {
            info.commandLine = readOptionalStringAttribute(file.get(), "/", "command_line");
            info.source = readOptionalStringAttribute(file.get(), "/", "source");
        }

        // Levels: level_<n> for n = finest, finest/2, ... 16; the finest is the largest present.
        int finest = 0;
        for (int n = kNebulaFileMaxResolution; n >= 16; n /= 2)
            if (H5Lexists(file.get(), ("level_" + std::to_string(n)).c_str(), H5P_DEFAULT) > 0) {
                finest = n;
                break;
            }
        if (finest == 0)
            throw FileProblem("no level group: expected /level_<n> for a power of two n in 16.." +
                              std::to_string(kNebulaFileMaxResolution));
        if (voxels) {
            // Before the first allocation: the shapes are the file's word (each dataset is then
            // checked to be its level's n^3), and a 16 KB file can declare a 1024^3 level.
            const int channels = info.hasOiii ? 3 : 2;
            const int perLevel = channels + int(info.storedStars.size());
            std::uint64_t bytes = 0;
            for (int n = finest; n >= 16; n /= 2)
                if (onlyResolution <= 0 || n == onlyResolution)
                    bytes = saturatingAdd(bytes, saturatingMultiply(std::uint64_t(n) * n * n,
                                                                    4u * std::uint64_t(perLevel)));
            const int largest = onlyResolution > 0 ? std::min(onlyResolution, finest) : finest;
            bytes =
                saturatingAdd(bytes, std::uint64_t(largest) * largest * largest * 2);  // half bits
            const std::string levels = onlyResolution > 0
                                           ? "level " + std::to_string(onlyResolution) + "^3"
                                           : "levels " + std::to_string(finest) + "^3.." + "16^3";
            const std::string problem =
                memoryBudgetProblem(bytes, "reading " + levels + " (" + std::to_string(perLevel) +
                                               " volumes of one time step)");
            if (!problem.empty()) throw FileProblem(problem);
        }
        for (int n = finest; n >= 16; n /= 2) {
            const std::string where = "/level_" + std::to_string(n);
            if (H5Lexists(file.get(), where.c_str() + 1, H5P_DEFAULT) <= 0)
                throw FileProblem(where + ": missing (levels must go from the finest down to 16)");
            Handle group(H5Gopen2(file.get(), where.c_str(), H5P_DEFAULT), H5Gclose);
            if (!group.valid()) throw FileProblem(where + ": not a group");
            if (readIntAttribute(group.get(), where, "resolution") != n)
                throw FileProblem(where + ": attribute 'resolution' does not match the name");
            // A dataset the channel list does not name is a file that says two things.
            if (!info.hasOiii && H5Lexists(group.get(), kChannelNames[Oiii], H5P_DEFAULT) > 0)
                throw FileProblem(where + "/oiii: present, but /channels is '" + info.channels +
                                  "'");
            checkStarColumnsPresent(group.get(), where, info);
            info.resolutions.push_back(n);
            if (!voxels || (onlyResolution > 0 && n != onlyResolution)) continue;
            VolumeLevel level;
            level.density = readChannel(group.get(), where, Density, n, info.timeSteps, step);
            level.emission = readChannel(group.get(), where, Emission, n, info.timeSteps, step);
            if (info.hasOiii)
                level.oiii = readChannel(group.get(), where, Oiii, n, info.timeSteps, step);
            for (size_t s = 0; s < info.storedStars.size(); ++s)
                level.starColumns.push_back(
                    {info.storedStars[s].positionTex, info.starLightMethod,
                     readLevelGrid(group.get(), where, starColumnName(int(s)), n, info.timeSteps,
                                   step)});
            result.volume.levels.push_back(std::move(level));
        }
        if (voxels && onlyResolution > 0 && result.volume.levels.empty())
            throw FileProblem("no level " + std::to_string(onlyResolution) + " (the file has " +
                              std::to_string(finest) + " down to 16)");
    } catch (const FileProblem& problem) {
        result.error = path + ": " + problem.what();
        result.volume.levels.clear();
    }
    return result;
}

}  // namespace

bool looksLikeHdf5(const std::string& path)
{
    static const unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    if (!nonRegularFileProblem(path).empty()) return false;  // never open a FIFO to look
    std::ifstream file(path, std::ios::binary);
    unsigned char head[8] = {};
    return file.read(reinterpret_cast<char*>(head), 8) && std::memcmp(head, signature, 8) == 0;
}

NebulaFileReadResult readNebulaFile(const std::string& path) { return read(path, true); }

NebulaFileReadResult readNebulaFileInfo(const std::string& path) { return read(path, false); }

NebulaFileReadResult readNebulaFileTimeStep(const std::string& path, int timeStep)
{
    return read(path, true, timeStep);
}

NebulaFileReadResult readNebulaFileLevel(const std::string& path, int timeStep, int resolution)
{
    if (resolution <= 0) {
        NebulaFileReadResult result;
        result.error = path + ": level resolution " + std::to_string(resolution) + " requested";
        return result;
    }
    return read(path, true, timeStep, resolution);
}

struct NebulaFileWriter::State {
    std::string path, tmp;
    NebulaFileMetadata metadata;
    int timeSteps = 1;
    std::vector<bool> written;
    bool committed = false;
    // The layout fixed by the first step: resolutions finest first, and whether oiii is there.
    std::vector<int> resolutions;
    bool hasOiii = false;
    std::vector<glm::dvec3> starPositions;  // of the stored star columns; empty: none
    std::string starMethod;
    TemporaryFileRegistration registration;  // so that a signal handler can remove tmp
    hid_t file = -1;

    std::runtime_error failure(const std::string& what) const
    {
        return std::runtime_error(path + ": " + what);
    }
};

NebulaFileWriter::NebulaFileWriter(const std::string& path, const NebulaFileMetadata& metadata,
                                   int timeSteps)
    : _state(std::make_unique<State>())
{
    const Hdf5Lock lock;
    silenceHdf5Errors();
    State& s = *_state;
    s.path = path;
    s.tmp = path + temporaryMarker();
    s.metadata = metadata;
    if (timeSteps < 1 || timeSteps > kNebulaFileMaxTimeSteps)
        throw s.failure("time steps " + std::to_string(timeSteps) + ", expected 1.." +
                        std::to_string(kNebulaFileMaxTimeSteps));
    s.timeSteps = timeSteps;
    if (!metadata.timesMyr.empty()) {
        bool valid = metadata.timesMyr.size() == size_t(timeSteps);
        for (size_t i = 0; valid && i < metadata.timesMyr.size(); ++i)
            valid = std::isfinite(metadata.timesMyr[i]) &&
                    (i == 0 || metadata.timesMyr[i] > metadata.timesMyr[i - 1]);
        if (!valid)
            throw s.failure("times: expected " + std::to_string(timeSteps) +
                            " finite, strictly increasing values (one per step)");
    }
    s.written.assign(size_t(timeSteps), false);
    s.registration = TemporaryFileRegistration(s.tmp);  // before the file exists: no window
    s.file = H5Fcreate(s.tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (s.file < 0) throw s.failure(std::string("cannot create: ") + std::strerror(errno));
}

NebulaFileWriter::~NebulaFileWriter()
{
    const Hdf5Lock lock;
    if (_state->file >= 0) H5Fclose(_state->file);
    if (!_state->committed) std::remove(_state->tmp.c_str());
}

namespace {

// The file's attributes, groups and empty datasets, shaped after the first step's volume.
void createLayout(hid_t file, const NebulaFileMetadata& metadata, int timeSteps,
                  const NebulaVolume& volume, bool hasOiii)
{
    writeStringAttribute(file, "format", kNebulaFileFormat);
    writeIntAttribute(file, "format_version", kNebulaFileVersion);
    writeIntAttribute(file, "time_steps", timeSteps);
    writeStringAttribute(file, "channels", hasOiii ? kChannelsWithOiii : kChannelsWithoutOiii);
    writeStringAttribute(file, "creator", metadata.creator);
    writeStringAttribute(file, "provenance", metadata.description);
    if (!metadata.commandLine.empty())
        writeStringAttribute(file, "command_line", metadata.commandLine);
    if (!metadata.source.empty()) writeStringAttribute(file, "source", metadata.source);
    if (!metadata.timesMyr.empty()) {
        const hsize_t dims[1] = {hsize_t(metadata.timesMyr.size())};
        Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
        Handle times(H5Dcreate2(file, "time_myr", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose);
        if (!times.valid() || H5Dwrite(times.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                       H5P_DEFAULT, metadata.timesMyr.data()) < 0)
            throw FileProblem("cannot write dataset time_myr");
        writeStringAttribute(times.get(), "units", "Myr");
    }
    Handle half = halfType();
    for (const VolumeLevel& level : volume.levels) {
        const int n = level.resolution();
        const std::string name = "level_" + std::to_string(n);
        Handle group(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Gclose);
        if (!group.valid()) throw FileProblem("cannot create group " + name);
        writeIntAttribute(group.get(), "resolution", n);
        const hsize_t dims[4] = {hsize_t(timeSteps), hsize_t(n), hsize_t(n), hsize_t(n)};
        const hsize_t c = std::min<hsize_t>(hsize_t(n), 32);
        const hsize_t chunk[4] = {1, c, c, c};
        Handle space(H5Screate_simple(4, dims, nullptr), H5Sclose);
        Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
        H5Pset_chunk(properties.get(), 4, chunk);
        for (int channel = 0; channel < (hasOiii ? 3 : 2); ++channel) {
            Handle dataset(H5Dcreate2(group.get(), kChannelNames[channel], half.get(), space.get(),
                                      H5P_DEFAULT, properties.get(), H5P_DEFAULT),
                           H5Dclose);
            if (!dataset.valid())
                throw FileProblem("cannot create dataset " + name + "/" + kChannelNames[channel]);
            writeStringAttribute(dataset.get(), "units", kChannelUnits[channel]);
        }
        // float32, not binary16 like the channels: tau = 5 rounded to binary16 would move the
        // star light by 0.25 %, and the renderer would no longer draw what a sweep gives.
        for (size_t star = 0; star < level.starColumns.size(); ++star) {
            const std::string column = starColumnName(int(star));
            Handle dataset(H5Dcreate2(group.get(), column.c_str(), H5T_IEEE_F32LE, space.get(),
                                      H5P_DEFAULT, properties.get(), H5P_DEFAULT),
                           H5Dclose);
            if (!dataset.valid()) throw FileProblem("cannot create dataset " + name + "/" + column);
            writeStringAttribute(dataset.get(), "units", kStarColumnUnits);
        }
    }
    const std::vector<StoredStarColumn>& stars = volume.finest().starColumns;
    if (stars.empty()) return;
    Handle group(H5Gcreate2(file, "illumination", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!group.valid()) throw FileProblem("cannot create group illumination");
    writeStringAttribute(group.get(), "method", stars.front().method);
    if (!metadata.starLightSource.empty())
        writeStringAttribute(group.get(), "source", metadata.starLightSource);
    if (!metadata.starNames.empty()) {
        std::string names;
        for (size_t i = 0; i < metadata.starNames.size(); ++i)
            names += (i ? "\n" : "") + metadata.starNames[i];
        writeStringAttribute(group.get(), "star_names", names);
    }
    std::vector<double> xyz;
    for (const StoredStarColumn& star : stars)
        xyz.insert(xyz.end(), {star.positionTex.x, star.positionTex.y, star.positionTex.z});
    const hsize_t dims[2] = {hsize_t(stars.size()), 3};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    Handle positions(H5Dcreate2(group.get(), "star_position", H5T_IEEE_F64LE, space.get(),
                                H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose);
    if (!positions.valid() ||
        H5Dwrite(positions.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz.data()) < 0)
        throw FileProblem("cannot write dataset illumination/star_position");
    writeStringAttribute(positions.get(), "units", "unit-cube coordinates of the nebula (x, y, z)");
}

// Time step `step` of the dataset `name`, selected as a hyperslab of its space.
struct StepSelection {
    Handle dataset;
    Handle space;
};

StepSelection selectStep(hid_t file, const std::string& name, int step, hsize_t n)
{
    Handle dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
    Handle space(dataset.valid() ? H5Dget_space(dataset.get()) : -1, H5Sclose);
    const hsize_t start[4] = {hsize_t(step), 0, 0, 0};
    const hsize_t count[4] = {1, n, n, n};
    if (!space.valid() ||
        H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0)
        throw FileProblem("cannot select time step " + std::to_string(step) + " of " + name);
    return {std::move(dataset), std::move(space)};
}

void writeFloatStep(hid_t file, const std::string& name, int step, const GridF& grid)
{
    const hsize_t n = hsize_t(grid.nx());
    const StepSelection target = selectStep(file, name, step, n);
    const hsize_t count[4] = {1, n, n, n};
    Handle memory(H5Screate_simple(4, count, nullptr), H5Sclose);
    if (H5Dwrite(target.dataset.get(), H5T_NATIVE_FLOAT, memory.get(), target.space.get(),
                 H5P_DEFAULT, grid.values().data()) < 0)
        throw FileProblem("cannot write dataset " + name);
}

void writeChannelStep(hid_t file, const std::string& name, int step, const GridF& grid, hid_t half)
{
    const hsize_t n = hsize_t(grid.nx());
    const StepSelection target = selectStep(file, name, step, n);
    const hsize_t count[4] = {1, n, n, n};
    Handle memory(H5Screate_simple(4, count, nullptr), H5Sclose);
    // Rounded here (to nearest even, as the GPU texture is) rather than by HDF5's conversion,
    // so the file holds exactly what the renderer uploads.
    std::vector<uint16_t> bits(grid.values().size());
    for (size_t i = 0; i < bits.size(); ++i) bits[i] = floatToHalfBits(grid.values()[i]);
    if (H5Dwrite(target.dataset.get(), half, memory.get(), target.space.get(), H5P_DEFAULT,
                 bits.data()) < 0)
        throw FileProblem("cannot write dataset " + name);
}

// The stars whose columns a step stores, checked: the same stars by the same method on every
// level, each column the level's shape, nothing the reader would refuse.
struct StoredStars {
    std::vector<glm::dvec3> positions;
    std::string method;
};

StoredStars storedStarsToWrite(const NebulaVolume& volume, const NebulaFileMetadata& metadata)
{
    std::vector<glm::dvec3> starPositions;
    for (const StoredStarColumn& star : volume.finest().starColumns)
        starPositions.push_back(star.positionTex);
    const std::string starMethod =
        starPositions.empty() ? "" : volume.finest().starColumns.front().method;
    for (const glm::dvec3& p : starPositions)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(p[a]) || std::abs(p[a]) > kNebulaFileMaxStarCoordinate)
                throw FileProblem("a stored star at coordinate " + std::to_string(p[a]) +
                                  "; expected finite and within +-" +
                                  std::to_string(int(kNebulaFileMaxStarCoordinate)) +
                                  " cube edges");
    for (const VolumeLevel& level : volume.levels) {
        bool same = level.starColumns.size() == starPositions.size();
        for (size_t i = 0; same && i < starPositions.size(); ++i) {
            const StoredStarColumn& star = level.starColumns[i];
            const int n = level.resolution();
            same = star.positionTex == starPositions[i] && star.method == starMethod &&
                   !star.method.empty() && star.column.nx() == n && star.column.ny() == n &&
                   star.column.nz() == n;
        }
        if (!same)
            throw FileProblem("level " + std::to_string(level.resolution()) +
                              ": star columns must be of the same stars and method on every level, "
                              "each the level's shape");
    }
    for (const std::string& name : metadata.starNames)
        if (name.find_first_of("\r\n") != std::string::npos)
            throw FileProblem("star name '" + name +
                              "': names are stored one per line, without line breaks");
    // What the reader would refuse is not written: every column voxel finite and >= 0.
    for (const VolumeLevel& level : volume.levels)
        for (const StoredStarColumn& star : level.starColumns)
            for (float v : star.column.values())
                if (!std::isfinite(v) || v < 0.0f)
                    throw FileProblem("level " + std::to_string(level.resolution()) +
                                      ": a star column holds " + std::to_string(v) +
                                      "; expected finite values >= 0");
    if (int(starPositions.size()) > kNebulaFileMaxStoredStars)
        throw FileProblem("star columns of " + std::to_string(starPositions.size()) +
                          " stars; at most " + std::to_string(kNebulaFileMaxStoredStars) +
                          " are stored");
    if (!metadata.starNames.empty() && metadata.starNames.size() != starPositions.size())
        throw FileProblem("star names: " + std::to_string(metadata.starNames.size()) + " for " +
                          std::to_string(starPositions.size()) + " stored star(s)");
    return {starPositions, starMethod};
}

}  // namespace

void NebulaFileWriter::writeTimeStep(int step, const NebulaVolume& volume)
{
    const Hdf5Lock lock;
    State& s = *_state;
    if (s.committed || s.file < 0) throw s.failure("writeTimeStep after commit");
    if (step < 0 || step >= s.timeSteps)
        throw s.failure("time step " + std::to_string(step) + " outside 0.." +
                        std::to_string(s.timeSteps - 1));
    if (volume.levels.empty()) throw s.failure("no levels to write");
    StoredStars stored;
    try {
        stored = storedStarsToWrite(volume, s.metadata);
    } catch (const FileProblem& problem) {
        throw s.failure(problem.what());
    }
    const std::vector<glm::dvec3>& starPositions = stored.positions;
    const std::string& starMethod = stored.method;
    std::vector<int> resolutions;
    for (const VolumeLevel& level : volume.levels) {
        const int n = level.resolution();
        const bool cubic = level.density.ny() == n && level.density.nz() == n;
        auto sameShape = [&](const GridF& g) { return g.nx() == n && g.ny() == n && g.nz() == n; };
        if (!cubic || !sameShape(level.emission) || (level.hasOiii() && !sameShape(level.oiii)) ||
            level.hasOiii() != volume.levels.front().hasOiii())
            throw s.failure("level " + std::to_string(n) +
                            ": channels must be cubes of one size, oiii on every level or none");
        resolutions.push_back(n);
    }
    try {
        if (s.resolutions.empty()) {
            s.hasOiii = volume.finest().hasOiii();
            createLayout(s.file, s.metadata, s.timeSteps, volume, s.hasOiii);
            s.resolutions = resolutions;
            s.starPositions = starPositions;
            s.starMethod = starMethod;
        } else if (resolutions != s.resolutions || volume.finest().hasOiii() != s.hasOiii) {
            throw FileProblem("time step " + std::to_string(step) +
                              " has other levels or channels than the first");
        } else if (starPositions != s.starPositions || starMethod != s.starMethod) {
            throw FileProblem("time step " + std::to_string(step) +
                              " stores other stars' light than the first");
        }
        Handle half = halfType();
        for (const VolumeLevel& level : volume.levels) {
            const std::string group = "level_" + std::to_string(level.resolution()) + "/";
            for (int channel = 0; channel < (s.hasOiii ? 3 : 2); ++channel)
                writeChannelStep(s.file, group + kChannelNames[channel], step,
                                 channelGrid(level, channel), half.get());
            for (size_t star = 0; star < level.starColumns.size(); ++star)
                writeFloatStep(s.file, group + starColumnName(int(star)), step,
                               level.starColumns[star].column);
        }
    } catch (const FileProblem& problem) {
        throw s.failure(problem.what());
    }
    s.written[size_t(step)] = true;
}

void NebulaFileWriter::commit()
{
    const Hdf5Lock lock;
    State& s = *_state;
    if (s.committed) return;
    for (int t = 0; t < s.timeSteps; ++t)
        if (!s.written[size_t(t)])
            throw s.failure("time step " + std::to_string(t) + " was never written");
    const bool flushed = H5Fflush(s.file, H5F_SCOPE_GLOBAL) >= 0;
    const bool closed = H5Fclose(s.file) >= 0;
    s.file = -1;
    if (!flushed || !closed) throw s.failure("cannot flush the file");
    if (std::rename(s.tmp.c_str(), s.path.c_str()) != 0)
        throw s.failure(std::string("cannot rename into place: ") + std::strerror(errno));
    s.committed = true;
}

void writeNebulaFile(const std::string& path, const NebulaVolume& volume,
                     const NebulaFileMetadata& metadata)
{
    if (volume.levels.empty()) throw std::runtime_error(path + ": no levels to write");
    NebulaFileWriter writer(path, metadata, 1);
    writer.writeTimeStep(0, volume);
    writer.commit();
}

void writeNebulaFile(const std::string& path, const NebulaVolume& volume,
                     const std::string& creator, const std::string& provenance)
{
    NebulaFileMetadata metadata;
    metadata.creator = creator;
    metadata.description = provenance;
    writeNebulaFile(path, volume, metadata);
}

}  // namespace nebula
