#pragma once
// A dense 3D scalar grid, x fastest (the layout glTexImage3D expects).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nebula {

template <class T>
class Grid3 {
public:
    Grid3() = default;
    Grid3(int nx, int ny, int nz, T value = T{})
        : _nx(nx), _ny(ny), _nz(nz), _values(size_t(nx) * ny * nz, value)
    {
    }

    int nx() const { return _nx; }
    int ny() const { return _ny; }
    int nz() const { return _nz; }
    size_t voxelCount() const { return _values.size(); }
    bool empty() const { return _values.empty(); }

    size_t index(int x, int y, int z) const { return (size_t(z) * _ny + y) * _nx + x; }
    T& at(int x, int y, int z) { return _values[index(x, y, z)]; }
    const T& at(int x, int y, int z) const { return _values[index(x, y, z)]; }

    std::vector<T>& values() { return _values; }
    const std::vector<T>& values() const { return _values; }

private:
    int _nx = 0, _ny = 0, _nz = 0;
    std::vector<T> _values;
};

using GridF = Grid3<float>;

// OpenGL GL_LINEAR + GL_CLAMP_TO_EDGE semantics: uvw in [0,1]^3, voxel centres at (i+0.5)/n.
float sampleTrilinear(const GridF& grid, double u, double v, double w);

// Averages 2x2x2 blocks (box filter); each dimension must be even.
GridF downsample2x(const GridF& grid);

// Rounds every value to the nearest IEEE half (round to nearest even), as stored in a 16-bit
// float texture, so a CPU reference sees the very values the GPU samples.
void quantizeToHalf(GridF& grid);
uint16_t floatToHalfBits(float value);
float halfBitsToFloat(uint16_t bits);

}  // namespace nebula
