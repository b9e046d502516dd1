#include "data/PhotoColumns.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <stdexcept>

namespace nebula {

namespace {

// The weights of input pixels [0, m) over output pixel o of n along one axis: the overlap of
// [o, o + 1) / n with [k, k + 1) / m, divided by the output pixel's width 1 / n.
struct AxisWeights {
    std::vector<std::vector<std::pair<int, double>>> perOutput;
};

AxisWeights axisWeights(int m, int n)
{
    AxisWeights a;
    a.perOutput.resize(size_t(n));
    for (int o = 0; o < n; ++o) {
        const double lo = double(o) / n, hi = double(o + 1) / n;
        const int k0 = std::max(0, int(std::floor(lo * m))), k1 = std::min(m - 1, int(hi * m));
        for (int k = k0; k <= k1; ++k) {
            const double overlap = std::min(hi, double(k + 1) / m) - std::max(lo, double(k) / m);
            if (overlap > 0.0) a.perOutput[size_t(o)].push_back({k, overlap * n});
        }
    }
    return a;
}

}  // namespace

std::vector<glm::dvec3> resampleArea(const std::vector<glm::dvec3>& image, int w, int h, int n)
{
    if (w <= 0 || h <= 0 || n <= 0 || image.size() != size_t(w) * h)
        throw std::invalid_argument("resampleArea: image size does not match its dimensions");
    const AxisWeights ax = axisWeights(w, n), ay = axisWeights(h, n);
    std::vector<glm::dvec3> out(size_t(n) * n, glm::dvec3(0.0));
    for (int oy = 0; oy < n; ++oy)
        for (int ox = 0; ox < n; ++ox) {
            glm::dvec3 sum(0.0);
            for (const auto& [ky, wy] : ay.perOutput[size_t(oy)])
                for (const auto& [kx, wx] : ax.perOutput[size_t(ox)])
                    sum += wx * wy * image[size_t(ky) * w + kx];
            out[size_t(oy) * n + ox] = sum;
        }
    return out;
}

glm::dvec3 nonNegativeLeastSquares3(const std::array<glm::dvec3, 3>& columns,
                                    const std::array<bool, 3>& enabled, const glm::dvec3& target)
{
    glm::dvec3 best(0.0);
    double bestResidual = glm::dot(target, target);  // the empty set: x = 0
    for (int mask = 1; mask < 8; ++mask) {
        int idx[3], k = 0;
        bool ok = true;
        for (int c = 0; c < 3; ++c)
            if (mask & (1 << c)) {
                if (!enabled[size_t(c)]) ok = false;
                idx[k++] = c;
            }
        if (!ok) continue;
        // Normal equations G x = r on the k columns of the set (k <= 3), by Gaussian
        // elimination with partial pivoting; a pivot below 1e-12 of the Gram matrix's scale
        // means the set is (near) dependent.
        double g[3][4];
        double scale = 0.0;
        for (int a = 0; a < k; ++a) {
            for (int b = 0; b < k; ++b)
                g[a][b] = glm::dot(columns[size_t(idx[a])], columns[size_t(idx[b])]);
            g[a][3] = glm::dot(columns[size_t(idx[a])], target);
            scale = std::max(scale, g[a][a]);
        }
        if (!(scale > 0.0)) continue;
        bool singular = false;
        for (int p = 0; p < k && !singular; ++p) {
            int piv = p;
            for (int r = p + 1; r < k; ++r)
                if (std::fabs(g[r][p]) > std::fabs(g[piv][p])) piv = r;
            if (std::fabs(g[piv][p]) < 1e-12 * scale) {
                singular = true;
                break;
            }
            for (int c = 0; c < 4; ++c) std::swap(g[p][c], g[piv][c]);
            for (int r = 0; r < k; ++r) {
                if (r == p) continue;
                const double f = g[r][p] / g[p][p];
                for (int c = p; c < 4; ++c) g[r][c] -= f * g[p][c];
            }
        }
        if (singular) continue;
        glm::dvec3 x(0.0);
        bool feasible = true;
        for (int a = 0; a < k; ++a) {
            x[idx[a]] = g[a][3] / g[a][a];
            if (!(x[idx[a]] >= 0.0)) feasible = false;
        }
        if (!feasible) continue;
        const glm::dvec3 r = x[0] * columns[0] + x[1] * columns[1] + x[2] * columns[2] - target;
        const double residual = glm::dot(r, r);
        if (residual < bestResidual) {
            bestResidual = residual;
            best = x;
        }
    }
    return best;
}

namespace {

// Non-negative least squares by projected Gauss-Seidel on the normal equations (a convex
// quadratic: converges to the constrained optimum; Hildreth 1957).
std::vector<double> nonNegativeNormalEquations(const std::vector<double>& gram,
                                               const std::vector<double>& rhs, int m)
{
    std::vector<double> v(size_t(m), 0.0);
    for (int sweep = 0; sweep < 4000; ++sweep) {
        double change = 0.0, scale = 0.0;
        for (int a = 0; a < m; ++a) {
            double g = -rhs[size_t(a)];
            for (int b = 0; b < m; ++b) g += gram[size_t(a) * m + b] * v[size_t(b)];
            const double next = std::max(0.0, v[size_t(a)] - g / gram[size_t(a) * m + a]);
            change = std::max(change, std::fabs(next - v[size_t(a)]));
            v[size_t(a)] = next;
            scale = std::max(scale, next);
        }
        if (change <= 1e-10 * scale) break;
    }
    return v;
}

// A ridge of 1e-9 of the mean diagonal keeps nodes no pixel sees (the outermost, when n is
// small) at 0 instead of undetermined; far below the data's own weight.
void addRidge(std::vector<double>& gram, int m)
{
    double trace = 0.0;
    for (int a = 0; a < m; ++a) trace += gram[size_t(a) * m + a];
    for (int a = 0; a < m; ++a) gram[size_t(a) * m + a] += 1e-9 * trace / m + 1e-300;
}

// Pixel (i, j)'s row: each hat (nodes k/n, m of them) summed along its column, at the distance
// sqrt(across2 + zc^2) from the centre or the axis (across2: the part in the sky), times the
// voxel's weight and 1/n (the renderer's column).
void columnRow(std::vector<double>& row, int n, int m, double across2, int i, int j,
               const std::vector<float>& weight)
{
    std::fill(row.begin(), row.end(), 0.0);
    for (int z = 0; z < n; ++z) {
        const double zc = (z + 0.5) / n - 0.5;
        const double q = std::sqrt(across2 + zc * zc) * n;  // node units
        if (q >= m - 1) continue;
        const int k = int(q);
        const double f = q - k;
        const double w = weight.empty() ? 1.0 : weight[(size_t(z) * n + (n - 1 - j)) * n + i];
        row[size_t(k)] += (1.0 - f) * w / n;
        row[size_t(k + 1)] += f * w / n;
    }
}

// One pixel's row of the normal equations: the hats at q = dist(z) * n summed along its column.
void accumulatePixel(std::vector<double>& gram, std::vector<double>& rhs, std::vector<double>& row,
                     int m, double c)
{
    for (int a = 0; a < m; ++a) {
        if (row[size_t(a)] == 0.0) continue;
        rhs[size_t(a)] += row[size_t(a)] * c;
        for (int b = 0; b < m; ++b) gram[size_t(a) * m + b] += row[size_t(a)] * row[size_t(b)];
    }
}

}  // namespace

std::vector<double> abelInvertSpherical(const std::vector<double>& column, int n,
                                        const std::vector<float>& weight)
{
    if (n < 2 || column.size() != size_t(n) * n)
        throw std::invalid_argument("abelInvertSpherical: the column image must be n x n, n >= 2");
    const int m = n / 2 + 1;  // nodes r_k = k / n, k = 0 .. n/2
    // Normal equations of the pixels' columns: row a_p = the voxel-centre sum (times 1/n, the
    // renderer's column) of each hat along the pixel's column. Pixels whose column misses the
    // sphere r <= 1/2 (cube corners) only constrain nothing and are skipped.
    std::vector<double> gram(size_t(m) * m, 0.0), rhs(size_t(m), 0.0), row(size_t(m), 0.0);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double x = (i + 0.5) / n - 0.5, y = 0.5 - (j + 0.5) / n;
            if (x * x + y * y >= 0.25) continue;
            columnRow(row, n, m, x * x + y * y, i, j, weight);
            accumulatePixel(gram, rhs, row, m, column[size_t(j) * n + i]);
        }
    addRidge(gram, m);
    return nonNegativeNormalEquations(gram, rhs, m);
}

AxisymmetricNodes abelInvertAxisymmetric(const std::vector<double>& column, int n, double axisRad,
                                         const std::vector<float>& weight)
{
    if (n < 2 || column.size() != size_t(n) * n)
        throw std::invalid_argument(
            "abelInvertAxisymmetric: the column image must be n x n, n >= 2");
    const int m = n / 2 + 1;
    const glm::dvec2 axis(std::cos(axisRad), std::sin(axisRad)), across(-axis.y, axis.x);
    std::vector<std::vector<double>> gram(size_t(n), std::vector<double>(size_t(m) * m, 0.0));
    std::vector<std::vector<double>> rhs(size_t(n), std::vector<double>(size_t(m), 0.0));
    std::vector<double> row(size_t(m), 0.0);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const glm::dvec2 p((i + 0.5) / n - 0.5, 0.5 - (j + 0.5) / n);
            const double h = glm::dot(p, axis), d = glm::dot(p, across);
            const int slice = int(std::floor((h + 0.5) * n));
            if (slice < 0 || slice >= n) continue;
            columnRow(row, n, m, d * d, i, j, weight);
            accumulatePixel(gram[size_t(slice)], rhs[size_t(slice)], row, m,
                            column[size_t(j) * n + i]);
        }
    AxisymmetricNodes out;
    out.axisRad = axisRad;
    out.slices.resize(size_t(n));
    for (int s = 0; s < n; ++s) {
        addRidge(gram[size_t(s)], m);
        out.slices[size_t(s)] = nonNegativeNormalEquations(gram[size_t(s)], rhs[size_t(s)], m);
    }
    return out;
}

double AxisymmetricNodes::at(const glm::dvec3& c) const
{
    const int n = int(slices.size());
    if (n == 0) return 0.0;
    const glm::dvec2 axis(std::cos(axisRad), std::sin(axisRad)), across(-axis.y, axis.x);
    const glm::dvec2 p(c.x, c.y);
    const int slice = int(std::floor((glm::dot(p, axis) + 0.5) * n));
    if (slice < 0 || slice >= n) return 0.0;
    const double d = glm::dot(p, across);
    return abelProfileAt(slices[size_t(slice)], std::sqrt(d * d + c.z * c.z));
}

double principalAxisRad(const std::vector<double>& image, int n)
{
    double sum = 0.0, mx = 0.0, my = 0.0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double v = std::max(0.0, image[size_t(j) * n + i]);
            const double x = (i + 0.5) / n - 0.5, y = 0.5 - (j + 0.5) / n;
            sum += v;
            mx += v * x;
            my += v * y;
        }
    if (!(sum > 0.0)) return 0.0;
    mx /= sum;
    my /= sum;
    double xx = 0.0, yy = 0.0, xy = 0.0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double v = std::max(0.0, image[size_t(j) * n + i]);
            const double x = (i + 0.5) / n - 0.5 - mx, y = 0.5 - (j + 0.5) / n - my;
            xx += v * x * x;
            yy += v * y * y;
            xy += v * x * y;
        }
    return 0.5 * std::atan2(2.0 * xy, xx - yy);
}

double abelProfileAt(const std::vector<double>& nodes, double r)
{
    const int m = int(nodes.size());
    if (m < 2) return 0.0;
    const double q = r * 2.0 * (m - 1);  // nodes at k / (2 (m - 1)) = k / n
    if (q >= m - 1) return 0.0;
    const int k = int(q);
    const double f = q - k;
    return (1.0 - f) * nodes[size_t(k)] + f * nodes[size_t(k + 1)];
}

std::vector<double> gaussianBlur2(const std::vector<double>& image, int n, double sigma)
{
    if (!(sigma > 0.0)) return image;
    const int radius = std::max(1, int(std::ceil(3.0 * sigma)));
    std::vector<double> kernel(size_t(2 * radius + 1));
    double sum = 0.0;
    for (int k = -radius; k <= radius; ++k) {
        kernel[size_t(k + radius)] = std::exp(-0.5 * k * k / (sigma * sigma));
        sum += kernel[size_t(k + radius)];
    }
    for (double& k : kernel) k /= sum;
    // half-sample symmetric mirror, repeated for kernels wider than the image
    auto mirror = [n](int i) {
        const int period = 2 * n;
        i %= period;
        if (i < 0) i += period;
        return i < n ? i : period - 1 - i;
    };
    std::vector<double> tmp(image.size()), out(image.size());
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            double s = 0.0;
            for (int k = -radius; k <= radius; ++k)
                s += kernel[size_t(k + radius)] * image[size_t(y) * n + mirror(x + k)];
            tmp[size_t(y) * n + x] = s;
        }
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            double s = 0.0;
            for (int k = -radius; k <= radius; ++k)
                s += kernel[size_t(k + radius)] * tmp[size_t(mirror(y + k)) * n + x];
            out[size_t(y) * n + x] = s;
        }
    return out;
}

namespace {

template <class Pick>
std::vector<double> rankFilter2(const std::vector<double>& image, int n, int radius, Pick pick)
{
    std::vector<double> tmp(image.size()), out(image.size());
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            double m = image[size_t(y) * n + x];
            for (int k = std::max(0, x - radius); k <= std::min(n - 1, x + radius); ++k)
                m = pick(m, image[size_t(y) * n + k]);
            tmp[size_t(y) * n + x] = m;
        }
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            double m = tmp[size_t(y) * n + x];
            for (int k = std::max(0, y - radius); k <= std::min(n - 1, y + radius); ++k)
                m = pick(m, tmp[size_t(k) * n + x]);
            out[size_t(y) * n + x] = m;
        }
    return out;
}

}  // namespace

std::vector<double> maxFilter2(const std::vector<double>& image, int n, int radius)
{
    return rankFilter2(image, n, radius, [](double a, double b) { return std::max(a, b); });
}

std::vector<double> minFilter2(const std::vector<double>& image, int n, int radius)
{
    return rankFilter2(image, n, radius, [](double a, double b) { return std::min(a, b); });
}

std::vector<double> greyClosing2(const std::vector<double>& image, int n, int radius)
{
    return minFilter2(maxFilter2(image, n, radius), n, radius);
}

}  // namespace nebula
