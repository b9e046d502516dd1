#include "data/VolumePrep.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "data/Noise.h"
#include "data/ParallelFor.h"

namespace nebula {

namespace {

bool isPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

void require(bool ok, const std::string& what)
{
    if (!ok) throw std::invalid_argument(what);
}

// One output axis of the resampling: the two input samples and the weight of the second, or
// `inside` false where the output voxel centre lies in the zero padding.
struct Tap {
    int i0 = 0, i1 = 0;
    float f = 0.0f;
    bool inside = false;
};

std::vector<Tap> axisTaps(int inputSize, int longest, int n)
{
    std::vector<Tap> taps(static_cast<size_t>(n));
    const double offset = 0.5 * (longest - inputSize);  // padding before the data, input voxels
    for (int i = 0; i < n; ++i) {
        // Output voxel centre in input voxel units (input voxel k has its centre at k + 0.5).
        const double X = (i + 0.5) / n * longest - offset;
        Tap& t = taps[size_t(i)];
        t.inside = X >= 0.0 && X <= inputSize;
        const double s = std::clamp(X - 0.5, 0.0, double(inputSize - 1));  // GL clamp to edge
        t.i0 = int(std::floor(s));
        t.i1 = std::min(t.i0 + 1, inputSize - 1);
        t.f = float(s - t.i0);
    }
    return taps;
}

// Mirrors index i into [0, n): ... 1 0 | 0 1 ... n-1 | n-1 n-2 ..., for any i.
int reflect(int i, int n)
{
    const int period = 2 * n;
    int m = i % period;
    if (m < 0) m += period;
    return m < n ? m : period - 1 - m;
}

// Filters every line of the grid along one axis (0 x, 1 y, 2 z) with `kernel` (odd length).
void convolveAxis(GridF& grid, int axis, const std::vector<float>& kernel)
{
    const int dims[3] = {grid.nx(), grid.ny(), grid.nz()};
    const int n = dims[axis];
    const int radius = int(kernel.size() / 2);
    const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(dims[0]) : size_t(dims[0]) * dims[1];
    // The two axes other than `axis` enumerate the lines; the outer one is split across threads.
    const int a = axis == 2 ? 1 : 2, b = axis == 0 ? 1 : 0;
    std::vector<float>& values = grid.values();
    parallelForEach(dims[a], [&](int ia) {
        std::vector<float> line(static_cast<size_t>(n)), out(static_cast<size_t>(n));
        for (int ib = 0; ib < dims[b]; ++ib) {
            int start[3] = {0, 0, 0};
            start[a] = ia;
            start[b] = ib;
            const size_t base = grid.index(start[0], start[1], start[2]);
            for (int i = 0; i < n; ++i) line[size_t(i)] = values[base + size_t(i) * stride];
            for (int i = 0; i < n; ++i) {
                double sum = 0.0;
                // The mirror is needed only within `radius` of a border.
                if (i >= radius && i + radius < n) {
                    for (int k = -radius; k <= radius; ++k)
                        sum += double(kernel[size_t(k + radius)]) * line[size_t(i + k)];
                } else {
                    for (int k = -radius; k <= radius; ++k)
                        sum += double(kernel[size_t(k + radius)]) * line[size_t(reflect(i + k, n))];
                }
                out[size_t(i)] = float(sum);
            }
            for (int i = 0; i < n; ++i) values[base + size_t(i) * stride] = out[size_t(i)];
        }
    });
}

std::array<double, 3> starInCube(const PrepParams& params, const CubePlacement& box)
{
    std::array<double, 3> p;
    for (int a = 0; a < 3; ++a) p[a] = box.lo[a] + params.star[a] * (box.hi[a] - box.lo[a]);
    return p;
}

double distance(int x, int y, int z, int n, const std::array<double, 3>& star)
{
    const double dx = (x + 0.5) / n - star[0], dy = (y + 0.5) / n - star[1],
                 dz = (z + 0.5) / n - star[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void scale(GridF& grid, double factor)
{
    for (float& v : grid.values()) v = float(v * factor);
}

// The factor that normalises `grid` as asked; 1 when it has no positive voxel.
double normalisationFactor(const GridF& grid, const PrepParams& params)
{
    if (params.normalization == Normalization::None) return 1.0;
    const float reference = params.normalization == Normalization::Max
                                ? *std::max_element(grid.values().begin(), grid.values().end())
                                : percentileOfPositive(grid, params.percentile);
    return reference > 0.0f ? 1.0 / reference : 1.0;
}

}  // namespace

int defaultPrepResolution(int nx, int ny, int nz)
{
    const int longest = std::max({nx, ny, nz});
    int n = 16;
    while (n < longest && n < 256) n *= 2;
    return n;
}

void checkPrepParams(const PrepParams& p)
{
    require(p.resolution == 0 ||
                (isPowerOfTwo(p.resolution) && p.resolution >= 16 && p.resolution <= 512),
            "resolution must be a power of two in 16..512, got " + std::to_string(p.resolution));
    // Each check is written so that NaN fails it too.
    require(p.lowpassSigma >= 0.0 && p.lowpassSigma <= 64.0,
            "low-pass sigma must be in 0..64 voxels, got " + std::to_string(p.lowpassSigma));
    require(p.percentile > 0.0 && p.percentile <= 100.0,
            "percentile must be in (0, 100], got " + std::to_string(p.percentile));
    require(p.edgeFade >= 0.0 && p.edgeFade < 0.5,
            "edge fade must be in [0, 0.5), got " + std::to_string(p.edgeFade));
    for (double s : p.star)
        require(s >= 0.0 && s <= 1.0,
                "star position must be fractions in 0..1 of the input's extent, got " +
                    std::to_string(s));
    require(p.ionizedRadius >= 0.0 && p.ionizedRadius <= 2.0,
            "ionised radius must be in 0..2 cube edges, got " + std::to_string(p.ionizedRadius));
    require(!p.oiii || (p.oiiiRadius > 0.0 && p.oiiiRadius <= 2.0),
            "[OIII] radius must be in (0, 2] cube edges, got " + std::to_string(p.oiiiRadius));
}

CubePlacement placeInCube(int nx, int ny, int nz)
{
    const int dims[3] = {nx, ny, nz};
    const double longest = std::max({nx, ny, nz});
    CubePlacement box;
    for (int a = 0; a < 3; ++a) {
        box.lo[a] = 0.5 - 0.5 * dims[a] / longest;
        box.hi[a] = 0.5 + 0.5 * dims[a] / longest;
    }
    return box;
}

GridF resampleToCube(const GridF& input, int n)
{
    const int longest = std::max({input.nx(), input.ny(), input.nz()});
    const std::vector<Tap> tx = axisTaps(input.nx(), longest, n);
    const std::vector<Tap> ty = axisTaps(input.ny(), longest, n);
    const std::vector<Tap> tz = axisTaps(input.nz(), longest, n);
    GridF out(n, n, n);
    parallelForEach(n, [&](int z) {
        const Tap& c = tz[size_t(z)];
        if (!c.inside) return;
        for (int y = 0; y < n; ++y) {
            const Tap& b = ty[size_t(y)];
            if (!b.inside) continue;
            for (int x = 0; x < n; ++x) {
                const Tap& a = tx[size_t(x)];
                if (!a.inside) continue;
                auto lerpX = [&](int iy, int iz) {
                    return (1.0f - a.f) * input.at(a.i0, iy, iz) + a.f * input.at(a.i1, iy, iz);
                };
                const float y0 = (1.0f - b.f) * lerpX(b.i0, c.i0) + b.f * lerpX(b.i1, c.i0);
                const float y1 = (1.0f - b.f) * lerpX(b.i0, c.i1) + b.f * lerpX(b.i1, c.i1);
                out.at(x, y, z) = (1.0f - c.f) * y0 + c.f * y1;
            }
        }
    });
    return out;
}

void gaussianLowpass(GridF& grid, double sigma)
{
    if (!(sigma > 0.0) || grid.empty()) return;
    const int radius = std::max(1, int(std::ceil(3.0 * sigma)));
    std::vector<float> kernel(size_t(2 * radius + 1));
    double sum = 0.0;
    for (int k = -radius; k <= radius; ++k) sum += std::exp(-0.5 * k * k / (sigma * sigma));
    for (int k = -radius; k <= radius; ++k)
        kernel[size_t(k + radius)] = float(std::exp(-0.5 * k * k / (sigma * sigma)) / sum);
    for (int axis = 0; axis < 3; ++axis) convolveAxis(grid, axis, kernel);
}

float percentileOfPositive(const GridF& grid, double p)
{
    std::vector<float> positive;
    for (float v : grid.values())
        if (v > 0.0f) positive.push_back(v);
    if (positive.empty()) return 0.0f;
    // Nearest rank: the smallest value with at least p% of the values at or below it.
    const size_t rank = size_t(std::ceil(p / 100.0 * double(positive.size())));
    const size_t k = std::min(positive.size() - 1, rank > 0 ? rank - 1 : 0);
    std::nth_element(positive.begin(), positive.begin() + std::ptrdiff_t(k), positive.end());
    return positive[k];
}

void applyEdgeFade(GridF& grid, const CubePlacement& box, double edgeFade)
{
    // Without a fade, only the padding (already 0) lies outside the box: nothing to do.
    if (edgeFade <= 0.0) return;
    const int dims[3] = {grid.nx(), grid.ny(), grid.nz()};
    // Per axis, the weight of each voxel layer: 0 on the box's outermost layer (and outside
    // it), rising by smoothstep over edgeFade x n voxels.
    std::vector<double> weight[3];
    for (int a = 0; a < 3; ++a) {
        const int n = dims[a];
        const double width = edgeFade * n;
        weight[a].resize(size_t(n));
        for (int i = 0; i < n; ++i) {
            const double centre = i + 0.5;
            const double inside = std::min(centre - box.lo[a] * n, box.hi[a] * n - centre) - 0.5;
            weight[a][size_t(i)] = inside < 0.0 ? 0.0 : smoothstep(0.0, width, inside);
        }
    }
    for (int z = 0; z < dims[2]; ++z)
        for (int y = 0; y < dims[1]; ++y)
            for (int x = 0; x < dims[0]; ++x)
                grid.at(x, y, z) = float(grid.at(x, y, z) * weight[0][size_t(x)] *
                                         weight[1][size_t(y)] * weight[2][size_t(z)]);
}

GridF emissionFromDensity(const GridF& density, const std::array<double, 3>& star,
                          double ionizedRadius)
{
    const int n = density.nx();
    GridF e(density.nx(), density.ny(), density.nz());
    parallelForEach(density.nz(), [&](int z) {
        for (int y = 0; y < density.ny(); ++y)
            for (int x = 0; x < density.nx(); ++x) {
                const double rho = density.at(x, y, z);
                e.at(x, y, z) =
                    float(rho * rho * ionizedFraction(distance(x, y, z, n, star), ionizedRadius));
            }
    });
    return e;
}

GridF oiiiFromEmission(const GridF& emission, const std::array<double, 3>& star, double oiiiRadius)
{
    const int n = emission.nx();
    GridF o(emission.nx(), emission.ny(), emission.nz());
    parallelForEach(emission.nz(), [&](int z) {
        for (int y = 0; y < emission.ny(); ++y)
            for (int x = 0; x < emission.nx(); ++x)
                o.at(x, y, z) = float(emission.at(x, y, z) *
                                      oiiiWeight(distance(x, y, z, n, star), oiiiRadius));
    });
    return o;
}

NebulaVolume prepareVolume(PrepInput input, const PrepParams& params, const PrepProgress& progress,
                           PrepReport* reportOut)
{
    checkPrepParams(params);
    GridF& rho = input.density;
    require(!rho.empty(), "the density volume is empty");
    const bool haveEmission = !input.emission.empty();
    require(!haveEmission || (input.emission.nx() == rho.nx() && input.emission.ny() == rho.ny() &&
                              input.emission.nz() == rho.nz()),
            "the emission volume must have the density's dims");
    PrepReport report;
    const int n =
        params.resolution ? params.resolution : defaultPrepResolution(rho.nx(), rho.ny(), rho.nz());
    report.resolution = n;
    report.emissionDerived = !haveEmission;
    const int total = 7;
    int done = 0;
    auto step = [&](const char* name) {
        if (progress) progress(name, done, total);
        ++done;
    };

    step("anti-alias");
    const double inputPerOutput = double(std::max({rho.nx(), rho.ny(), rho.nz()})) / n;
    if (params.antiAlias && inputPerOutput > 1.0) {
        report.antiAliasSigma = 0.5 * inputPerOutput;
        gaussianLowpass(rho, report.antiAliasSigma);
        if (haveEmission) gaussianLowpass(input.emission, report.antiAliasSigma);
    }

    step("resample");
    const CubePlacement box = placeInCube(rho.nx(), rho.ny(), rho.nz());
    VolumeLevel level;
    level.density = resampleToCube(rho, n);
    rho = GridF();  // the input can be the largest thing in memory: drop it early
    if (haveEmission) {
        level.emission = resampleToCube(input.emission, n);
        input.emission = GridF();
    }

    step("low-pass");
    gaussianLowpass(level.density, params.lowpassSigma);
    if (haveEmission) gaussianLowpass(level.emission, params.lowpassSigma);

    step("normalise");
    if (*std::max_element(level.density.values().begin(), level.density.values().end()) <= 0.0f)
        throw std::invalid_argument(
            "the density is 0 everywhere (after resampling): nothing to show");
    report.densityScale = params.densityScale > 0.0 ? params.densityScale
                                                    : normalisationFactor(level.density, params);
    scale(level.density, report.densityScale);
    if (haveEmission) {
        report.emissionScale = params.emissionScale > 0.0
                                   ? params.emissionScale
                                   : normalisationFactor(level.emission, params);
        scale(level.emission, report.emissionScale);
    }

    step("edge fade");
    applyEdgeFade(level.density, box, params.edgeFade);
    if (haveEmission) applyEdgeFade(level.emission, box, params.edgeFade);

    step("emission");
    const std::array<double, 3> star = starInCube(params, box);
    // Derived from the faded density, so it is 0 on the faces too.
    if (!haveEmission)
        level.emission = emissionFromDensity(level.density, star, params.ionizedRadius);
    if (params.oiii) level.oiii = oiiiFromEmission(level.emission, star, params.oiiiRadius);

    step("mip pyramid");
    NebulaVolume volume;
    volume.levels.push_back(std::move(level));
    buildMipPyramid(volume, 16);
    if (progress) progress("done", total, total);
    if (reportOut) *reportOut = report;
    return volume;
}

}  // namespace nebula
