#pragma once
// A scalar volume from one dataset of an HDF5 file (as simulation codes write them): 3D
// [z][y][x], or 4D [t][z][y][x] with a leading time axis, of any integer or floating-point type
// (converted to float by HDF5). Axis order is HDF5's (C order): the last axis varies fastest
// and is our x. Errors are VolumeImportError naming the file and the dataset; a missing
// dataset's message lists the datasets the file does have.

#include <cstdint>
#include <string>
#include <vector>

#include "data/Grid3.h"
#include "data/VolumeImport.h"

namespace nebula {

struct Hdf5DatasetSummary {
    std::string path;              // absolute: "/fields/rho"
    std::vector<uint64_t> dims;    // HDF5 order, slowest first
    std::string type;              // "float32", "int16", "string", ...
    bool numeric = false;          // integer or floating point: readable as a volume
    std::string describe() const;  // "/fields/rho [64][64][64] float32"
};

// Every dataset in the file (following groups), in name order. Throws if the file is no HDF5.
std::vector<Hdf5DatasetSummary> listHdf5Datasets(const std::string& file);

struct Hdf5VolumeShape {
    int timeSteps = 1;         // dims[0] of a 4D dataset, 1 for a 3D one
    bool hasTimeAxis = false;  // 4D
    int nx = 0, ny = 0, nz = 0;
};

// The shape of a usable volume dataset; throws VolumeImportError when it is missing, not
// numeric, not 3D/4D, or of absurd size (see checkImportDims).
Hdf5VolumeShape inspectHdf5Volume(const std::string& file, const std::string& dataset);

// The single 3D or 4D numeric dataset in the file (what to read when the user named none);
// throws, listing the candidates, when there are none or several.
std::string findOnlyHdf5Volume(const std::string& file);

// Reads time step `timeStep` (0 for a 3D dataset) as floats. Values are not checked here
// (see checkImportValues).
GridF readHdf5Volume(const std::string& file, const std::string& dataset, int timeStep = 0);

}  // namespace nebula
