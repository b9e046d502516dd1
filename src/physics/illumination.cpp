#include "physics/illumination.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <glm/geometric.hpp>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/parallel.h"

#if defined(__linux__)
#include <sys/mman.h>  // madvise
#endif

namespace nebula {

namespace {

// Large buffers are touched for the first time by the sweep; with 4 KiB pages the page faults
// alone cost ~20 % of a 256^3 illumination on the VMs we run on. Asking for transparent huge
// pages (where the kernel offers them on request, "madvise" mode) removes most of that. Only
// the whole 2 MiB pages inside the buffer are advised; a hint, harmless where unsupported.
void adviseHugePages(void* data, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr uintptr_t kHuge = uintptr_t(2) << 20;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
}

template <class T>
std::unique_ptr<T[]> hugeBuffer(size_t count)
{
    std::unique_ptr<T[]> p(new T[count]);  // uninitialised: every element is written first
    adviseHugePages(p.get(), count * sizeof(T));
    return p;
}

int resolveThreads(int threads) { return threads > 0 ? threads : processThreadCount(); }

// Runs fn(begin, end) over [0, count) split into `threads` contiguous blocks, the calling thread
// taking the first. Blocks are independent, so the split never changes the result.
template <class Fn>
void parallelBlocks(int count, int threads, Fn fn)
{
    threads = std::max(1, std::min(threads, count));
    auto block = [&](int64_t t) { return int(int64_t(count) * t / threads); };
    ParallelOptions parallel;
    parallel.threads = threads;
    parallelFor(
        threads, [&](int64_t t) { fn(block(t), block(t + 1)); }, parallel);
}

// The density in index coordinates q = uvw * n - 0.5, in which voxel centres are the integers
// 0 .. n-1 and the cube spans [-0.5, n - 0.5].
class IndexSampler {
public:
    explicit IndexSampler(const DensityGridView& d) : _d(d), _n{d.nx, d.ny, d.nz} {}

    bool insideCube(const glm::dvec3& q) const
    {
        for (int j = 0; j < 3; ++j)
            if (q[j] < -0.5 || q[j] > _n[j] - 0.5) return false;
        return true;
    }

    // Trilinear with clamp-to-edge inside the cube, 0 outside (closed cube).
    double operator()(const glm::dvec3& q) const
    {
        if (!insideCube(q)) return 0.0;
        int i0[3], i1[3];
        double f[3];
        for (int j = 0; j < 3; ++j) {
            const double c = std::clamp(q[j], 0.0, double(_n[j] - 1));
            i0[j] = std::min(int(c), _n[j] - 1);
            i1[j] = std::min(i0[j] + 1, _n[j] - 1);
            f[j] = c - i0[j];
        }
        const size_t sy = size_t(_n[0]), sz = size_t(_n[0]) * _n[1];
        const float* v = _d.values;
        auto at = [&](int x, int y, int z) { return double(v[z * sz + y * sy + x]); };
        auto row = [&](int y, int z) {
            return at(i0[0], y, z) + f[0] * (at(i1[0], y, z) - at(i0[0], y, z));
        };
        const double c0 = row(i0[1], i0[2]) + f[1] * (row(i1[1], i0[2]) - row(i0[1], i0[2]));
        const double c1 = row(i0[1], i1[2]) + f[1] * (row(i1[1], i1[2]) - row(i0[1], i1[2]));
        return c0 + f[2] * (c1 - c0);
    }

    bool insideCentres(const glm::dvec3& q) const
    {
        for (int j = 0; j < 3; ++j)
            if (q[j] < 0.0 || q[j] > _n[j] - 1) return false;
        return true;
    }

    // Length in cube edges of an index-space displacement.
    double cubeLength(const glm::dvec3& dq) const
    {
        const glm::dvec3 u(dq.x / _n[0], dq.y / _n[1], dq.z / _n[2]);
        return std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    }

    // Parameter interval [t0, t1] within [0, 1] of a + t (b - a) inside the cube; false if none.
    bool clip(const glm::dvec3& a, const glm::dvec3& b, double& t0, double& t1) const
    {
        t0 = 0.0;
        t1 = 1.0;
        for (int j = 0; j < 3; ++j) {
            const double lo = -0.5, hi = _n[j] - 0.5, d = b[j] - a[j];
            if (d == 0.0) {
                if (a[j] < lo || a[j] > hi) return false;
                continue;
            }
            double ta = (lo - a[j]) / d, tb = (hi - a[j]) / d;
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t1 > t0;
    }

    // Exact integral of rho ds (cube edges) from a to b, index coordinates. Between the planes
    // q_j = integer (and the cube faces) the trilinear density is a product of three linear
    // functions of t, a cubic, which 2-point Gauss-Legendre integrates exactly.
    double lineIntegral(const glm::dvec3& a, const glm::dvec3& b) const
    {
        double t0, t1;
        if (!clip(a, b, t0, t1)) return 0.0;
        const glm::dvec3 d = b - a;
        const double length = cubeLength(d);
        if (length == 0.0) return 0.0;

        // Per axis: the crossings of the integer planes 0 .. n-1, in order along the segment.
        struct Crossings {
            int m = 0, step = 0, last = 0;
            double a = 0.0, invD = 0.0;
            bool active = false;
            double t() const { return (m - a) * invD; }
        } ax[3];
        for (int j = 0; j < 3; ++j) {
            if (d[j] == 0.0) continue;
            const double qs = a[j] + t0 * d[j], qe = a[j] + t1 * d[j];
            Crossings& c = ax[j];
            c.a = a[j];
            c.invD = 1.0 / d[j];
            if (d[j] > 0.0) {
                c.step = 1;
                c.m = std::max(0, int(std::floor(qs)) + 1);
                c.last = std::min(_n[j] - 1, int(std::ceil(qe)) - 1);
                c.active = c.m <= c.last;
            } else {
                c.step = -1;
                c.m = std::min(_n[j] - 1, int(std::ceil(qs)) - 1);
                c.last = std::max(0, int(std::floor(qe)) + 1);
                c.active = c.m >= c.last;
            }
        }
        constexpr double kGauss = 0.57735026918962576451;  // 1 / sqrt(3)
        double sum = 0.0, t = t0;
        for (;;) {
            int next = -1;
            double tNext = t1;
            for (int j = 0; j < 3; ++j)
                if (ax[j].active && ax[j].t() < tNext) {
                    tNext = ax[j].t();
                    next = j;
                }
            if (tNext > t) {
                const double mid = 0.5 * (t + tNext), h = 0.5 * (tNext - t);
                sum +=
                    h * ((*this)(a + (mid - h * kGauss) * d) + (*this)(a + (mid + h * kGauss) * d));
                t = tNext;
            }
            if (next < 0) break;
            Crossings& c = ax[next];
            c.m += c.step;
            c.active = c.step > 0 ? c.m <= c.last : c.m >= c.last;
        }
        return sum * length;
    }

private:
    const DensityGridView& _d;
    int _n[3];
};

// Trilinear density for q known to lie in [0, n-1]^3 (no clamping, no cube test): the inner
// loop of the sweep, in float (positions to 1e-5 voxel, values as stored). The layout is given
// by strides, so the same code reads the volume in its own order (x fastest) or in a transposed
// copy (y fastest) used for planes of constant x, where consecutive voxels then share cache
// lines instead of each missing its own.
struct InteriorSampler {
    const float* values;
    size_t stride[3];
    int lastCell[3];   // lower corner of the last trilinear cell per axis
    float hasNext[3];  // 0 along an axis of one voxel (nothing to blend with)
    size_t next[3];    // stride to the neighbour along each axis (0 if none)

    InteriorSampler(const float* v, const int (&n)[3], size_t sx, size_t sy, size_t sz)
        : values(v), stride{sx, sy, sz}
    {
        for (int j = 0; j < 3; ++j) {
            lastCell[j] = std::max(0, n[j] - 2);
            hasNext[j] = n[j] > 1 ? 1.0f : 0.0f;
            next[j] = n[j] > 1 ? stride[j] : 0;
        }
    }

    float operator()(float qx, float qy, float qz) const
    {
        const int ix = std::min(int(qx), lastCell[0]);
        const int iy = std::min(int(qy), lastCell[1]);
        const int iz = std::min(int(qz), lastCell[2]);
        const float fx = (qx - ix) * hasNext[0], fy = (qy - iy) * hasNext[1],
                    fz = (qz - iz) * hasNext[2];
        const float* v = values + ix * stride[0] + iy * stride[1] + iz * stride[2];
        const size_t dx = next[0], dy = next[1], dz = next[2];
        const float c00 = v[0] + fx * (v[dx] - v[0]);
        const float c10 = v[dy] + fx * (v[dy + dx] - v[dy]);
        const float c01 = v[dz] + fx * (v[dz + dx] - v[dz]);
        const float c11 = v[dz + dy] + fx * (v[dz + dy + dx] - v[dz + dy]);
        const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
        return c0 + fz * (c1 - c0);
    }
};

glm::dvec3 toIndex(const DensityGridView& d, const glm::dvec3& uvw)
{
    return {uvw.x * d.nx - 0.5, uvw.y * d.ny - 0.5, uvw.z * d.nz - 0.5};
}

// A reusable barrier (C++17 has no std::barrier). Blocking, not spinning: the machines this
// runs on are shared, and a spinning thread would take the core its partner needs.
class Barrier {
public:
    explicit Barrier(int count) : _count(count) {}
    void arriveAndWait()
    {
        std::unique_lock<std::mutex> lock(_mutex);
        const long generation = _generation;
        if (++_arrived == _count) {
            _arrived = 0;
            ++_generation;
            _cv.notify_all();
        } else {
            _cv.wait(lock, [&] { return _generation != generation; });
        }
    }

private:
    std::mutex _mutex;
    std::condition_variable _cv;
    int _count;
    int _arrived = 0;
    long _generation = 0;
};

// One plane of voxels at one Chebyshev distance v from the star: the voxels of plane `plane`
// along `axis` whose other coordinates are within v of the star (strictly within v along lower
// axes, so a voxel at equal distance along two axes belongs to the lower axis only).
struct SweepEntry {
    double v;
    int axis, plane;
    int lo[3], hi[3];  // inclusive index ranges in the extended grid -1 .. n
    // The same for every voxel of the entry: the anchor plane it steps to, and how far.
    int anchor = 0;
    double step = 0.0, invV = 0.0;
};

}  // namespace

double sampleDensity(const DensityGridView& density, const glm::dvec3& uvw)
{
    if (density.size() == 0) return 0.0;
    return IndexSampler(density)(toIndex(density, uvw));
}

double densityLineIntegral(const DensityGridView& density, const glm::dvec3& a, const glm::dvec3& b)
{
    if (density.size() == 0) return 0.0;
    return IndexSampler(density).lineIntegral(toIndex(density, a), toIndex(density, b));
}

double L_ill(double Phi_star, double r, double tau_opt)
{
    // Thesis eq. 2.6.
    return Phi_star / (4.0 * kPi * r * r) * std::exp(-tau_opt);
}

double minimumStarDistance(const DensityGridView& d)
{
    return 0.5 / double(std::max({d.nx, d.ny, d.nz, 1}));
}

namespace {

// The sweep's result: rhoBar = tau / r on the extended grid (ghosts on the faces included).
struct RhoBarField {
    std::unique_ptr<float[]> values;
    size_t ey = 0, ez = 0;  // strides of the extended grid (x stride 1)
    float at(int i, int j, int k) const { return values[(k + 1) * ez + (j + 1) * ey + (i + 1)]; }
};

RhoBarField sweepRhoBar(const DensityGridView& density, const glm::dvec3& s, double sigmaOptScale,
                        const IlluminationOptions& options)
{
    const IndexSampler rho(density);
    const int n[3] = {density.nx, density.ny, density.nz};
    // Extended grid: index -1 .. n per axis. Index m in 0 .. n-1 is the voxel centre at m; the
    // ghosts -1 and n sit on the faces of the cube, at -0.5 and n - 0.5 (index coordinates).
    std::vector<double> positions[3];
    for (int j = 0; j < 3; ++j) {
        positions[j].resize(n[j] + 2);
        for (int m = -1; m <= n[j]; ++m)
            positions[j][m + 1] = m < 0 ? -0.5 : (m >= n[j] ? n[j] - 0.5 : double(m));
    }
    auto position = [&](int j, int m) { return positions[j][m + 1]; };
    const int e[3] = {n[0] + 2, n[1] + 2, n[2] + 2};
    const size_t ey = size_t(e[0]), ez = size_t(e[0]) * e[1];
    auto ext = [&](int i, int j, int k) { return (k + 1) * ez + (j + 1) * ey + (i + 1); };
    const size_t extStride[3] = {1, ey, ez};
    // Every element is written by exactly one entry before it is read: no zero-fill (the
    // fill alone costs as much as a tenth of the sweep).
    std::unique_ptr<float[]> rhoBar = hugeBuffer<float>(size_t(e[0]) * e[1] * e[2]);
    const double samplesPerVoxel = std::max(1.0, options.samplesPerVoxel);
    const int anchorSpacing = std::max(1, options.anchorSpacing);
    const size_t nxy = size_t(n[0]) * n[1];
    const InteriorSampler xFast(density.values, n, 1, size_t(n[0]), nxy);
    std::unique_ptr<float[]> yFastValues = hugeBuffer<float>(density.size());  // [z][x][y]
    const int threads = resolveThreads(options.threads);
    parallelBlocks(n[2], threads, [&](int z0, int z1) {
        for (int k = z0; k < z1; ++k)
            for (int i = 0; i < n[0]; ++i)
                for (int j = 0; j < n[1]; ++j)
                    yFastValues[(size_t(k) * n[0] + i) * n[1] + j] = density.at(i, j, k);
    });
    const InteriorSampler yFast(yFastValues.get(), n, size_t(n[1]), 1, nxy);

    // Chebyshev levels: one entry per plane of the extended grid, sorted by distance.
    std::vector<SweepEntry> entries;
    for (int axis = 0; axis < 3; ++axis) {
        for (int plane = -1; plane <= n[axis]; ++plane) {
            SweepEntry en{std::fabs(position(axis, plane) - s[axis]), axis, plane, {}, {}};
            bool empty = false;
            for (int j = 0; j < 3; ++j) {
                if (j == axis) {
                    en.lo[j] = en.hi[j] = plane;
                    continue;
                }
                auto within = [&](int m) {
                    const double dj = std::fabs(position(j, m) - s[j]);
                    return j < axis ? dj < en.v : dj <= en.v;
                };
                int lo = -1, hi = n[j];  // |position - s| is unimodal in m: trim both ends
                while (lo <= hi && !within(lo)) ++lo;
                while (hi >= lo && !within(hi)) --hi;
                en.lo[j] = lo;
                en.hi[j] = hi;
                empty = empty || lo > hi;
            }
            if (!empty) entries.push_back(en);
        }
    }
    std::sort(entries.begin(), entries.end(), [](const SweepEntry& a, const SweepEntry& b) {
        if (a.v != b.v) return a.v < b.v;
        if (a.axis != b.axis) return a.axis < b.axis;
        return a.plane < b.plane;
    });
    // Each voxel steps toward the star along its dominant axis to the nearest anchor plane
    // (index a multiple of the anchor spacing B): 1 .. B layers; from a face ghost at least 2.
    // Only voxels on anchor planes are ever interpolated from, so the number of interpolations
    // along a light path is ~N / B, while the mean step is only ~(B + 1) / 2 layers. The
    // anchor depends only on the plane, so it is found once per entry.
    auto floorDiv = [](int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
    for (SweepEntry& en : entries) {
        const double xk = position(en.axis, en.plane);
        const int dir = s[en.axis] > xk ? 1 : -1;
        const bool face = en.plane < 0 || en.plane >= n[en.axis];
        const int start = face ? (dir > 0 ? 0 : n[en.axis] - 1) : en.plane + dir;
        // The first multiple of B at or beyond `start` in direction dir.
        en.anchor = dir > 0 ? -floorDiv(-start, anchorSpacing) * anchorSpacing
                            : floorDiv(start, anchorSpacing) * anchorSpacing;
        if (face && std::fabs(en.anchor - xk) < 2.0) en.anchor += dir * anchorSpacing;
        en.step = std::fabs(en.anchor - xk);
        en.invV = en.v > 0.0 ? 1.0 / en.v : 0.0;
    }

    // Quadratic Lagrange weights at p on three nodes of axis j around it, and the two nodes
    // bracketing p (for the limiter). Nodes are extended-grid indices; near a face they are
    // unevenly spaced (the ghost is half a voxel from the last centre).
    struct Stencil {
        int m0 = 0;        // first of the three nodes
        double w[3] = {};  // their weights
        int a = 0, b = 0;  // bracketing nodes, a <= p <= b
    };
    auto stencil = [&](int j, double p) {
        Stencil st;
        if (p >= 1.0 && p <= n[j] - 2.0) {
            // Away from the faces the nodes are evenly spaced: closed-form weights.
            const int c = int(p + 0.5);
            const double t = p - c;
            st.m0 = c - 1;
            st.w[0] = 0.5 * t * (t - 1.0);
            st.w[1] = (1.0 - t) * (1.0 + t);
            st.w[2] = 0.5 * t * (t + 1.0);
            st.a = t >= 0.0 ? c : c - 1;
            st.b = t == 0.0 ? c : st.a + 1;
            return st;
        }
        int c = std::clamp(int(std::lround(p)), 0, n[j] - 1);  // nearest centre
        if (p < 0.0) c = (p < -0.25) ? -1 : 0;                 // nearest node near a face
        if (p > n[j] - 1) c = (p > n[j] - 0.75) ? n[j] : n[j] - 1;
        st.m0 = std::clamp(c - 1, -1, n[j] - 2);  // nodes m0 .. m0 + 2 within -1 .. n
        double x[3];
        for (int q = 0; q < 3; ++q) x[q] = position(j, st.m0 + q);
        for (int q = 0; q < 3; ++q) {
            double w = 1.0;
            for (int o = 0; o < 3; ++o)
                if (o != q) w *= (p - x[o]) / (x[q] - x[o]);
            st.w[q] = w;
        }
        st.a = st.m0;
        for (int q = 0; q < 3; ++q)
            if (x[q] <= p) st.a = st.m0 + q;
        st.b = std::min(st.a + 1, n[j]);
        if (position(j, st.a) == p) st.b = st.a;
        return st;
    };

    // What is stored and interpolated is rhoBar = tau / r (header). r(p) is exact: p lies on
    // the segment x -> star, a fraction f = step / v of the way.
    const double rhoAtStar = sigmaOptScale * rho(s);
    const glm::dvec3 invN(1.0 / n[0], 1.0 / n[1], 1.0 / n[2]);
    auto voxelRhoBar = [&](const int(&i)[3], const SweepEntry& en) -> double {
        const glm::dvec3 x(position(0, i[0]), position(1, i[1]), position(2, i[2]));
        const glm::dvec3 sx = s - x;
        const double r = glm::length(sx * invN);  // cube edges
        if (r == 0.0) return rhoAtStar;           // the limit of tau / r at the star
        const double invR = 1.0 / r;
        const int k = en.axis;
        const double step = en.step;
        if (en.v <= step) return sigmaOptScale * rho.lineIntegral(s, x) * invR;  // near the star
        const double f = step * en.invV;  // fraction of the way to the star
        glm::dvec3 p = x + f * sx;
        p[k] = en.anchor;  // exactly on the plane, not a rounding off
        double tau = 0.0;
        if (rho.insideCube(p) && step < 2.0) {
            // One layer: bilinear interpolation (the 3 x 3 stencil would reach centres at the
            // same distance as x). The 2 x 2 centres around p are nearer the star than x.
            const int b = k == 0 ? 1 : 0, c = k == 2 ? 1 : 2;
            int c0[2];
            double w[2];
            const int ax[2] = {b, c};
            for (int j = 0; j < 2; ++j) {
                const double pj = p[ax[j]];
                // The node at or below pj (ghosts sit at -0.5 and n - 0.5).
                int m = std::clamp(int(std::floor(pj)), -1, n[ax[j]] - 1);
                if (m == -1 && pj >= 0.0) m = 0;
                const double lo = position(ax[j], m), hi = position(ax[j], m + 1);
                w[j] = (pj - lo) / (hi - lo);
                // Snap so that a node of (numerically) zero weight is never read: it may be a
                // voxel at the same distance, not yet done.
                if (w[j] < 1e-9) w[j] = 0.0;
                if (w[j] > 1.0 - 1e-9) w[j] = 0.0, ++m;
                c0[j] = m;
            }
            int q[3];
            q[k] = en.anchor;
            double sum = 0.0;
            for (int u = 0; u <= (w[1] > 0.0 ? 1 : 0); ++u)
                for (int t = 0; t <= (w[0] > 0.0 ? 1 : 0); ++t) {
                    q[b] = c0[0] + t;
                    q[c] = c0[1] + u;
                    sum += (t ? w[0] : 1.0 - w[0]) * (u ? w[1] : 1.0 - w[1]) *
                           rhoBar[ext(q[0], q[1], q[2])];
                }
            tau = sum * r * (1.0 - f);  // rhoBar(p) r(p)
        } else if (rho.insideCube(p)) {
            // Biquadratic interpolation in the plane of p, limited to the range of the cell
            // around p so that the shadow edge of a dense knot does not overshoot. All nodes
            // are within 1.5 voxels of p, so nearer the star than x by >= step - 1.5 > 0
            // (Chebyshev): already done.
            const int b = k == 0 ? 1 : 0, c = k == 2 ? 1 : 2;
            const Stencil sb = stencil(b, p[b]), sc = stencil(c, p[c]);
            int q[3];
            q[k] = en.anchor;
            q[b] = sb.m0;
            q[c] = sc.m0;
            const float* node = rhoBar.get() + ext(q[0], q[1], q[2]);
            const size_t stepB = extStride[b], stepC = extStride[c];
            double val[3][3], sum = 0.0;
            for (int u = 0; u < 3; ++u)
                for (int t = 0; t < 3; ++t) {
                    val[u][t] = node[u * stepC + t * stepB];
                    sum += sb.w[t] * sc.w[u] * val[u][t];
                }
            const double v00 = val[sc.a - sc.m0][sb.a - sb.m0];
            const double v01 = val[sc.a - sc.m0][sb.b - sb.m0];
            const double v10 = val[sc.b - sc.m0][sb.a - sb.m0];
            const double v11 = val[sc.b - sc.m0][sb.b - sb.m0];
            const double lo = std::min({v00, v01, v10, v11}), hi = std::max({v00, v01, v10, v11});
            tau = std::clamp(sum, lo, hi) * r * (1.0 - f);  // rhoBar(p) r(p)
        }
        // else: p is outside the cube, so (the cube being convex) is the rest of the way to
        // the star, and tau(p) = 0 exactly: light entering the cube needs no interpolation.
        //
        // Local segment p -> x by the midpoint rule. Inside the hull of the voxel centres no
        // clamping is needed; elsewhere the segment is clipped to the cube (the density jumps
        // to 0 at a face; sampling across the jump would blur it).
        const double voxels = f * glm::length(sx);  // |x - p| in voxels
        const double segment = f * r;               // |x - p| in cube edges
        const glm::dvec3 px = x - p;
        if (rho.insideCentres(p) && rho.insideCentres(x)) {
            const int m = std::max(2, int(std::ceil(samplesPerVoxel * voxels - 1e-9)));
            const glm::dvec3 delta = px * (1.0 / m);
            const glm::dvec3 q0 = p + 0.5 * delta;
            const float dx = float(delta.x), dy = float(delta.y), dz = float(delta.z);
            float qx = float(q0.x), qy = float(q0.y), qz = float(q0.z);
            const InteriorSampler& fast = k == 0 ? yFast : xFast;  // in-plane axis fastest
            double sum = 0.0;
            for (int j = 0; j < m; ++j, qx += dx, qy += dy, qz += dz) sum += fast(qx, qy, qz);
            tau += sigmaOptScale * segment * sum / m;
        } else {
            double t0 = 0.0, t1 = 1.0;
            if (rho.clip(p, x, t0, t1)) {
                const int m =
                    std::max(2, int(std::ceil(samplesPerVoxel * voxels * (t1 - t0) - 1e-9)));
                double sum = 0.0;
                for (int j = 0; j < m; ++j) sum += rho(p + (t0 + (t1 - t0) * (j + 0.5) / m) * px);
                tau += sigmaOptScale * segment * (t1 - t0) * sum / m;
            }
        }
        return tau * invR;
    };

    Barrier barrier(threads);
    auto worker = [&](int t) {
        for (const SweepEntry& en : entries) {
            // Rows along the slower of the two in-plane axes, dealt out in turn: the cost of a
            // voxel varies across a plane (near the star, near faces), so contiguous halves
            // leave one thread waiting for the other.
            const int b = en.axis == 0 ? 1 : 0;
            const int c = en.axis == 2 ? 1 : 2;
            int i[3];
            i[en.axis] = en.plane;
            for (int r = en.lo[c] + t; r <= en.hi[c]; r += threads) {
                i[c] = r;
                for (int q = en.lo[b]; q <= en.hi[b]; ++q) {
                    i[b] = q;
                    rhoBar[ext(i[0], i[1], i[2])] = float(voxelRhoBar(i, en));
                }
            }
            if (threads > 1) barrier.arriveAndWait();
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (std::thread& th : pool) th.join();

    return {std::move(rhoBar), ey, ez};
}

}  // namespace

std::vector<float> opticalDepthSweep(const DensityGridView& density, const glm::dvec3& star,
                                     double sigmaOptScale, const IlluminationOptions& options)
{
    if (density.size() == 0) return {};
    const glm::dvec3 s = toIndex(density, star);
    const RhoBarField field = sweepRhoBar(density, s, sigmaOptScale, options);
    const IndexSampler rho(density);
    std::vector<float> out(density.size());
    parallelBlocks(density.nz, resolveThreads(options.threads), [&](int z0, int z1) {
        for (int k = z0; k < z1; ++k)
            for (int j = 0; j < density.ny; ++j)
                for (int i = 0; i < density.nx; ++i)
                    out[(size_t(k) * density.ny + j) * density.nx + i] =
                        float(field.at(i, j, k) * rho.cubeLength(glm::dvec3(i, j, k) - s));
    });
    return out;
}

std::vector<float> opticalDepthBruteForce(const DensityGridView& density, const glm::dvec3& star,
                                          double sigmaOptScale, int threads)
{
    if (density.size() == 0) return {};
    const IndexSampler rho(density);
    const glm::dvec3 s = toIndex(density, star);
    std::vector<float> out(density.size());
    parallelBlocks(density.nz, resolveThreads(threads), [&](int z0, int z1) {
        for (int k = z0; k < z1; ++k)
            for (int j = 0; j < density.ny; ++j)
                for (int i = 0; i < density.nx; ++i)
                    out[(size_t(k) * density.ny + j) * density.nx + i] =
                        float(sigmaOptScale * rho.lineIntegral(s, glm::dvec3(i, j, k)));
    });
    return out;
}

namespace {

// Thesis eq. 2.6 accumulated over voxels for one star, given tau at voxel (i, j, k). exp in
// float: the result is stored as float anyway, and expf is several times cheaper than exp.
template <class TauAt>
void addStar(IlluminationField& field, const DensityGridView& density, const PointStar& star,
             const IlluminationMedium& medium, int threads, TauAt tauAt)
{
    const glm::dvec3 s = toIndex(density, star.position);
    const glm::dvec3 invN(1.0 / density.nx, 1.0 / density.ny, 1.0 / density.nz);
    const double rMin = minimumStarDistance(density);
    const int bands = field.bands;
    std::vector<double> phi(bands, 0.0);
    std::vector<float> ext(bands);
    for (int b = 0; b < bands; ++b) {
        if (b < int(star.luminosity.size())) phi[b] = star.luminosity[b] / (4.0 * kPi);
        ext[b] = float(medium.relativeExtinction[b]);
    }
    parallelBlocks(density.nz, threads, [&](int z0, int z1) {
        for (int k = z0; k < z1; ++k)
            for (int j = 0; j < density.ny; ++j)
                for (int i = 0; i < density.nx; ++i) {
                    const glm::dvec3 d = (glm::dvec3(i, j, k) - s) * invN;
                    const double r2 = glm::dot(d, d);
                    const float tau = tauAt(i, j, k, std::sqrt(r2));
                    const double invArea = 1.0 / std::max(r2, rMin * rMin);
                    float* out =
                        &field.values[((size_t(k) * density.ny + j) * density.nx + i) * bands];
                    for (int b = 0; b < bands; ++b)
                        out[b] += float(phi[b] * invArea) * std::exp(-tau * ext[b]);
                }
    });
}

IlluminationField emptyField(const DensityGridView& density, const IlluminationMedium& medium)
{
    IlluminationField field;
    field.nx = density.nx;
    field.ny = density.ny;
    field.nz = density.nz;
    field.bands = int(medium.relativeExtinction.size());
    field.values.reserve(density.size() * field.bands);  // allocate, advise, then touch
    adviseHugePages(field.values.data(), field.values.capacity() * sizeof(float));
    field.values.assign(density.size() * field.bands, 0.0f);
    return field;
}

}  // namespace

std::string opticalDepthSweepMethod(const IlluminationOptions& options)
{
    // "v1" names the scheme above; a change that alters its results must change it.
    std::ostringstream name;
    name << "short-characteristics sweep v1, samples_per_voxel " << options.samplesPerVoxel
         << ", anchor_spacing " << options.anchorSpacing;
    return name.str();
}

IlluminationField illuminate(const DensityGridView& density, const std::vector<PointStar>& stars,
                             const IlluminationMedium& medium, const IlluminationOptions& options)
{
    IlluminationField field = emptyField(density, medium);
    if (density.size() == 0 || field.bands == 0) return field;
    const double sigmaOptScale = tau_opt(medium.sigmaSctScale, medium.albedo);
    const int threads = resolveThreads(options.threads);
    for (const PointStar& star : stars) {
        const glm::dvec3 s = toIndex(density, star.position);
        const RhoBarField rhoBar = sweepRhoBar(density, s, sigmaOptScale, options);
        addStar(field, density, star, medium, threads, [&](int i, int j, int k, double r) {
            return float(rhoBar.at(i, j, k) * r);  // tau = rhoBar r
        });
    }
    return field;
}

IlluminationField illuminateBruteForce(const DensityGridView& density,
                                       const std::vector<PointStar>& stars,
                                       const IlluminationMedium& medium, int threads)
{
    IlluminationField field = emptyField(density, medium);
    if (density.size() == 0 || field.bands == 0) return field;
    const double sigmaOptScale = tau_opt(medium.sigmaSctScale, medium.albedo);
    for (const PointStar& star : stars) {
        const std::vector<float> tau =
            opticalDepthBruteForce(density, star.position, sigmaOptScale, threads);
        addStar(field, density, star, medium, resolveThreads(threads),
                [&](int i, int j, int k, double) {
                    return tau[(size_t(k) * density.ny + j) * density.nx + i];
                });
    }
    return field;
}

}  // namespace nebula
