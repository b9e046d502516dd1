#include "data/PerspectiveWarp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/ParallelFor.h"
#include "physics/constants.h"

namespace nebula {

namespace {

constexpr int kLobes = 3;  // Lanczos-3: 6 taps an axis

double lanczos(double t)
{
    if (t == 0.0) return 1.0;
    if (std::fabs(t) >= kLobes) return 0.0;
    const double p = kPi * t;
    return kLobes * std::sin(p) * std::sin(p / kLobes) / (p * p);
}

// One output voxel's taps along one axis: the 6 source voxels around the position it reads and
// their weights (normalised to 1, so a constant stays constant), clamped to the edge as the
// renderer's sampling; none where the position lies outside the cube.
struct Taps {
    bool inside = false;
    int first = 0;
    double w[2 * kLobes] = {};
    int index[2 * kLobes] = {};
};

std::vector<Taps> axisTaps(int n, double scale)
{
    std::vector<Taps> taps(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        const double u = 0.5 + ((i + 0.5) / n - 0.5) * scale;
        Taps& t = taps[size_t(i)];
        if (u < 0.0 || u > 1.0) continue;
        t.inside = true;
        const double s = u * n - 0.5;  // in voxel indices
        const int base = int(std::floor(s)) - kLobes + 1;
        double sum = 0.0;
        for (int k = 0; k < 2 * kLobes; ++k) {
            t.index[k] = std::clamp(base + k, 0, n - 1);
            sum += t.w[k] = lanczos(s - (base + k));
        }
        for (double& w : t.w) w /= sum;
    }
    return taps;
}

}  // namespace

GridF perspectiveWarp(const GridF& fitted, double d)
{
    if (!(d > 0.5) || !std::isfinite(d))
        throw std::invalid_argument(
            "perspectiveWarp: the viewer's distance must be > 1/2 cube "
            "edge (outside the cube), got " +
            std::to_string(d));
    const int nx = fitted.nx(), ny = fitted.ny(), nz = fitted.nz();
    GridF warped(nx, ny, nz, 0.0f);
    if (fitted.empty()) return warped;
    parallelForEach(nz, [&](int k) {
        // Each slice is a voxel-centre slice of the fitted volume: no interpolation in z.
        const double z = (k + 0.5) / nz - 0.5;
        const double scale = d / (d - z);
        const std::vector<Taps> tx = axisTaps(nx, scale), ty = axisTaps(ny, scale);
        // Separable: along x into rows, then along y.
        std::vector<double> rows(size_t(nx) * ny, 0.0);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const Taps& t = tx[size_t(i)];
                if (!t.inside) continue;
                double v = 0.0;
                for (int m = 0; m < 2 * kLobes; ++m) v += t.w[m] * fitted.at(t.index[m], j, k);
                rows[size_t(j) * nx + i] = v;
            }
        // Lanczos rings next to steep edges, and a density or emission must not be negative.
        // Clamping adds what the negative lobes took (1.2 % of M17's dust and [OIII] at 128^3),
        // which brightened its render by 0.7 % in blue, so the slice is scaled back to the sum
        // the interpolation gave: the warp keeps each slice's content, as the perspective view
        // needs (its area shrinks by 1/scale^2 and the view magnifies it back).
        double unclamped = 0.0, clamped = 0.0;
        for (int j = 0; j < ny; ++j) {
            const Taps& t = ty[size_t(j)];
            if (!t.inside) continue;
            for (int i = 0; i < nx; ++i) {
                double v = 0.0;
                for (int m = 0; m < 2 * kLobes; ++m)
                    v += t.w[m] * rows[size_t(t.index[m]) * nx + i];
                unclamped += v;
                clamped += std::max(v, 0.0);
                warped.at(i, j, k) = float(std::max(v, 0.0));
            }
        }
        if (unclamped > 0.0 && clamped > unclamped) {
            const float keep = float(unclamped / clamped);
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) warped.at(i, j, k) *= keep;
        }
    });
    return warped;
}

VolumeLevel perspectiveWarp(const VolumeLevel& fitted, double d)
{
    VolumeLevel warped;
    warped.density = perspectiveWarp(fitted.density, d);
    warped.emission = perspectiveWarp(fitted.emission, d);
    if (fitted.hasOiii()) warped.oiii = perspectiveWarp(fitted.oiii, d);
    return warped;
}

}  // namespace nebula
