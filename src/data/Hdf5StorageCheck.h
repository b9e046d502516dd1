#pragma once
// Before H5Dread of a user's dataset: the storage HDF5 will read from is as large as the shape
// says. Debian's libhdf5 1.10.8 trusts a file's layout: a chunk declared larger than the bytes
// stored for it (an unfiltered 1x16x16x66 chunk of 2-byte floats holding 8192 bytes) makes
// H5Dread copy past its own chunk buffer (a heap overflow, found by fuzzing:
// tests/fuzz/regressions/nebula_file/chunk-larger-than-its-stored-bytes.h5); a compact or
// contiguous dataset smaller than its shape likewise. So each chunk the selection touches must be
// written and, unfiltered, exactly its shape's size; filtered chunks at most the file's size;
// compact and contiguous storage exactly the dataset's size.

#include <hdf5.h>

#include <string>

namespace nebula {

// Empty when the storage is sound for a read of the hyperslab start/count (rank dimensions of
// the dataset's dataspace); otherwise what is wrong, for a message after the dataset's name.
std::string hdf5StorageProblem(hid_t dataset, int rank, const hsize_t* start, const hsize_t* count);

}  // namespace nebula
