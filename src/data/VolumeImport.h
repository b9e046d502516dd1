#pragma once
// Scalar volumes from simulation data, before `nebula prep` turns them into a nebula file: what
// the raw and HDF5 readers (RawVolumeReader.h, Hdf5VolumeReader.h) share. Every problem with
// the input is a VolumeImportError whose message names the file, the dataset and the field,
// so the user knows what to fix; no input, however hostile, crashes a reader.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "data/Grid3.h"

namespace nebula {

class VolumeImportError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Larger volumes are certainly a mistake (wrong dims, wrong file) on the machines we target.
constexpr int64_t kImportMaxAxis = 1024;
constexpr int64_t kImportMaxVoxels = int64_t(1) << 31;

// Throws unless every axis is in 1..kImportMaxAxis and the voxel count <= kImportMaxVoxels.
// `where` names the file (and dataset) in the message.
void checkImportDims(const std::string& where, int64_t nx, int64_t ny, int64_t nz);

// What to do with a negative voxel (a density or emissivity cannot be negative; simulation
// codes produce tiny ones from round-off).
enum class NegativeValues { Reject, Clamp };

// Rejects NaN and infinity always, negative values unless `negatives` is Clamp (then they become
// 0). `where` names the file, dataset and field: "cloud.h5:/rho (density)". Returns the number
// of voxels clamped.
size_t checkImportValues(GridF& grid, const std::string& where, NegativeValues negatives);

}  // namespace nebula
