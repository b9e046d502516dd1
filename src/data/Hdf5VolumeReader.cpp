#include "data/Hdf5VolumeReader.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "data/Hdf5Handle.h"
#include "data/Hdf5StorageCheck.h"
#include "data/InputFile.h"
#include "data/NebulaFile.h"

namespace nebula {

namespace {

// A listing long enough to find a dataset by eye, short enough for one error message.
constexpr size_t kMaxListed = 30;

std::string typeName(hid_t type)
{
    const size_t bits = H5Tget_size(type) * 8;
    switch (H5Tget_class(type)) {
        case H5T_INTEGER:
            return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
        case H5T_FLOAT:
            return "float" + std::to_string(bits);
        case H5T_STRING:
            return "string";
        case H5T_COMPOUND:
            return "compound";
        case H5T_ENUM:
            return "enum";
        case H5T_ARRAY:
            return "array";
        case H5T_VLEN:
            return "variable-length";
        case H5T_OPAQUE:
            return "opaque";
        case H5T_BITFIELD:
            return "bitfield";
        case H5T_REFERENCE:
            return "reference";
        default:
            return "unknown type";
    }
}

Hdf5Handle openFile(const std::string& file)
{
    silenceHdf5Errors();
    if (const std::string special = nonRegularFileProblem(file); !special.empty())
        throw VolumeImportError(file + ": cannot open: " + special);
    if (!looksLikeHdf5(file)) {
        std::ifstream probe(file, std::ios::binary);
        throw VolumeImportError(
            file + (probe ? ": not an HDF5 file (no HDF5 signature)" : ": cannot open"));
    }
    Hdf5Handle handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!handle.valid())
        throw VolumeImportError(file + ": cannot open as HDF5 (truncated or corrupt?)");
    return handle;
}

std::string absolute(const std::string& dataset)
{
    return !dataset.empty() && dataset[0] == '/' ? dataset : "/" + dataset;
}

std::string listing(const std::vector<Hdf5DatasetSummary>& datasets)
{
    if (datasets.empty()) return "the file has no datasets";
    std::string text = "the file has: ";
    for (size_t i = 0; i < datasets.size() && i < kMaxListed; ++i)
        text += (i ? ", " : "") + datasets[i].describe();
    if (datasets.size() > kMaxListed)
        text += ", and " + std::to_string(datasets.size() - kMaxListed) + " more";
    return text;
}

// True when every link along `path` exists (H5Lexists needs the intermediate ones to).
bool linkPathExists(hid_t file, const std::string& path)
{
    size_t from = 1;
    while (from <= path.size()) {
        size_t slash = path.find('/', from);
        if (slash == std::string::npos) slash = path.size();
        if (slash > from && H5Lexists(file, path.substr(0, slash).c_str(), H5P_DEFAULT) <= 0)
            return false;
        from = slash + 1;
    }
    return path.size() > 1;
}

// Opens the dataset, or throws naming it and listing what the file holds.
Hdf5Handle openDataset(hid_t file, const std::string& fileName, const std::string& dataset)
{
    const std::string path = absolute(dataset);
    if (!linkPathExists(file, path))
        throw VolumeImportError(fileName + ": no dataset '" + path + "'; " +
                                listing(listHdf5Datasets(fileName)));
    Hdf5Handle object(H5Oopen(file, path.c_str(), H5P_DEFAULT), H5Oclose);
    if (!object.valid() || H5Iget_type(object.get()) != H5I_DATASET)
        throw VolumeImportError(fileName + ":" + path + ": not a dataset (a group?); " +
                                listing(listHdf5Datasets(fileName)));
    return Hdf5Handle(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
}

struct DatasetShape {
    std::vector<uint64_t> dims;
    std::string type;
    bool numeric = false;
};

DatasetShape shapeOf(hid_t dataset)
{
    DatasetShape shape;
    Hdf5Handle type(H5Dget_type(dataset), H5Tclose);
    Hdf5Handle space(H5Dget_space(dataset), H5Sclose);
    if (!type.valid() || !space.valid()) return shape;
    shape.type = typeName(type.get());
    const H5T_class_t typeClass = H5Tget_class(type.get());
    shape.numeric = typeClass == H5T_INTEGER || typeClass == H5T_FLOAT;
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank > 0 && rank <= H5S_MAX_RANK) {
        std::vector<hsize_t> dims(size_t(rank), 0);
        H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
        shape.dims.assign(dims.begin(), dims.end());
    }
    return shape;
}

Hdf5VolumeShape volumeShape(const std::string& where, const DatasetShape& shape)
{
    const std::vector<uint64_t>& d = shape.dims;
    if (!shape.numeric)
        throw VolumeImportError(where + ": type " + shape.type +
                                "; expected an integer or floating-point dataset");
    if (d.size() != 3 && d.size() != 4) {
        std::string dims;
        for (uint64_t n : d) dims += "[" + std::to_string(n) + "]";
        throw VolumeImportError(where + ": " + std::to_string(d.size()) + " dimensions " +
                                (dims.empty() ? "(a scalar)" : dims) +
                                "; expected 3 [z][y][x] or 4 [t][z][y][x]");
    }
    const size_t o = d.size() - 3;
    Hdf5VolumeShape result;
    result.hasTimeAxis = o == 1;
    // Clamped before narrowing so a hostile 2^40 stays huge (and is rejected) instead of wrapping.
    auto narrow = [](uint64_t n) { return int64_t(std::min<uint64_t>(n, uint64_t(1) << 40)); };
    checkImportDims(where, narrow(d[o + 2]), narrow(d[o + 1]), narrow(d[o]));
    if (result.hasTimeAxis && (d[0] < 1 || d[0] > uint64_t(kNebulaFileMaxTimeSteps)))
        throw VolumeImportError(where + ": " + std::to_string(d[0]) + " time steps, expected 1.." +
                                std::to_string(kNebulaFileMaxTimeSteps));
    result.timeSteps = result.hasTimeAxis ? int(d[0]) : 1;
    result.nx = int(d[o + 2]);
    result.ny = int(d[o + 1]);
    result.nz = int(d[o]);
    return result;
}

herr_t collectDataset(hid_t group, const char* name, const H5L_info_t*, void* data)
{
    auto& out = *static_cast<std::vector<Hdf5DatasetSummary>*>(data);
    Hdf5Handle object(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
    // Dangling soft or external links are skipped, not fatal: we only list.
    if (!object.valid() || H5Iget_type(object.get()) != H5I_DATASET) return 0;
    const DatasetShape shape = shapeOf(object.get());
    out.push_back({absolute(name), shape.dims, shape.type, shape.numeric});
    return 0;
}

}  // namespace

std::string Hdf5DatasetSummary::describe() const
{
    std::string text = path + " ";
    for (uint64_t n : dims) text += "[" + std::to_string(n) + "]";
    return text + (dims.empty() ? "" : " ") + type;
}

std::vector<Hdf5DatasetSummary> listHdf5Datasets(const std::string& file)
{
    const Hdf5Lock lock;
    const Hdf5Handle handle = openFile(file);
    std::vector<Hdf5DatasetSummary> datasets;
    H5Lvisit(handle.get(), H5_INDEX_NAME, H5_ITER_INC, collectDataset, &datasets);
    return datasets;
}

Hdf5VolumeShape inspectHdf5Volume(const std::string& file, const std::string& dataset)
{
    const Hdf5Lock lock;
    const Hdf5Handle handle = openFile(file);
    const Hdf5Handle data = openDataset(handle.get(), file, dataset);
    const std::string where = file + ":" + absolute(dataset);
    if (!data.valid()) throw VolumeImportError(where + ": cannot open the dataset");
    return volumeShape(where, shapeOf(data.get()));
}

std::string findOnlyHdf5Volume(const std::string& file)
{
    const std::vector<Hdf5DatasetSummary> all = listHdf5Datasets(file);
    std::vector<Hdf5DatasetSummary> volumes;
    for (const Hdf5DatasetSummary& d : all) {
        try {
            volumeShape(file, {d.dims, d.type, d.numeric});
            volumes.push_back(d);
        } catch (const VolumeImportError&) {
        }
    }
    if (volumes.size() == 1) return volumes.front().path;
    throw VolumeImportError(
        file + ": " +
        (volumes.empty()
             ? std::string("no 3D or 4D numeric dataset; ") + listing(all)
             : "several volume datasets, name one with --dataset; " + listing(volumes)));
}

GridF readHdf5Volume(const std::string& file, const std::string& dataset, int timeStep)
{
    const Hdf5Lock lock;
    const Hdf5Handle handle = openFile(file);
    const Hdf5Handle data = openDataset(handle.get(), file, dataset);
    const std::string where = file + ":" + absolute(dataset);
    if (!data.valid()) throw VolumeImportError(where + ": cannot open the dataset");
    const Hdf5VolumeShape shape = volumeShape(where, shapeOf(data.get()));
    if (timeStep < 0 || timeStep >= shape.timeSteps)
        throw VolumeImportError(where + ": time step " + std::to_string(timeStep) +
                                " does not exist; the dataset has " +
                                std::to_string(shape.timeSteps) + " (0.." +
                                std::to_string(shape.timeSteps - 1) + ")");
    Hdf5Handle space(H5Dget_space(data.get()), H5Sclose);
    const int rank = shape.hasTimeAxis ? 4 : 3;
    const hsize_t start[4] = {hsize_t(timeStep), 0, 0, 0};
    const hsize_t count4[4] = {1, hsize_t(shape.nz), hsize_t(shape.ny), hsize_t(shape.nx)};
    const hsize_t* count = shape.hasTimeAxis ? count4 : count4 + 1;
    const hsize_t* first = shape.hasTimeAxis ? start : start + 1;
    if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, first, nullptr, count, nullptr) < 0)
        throw VolumeImportError(where + ": cannot select time step " + std::to_string(timeStep));
    if (const std::string problem = hdf5StorageProblem(data.get(), rank, first, count);
        !problem.empty())
        throw VolumeImportError(where + ": " + problem);
    Hdf5Handle memory(H5Screate_simple(rank, count, nullptr), H5Sclose);
    GridF grid(shape.nx, shape.ny, shape.nz);
    if (H5Dread(data.get(), H5T_NATIVE_FLOAT, memory.get(), space.get(), H5P_DEFAULT,
                grid.values().data()) < 0)
        throw VolumeImportError(where +
                                ": cannot read the values (truncated or corrupt file, or "
                                "a compression filter this HDF5 library lacks?)");
    return grid;
}

}  // namespace nebula
