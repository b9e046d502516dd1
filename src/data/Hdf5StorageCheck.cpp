#include "data/Hdf5StorageCheck.h"

#include <string>
#include <vector>

namespace nebula {

namespace {

// More chunk lookups than this for one read is a layout nobody writes for volumes (1^3 chunks
// of a 512^3 grid would be 1.3e8); refused rather than spending minutes on it.
constexpr hsize_t kMaxChunksPerRead = 1u << 20;

struct Id {
    hid_t id;
    herr_t (*close)(hid_t);
    ~Id()
    {
        if (id >= 0) close(id);
    }
};

// "1x16x16x66" for a shape, "0, 16, 0, 0" for a position.
std::string shapeText(const hsize_t* v, int rank, const char* separator = "x")
{
    std::string s;
    for (int i = 0; i < rank; ++i) s += (i ? separator : "") + std::to_string(v[i]);
    return s;
}

}  // namespace

std::string hdf5StorageProblem(hid_t dataset, int rank, const hsize_t* start, const hsize_t* count)
{
    if (rank < 1 || rank > 8) return "unexpected rank " + std::to_string(rank);
    const Id type{H5Dget_type(dataset), H5Tclose};
    const Id plist{H5Dget_create_plist(dataset), H5Pclose};
    const Id space{H5Dget_space(dataset), H5Sclose};
    if (type.id < 0 || plist.id < 0 || space.id < 0) return "cannot read its layout";
    const size_t elementBytes = H5Tget_size(type.id);
    hsize_t dims[8] = {0};
    if (elementBytes == 0 || H5Sget_simple_extent_dims(space.id, dims, nullptr) != rank)
        return "cannot read its layout";
    hsize_t fileSize = 0;
    const Id file{H5Iget_file_id(dataset), H5Fclose};
    if (file.id < 0 || H5Fget_filesize(file.id, &fileSize) < 0)
        return "cannot read its file's size";

    const H5D_layout_t layout = H5Pget_layout(plist.id);
    if (layout == H5D_COMPACT || layout == H5D_CONTIGUOUS) {
        // The whole dataset in one block (unfiltered): exactly its shape's bytes.
        long double need = elementBytes;
        for (int i = 0; i < rank; ++i) need *= dims[i];
        const hsize_t stored = H5Dget_storage_size(dataset);
        if ((long double)stored != need)
            return std::string(layout == H5D_COMPACT ? "compact" : "contiguous") + " storage of " +
                   std::to_string(stored) + " bytes for a " + shapeText(dims, rank) +
                   " dataset of " + std::to_string(elementBytes) +
                   "-byte values (corrupt or truncated file?)";
        return "";
    }
    if (layout != H5D_CHUNKED) return "an unknown storage layout (virtual datasets are not read)";
    hsize_t chunk[8] = {0};
    if (H5Pget_chunk(plist.id, rank, chunk) != rank) return "cannot read its chunk shape";
    hsize_t lookups = 1;
    long double chunkBytes = elementBytes;
    for (int i = 0; i < rank; ++i) {
        if (chunk[i] == 0) return "a chunk shape with a zero";
        const hsize_t first = start[i] / chunk[i], last = (start[i] + count[i] - 1) / chunk[i];
        lookups *= last - first + 1;
        if (lookups > kMaxChunksPerRead)
            return "chunks of " + shapeText(chunk, rank) + ": more than " +
                   std::to_string(kMaxChunksPerRead) + " of them for one read (rechunk the file)";
        chunkBytes *= chunk[i];
    }
    const bool filtered = H5Pget_nfilters(plist.id) > 0;
    // Every chunk the read touches, by its first element.
    std::vector<hsize_t> at(static_cast<size_t>(rank));
    for (int i = 0; i < rank; ++i) at[size_t(i)] = start[i] / chunk[i] * chunk[i];
    for (;;) {
        unsigned filterMask = 0;
        haddr_t address = HADDR_UNDEF;
        hsize_t size = 0;
        if (H5Dget_chunk_info_by_coord(dataset, at.data(), &filterMask, &address, &size) < 0)
            return "cannot read its chunk index (corrupt file?)";
        const std::string where = "the chunk at [" + shapeText(at.data(), rank, ", ") + "]";
        if (address == HADDR_UNDEF || size == 0)
            return where + " was never written (an incomplete file?)";
        if (!filtered && (long double)size != chunkBytes)
            return where + " stores " + std::to_string(size) + " bytes, its " +
                   shapeText(chunk, rank) + " shape needs " +
                   std::to_string((unsigned long long)chunkBytes) + " (corrupt file?)";
        if (size > fileSize)
            return where + " declares " + std::to_string(size) + " bytes in a file of " +
                   std::to_string(fileSize) + " (corrupt file?)";
        int i = rank - 1;
        for (; i >= 0; --i) {
            at[size_t(i)] += chunk[i];
            if (at[size_t(i)] < start[i] + count[i]) break;
            at[size_t(i)] = start[i] / chunk[i] * chunk[i];
        }
        if (i < 0) break;
    }
    return "";
}

}  // namespace nebula
