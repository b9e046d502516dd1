#include "data/VolumeImport.h"

#include <cmath>
#include <sstream>

#include "data/MemoryBudget.h"

namespace nebula {

void checkImportDims(const std::string& where, int64_t nx, int64_t ny, int64_t nz)
{
    const int64_t dims[3] = {nx, ny, nz};
    const char* const axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 1 || dims[a] > kImportMaxAxis)
            throw VolumeImportError(where + ": " + axes[a] + " size " + std::to_string(dims[a]) +
                                    " is outside 1.." + std::to_string(kImportMaxAxis));
    // Each factor is <= 1024, so the product cannot overflow.
    if (nx * ny * nz > kImportMaxVoxels)
        throw VolumeImportError(where + ": " + std::to_string(nx * ny * nz) +
                                " voxels is more than " + std::to_string(kImportMaxVoxels));
    // The input is held as float, with the prepared cube and its filters beside it: refuse
    // what cannot fit before anything is allocated. 4 bytes a voxel for the input alone, the
    // least it takes.
    const std::string problem =
        memoryBudgetProblem(std::uint64_t(nx * ny * nz) * 4, where + ": a " + std::to_string(nx) +
                                                                 "x" + std::to_string(ny) + "x" +
                                                                 std::to_string(nz) + " volume");
    if (!problem.empty()) throw VolumeImportError(problem);
}

size_t checkImportValues(GridF& grid, const std::string& where, NegativeValues negatives)
{
    size_t clamped = 0;
    std::vector<float>& values = grid.values();
    for (size_t i = 0; i < values.size(); ++i) {
        const float v = values[i];
        if (std::isfinite(v) && v >= 0.0f) continue;
        if (std::isfinite(v) && negatives == NegativeValues::Clamp) {
            values[i] = 0.0f;
            ++clamped;
            continue;
        }
        const size_t nx = size_t(grid.nx()), ny = size_t(grid.ny());
        std::ostringstream message;
        message << where << ": voxel (x " << i % nx << ", y " << (i / nx) % ny << ", z "
                << i / (nx * ny) << ") is " << v << "; expected a finite value >= 0"
                << (std::isfinite(v) ? " (--negative clamp sets negative values to 0)" : "");
        throw VolumeImportError(message.str());
    }
    return clamped;
}

}  // namespace nebula
