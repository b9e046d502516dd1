#include "data/TurbulentCloud.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "data/DeterministicMath.h"
#include "data/Noise.h"
#include "data/ParallelFor.h"

namespace nebula {

namespace {

struct Complex {
    double re, im;
};

// e^{+2 pi i j / n} for j < n / 2: the twiddles of an inverse DFT of length n (a power of two).
std::vector<Complex> twiddles(int n)
{
    std::vector<Complex> w(size_t(n / 2));
    for (int j = 0; j < n / 2; ++j) {
        double s, c;
        sinCos2Pi(double(j) / double(n), s, c);  // j / n is exact for a power of two n
        w[size_t(j)] = {c, s};
    }
    return w;
}

// In-place iterative radix-2 inverse DFT (no 1/n): a[x] = sum_k a[k] e^{+2 pi i k x / n}.
// The same operations in the same order on every machine.
void inverseFft(Complex* a, int n, const std::vector<Complex>& w)
{
    for (int i = 1, j = 0; i < n; ++i) {
        int bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) std::swap(a[i], a[j]);
    }
    for (int len = 2; len <= n; len <<= 1) {
        const int half = len / 2, stride = n / len;
        for (int i = 0; i < n; i += len) {
            for (int j = 0; j < half; ++j) {
                const Complex t = w[size_t(j * stride)];
                Complex& u = a[i + j];
                Complex& v = a[i + j + half];
                const Complex vt = {v.re * t.re - v.im * t.im, v.re * t.im + v.im * t.re};
                v = {u.re - vt.re, u.im - vt.im};
                u = {u.re + vt.re, u.im + vt.im};
            }
        }
    }
}

// Separable 3D inverse FFT of an n^3 array (x fastest) stored as floats (re, im): one axis at a
// time, each line gathered into a double buffer, transformed, written back. Lines are
// independent, so the result does not depend on threads.
void inverseFft3(std::vector<float>& data, int n)
{
    const std::vector<Complex> w = twiddles(n);
    const size_t nn = size_t(n);
    for (int axis = 0; axis < 3; ++axis) {
        const size_t stride = axis == 0 ? 1 : axis == 1 ? nn : nn * nn;
        // Lines are indexed by the two other coordinates (a, b); a parallel loop over b.
        parallelForEach(n, [&](int b) {
            std::vector<Complex> line(nn);
            for (int a = 0; a < n; ++a) {
                size_t base;
                if (axis == 0)
                    base = (size_t(b) * nn + size_t(a)) * nn;  // (y=a, z=b)
                else if (axis == 1)
                    base = size_t(b) * nn * nn + size_t(a);  // (x=a, z=b)
                else
                    base = size_t(b) * nn + size_t(a);  // (x=a, y=b)
                for (size_t i = 0; i < nn; ++i) {
                    const size_t k = 2 * (base + i * stride);
                    line[i] = {data[k], data[k + 1]};
                }
                inverseFft(line.data(), n, w);
                for (size_t i = 0; i < nn; ++i) {
                    const size_t k = 2 * (base + i * stride);
                    data[k] = float(line[i].re);
                    data[k + 1] = float(line[i].im);
                }
            }
        });
    }
}

inline int signedFrequency(int i, int n) { return i < n / 2 ? i : i - n; }

void checkResolution(int n, const char* who)
{
    if (!(n >= 16 && n <= 512 && (n & (n - 1)) == 0))
        throw std::invalid_argument(std::string(who) +
                                    ": resolution must be a power of two in [16, 512], got " +
                                    std::to_string(n));
}

}  // namespace

GridF gaussianRandomField(uint32_t seed, int n, double beta)
{
    checkResolution(n, "gaussianRandomField");
    if (!(beta >= 0.0 && beta <= 10.0))
        throw std::invalid_argument("gaussianRandomField: spectral slope must be in [0, 10], got " +
                                    std::to_string(beta));
    const uint32_t phaseSeed = deriveSeed(seed, 0x7e1du);
    std::vector<float> spectrum(size_t(2) * n * n * n, 0.0f);
    // Expected variance of the real part, sum A^2 / 2, accumulated per z plane and then over the
    // planes in order (deterministic whatever the thread count).
    std::vector<double> planeVariance(size_t(n), 0.0);
    const int kMax2 = (n / 2) * (n / 2);
    parallelForEach(n, [&](int iz) {
        const int kz = signedFrequency(iz, n);
        double variance = 0.0;
        for (int iy = 0; iy < n; ++iy) {
            const int ky = signedFrequency(iy, n);
            for (int ix = 0; ix < n; ++ix) {
                const int kx = signedFrequency(ix, n);
                const int k2 = kx * kx + ky * ky + kz * kz;
                if (k2 == 0 || k2 > kMax2) continue;  // no mean; a sphere of modes (isotropic)
                const double amplitude =
                    powDeterministic(double(k2), -0.25 * beta);  // |k|^(-beta/2)
                // The key depends on the wave vector only (|k| <= 256 < 512), not on n.
                const uint32_t key =
                    uint32_t(kx + 512) | (uint32_t(ky + 512) << 10) | (uint32_t(kz + 512) << 20);
                const double u =
                    double(hashMix(phaseSeed ^ hashMix(key)) >> 8) * (1.0 / 16777216.0);
                double s, c;
                sinCos2Pi(u, s, c);
                const size_t i = 2 * ((size_t(iz) * n + size_t(iy)) * n + size_t(ix));
                spectrum[i] = float(amplitude * c);
                spectrum[i + 1] = float(amplitude * s);
                variance += 0.5 * amplitude * amplitude;
            }
        }
        planeVariance[size_t(iz)] = variance;
    });
    double variance = 0.0;
    for (double v : planeVariance) variance += v;
    inverseFft3(spectrum, n);
    const float scale = float(1.0 / std::sqrt(variance));
    GridF field(n, n, n);
    std::vector<float>& out = field.values();
    for (size_t i = 0; i < out.size(); ++i) out[i] = spectrum[2 * i] * scale;
    return field;
}

double cloudFaceFade(double x, double y, double z)
{
    const double p[3] = {x, y, z};
    double fade = 1.0;
    for (double c : p) {
        const double s = smoothstep(0.0, 0.1, std::fmin(c, 1.0 - c));
        fade *= s * s;
    }
    return fade;
}

GridF turbulentCloud(const TurbulentCloudParams& params)
{
    const int n = params.resolution;
    checkResolution(n, "turbulentCloud");
    if (!(params.sigmaLn >= 0.0 && params.sigmaLn <= 5.0))
        throw std::invalid_argument("turbulentCloud: sigmaLn must be in [0, 5], got " +
                                    std::to_string(params.sigmaLn));
    if (!(params.cloudRadius > 0.0 && params.cloudRadius <= 1.0))
        throw std::invalid_argument("turbulentCloud: cloudRadius must be in (0, 1], got " +
                                    std::to_string(params.cloudRadius));
    if (!(params.densityCeiling > 1.0 && params.densityCeiling < 1e4))
        throw std::invalid_argument("turbulentCloud: densityCeiling must be in (1, 1e4), got " +
                                    std::to_string(params.densityCeiling));
    GridF cloud = gaussianRandomField(params.seed, n, params.spectralSlope);
    const double sigma = params.sigmaLn, cap = params.densityCeiling;
    std::vector<double> planeSum(size_t(n), 0.0);
    parallelForEach(n, [&](int z) {
        double sum = 0.0;
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                float& v = cloud.at(x, y, z);
                const double u = expDeterministic(sigma * double(v) - 0.5 * sigma * sigma);
                const double t = u / cap;
                const double capped = u / std::sqrt(1.0 + t * t);
                v = float(capped);
                sum += capped;
            }
        }
        planeSum[size_t(z)] = sum;
    });
    double total = 0.0;
    for (double s : planeSum) total += s;
    const double toMean = double(cloud.voxelCount()) / total;
    const double rc = params.cloudRadius;
    parallelForEach(n, [&](int z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const double px = (x + 0.5) / n, py = (y + 0.5) / n, pz = (z + 0.5) / n;
                const double dx = px - 0.5, dy = py - 0.5, dz = pz - 0.5;
                const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
                const double envelope = 1.0 - smoothstep(0.7 * rc, rc, r);
                float& v = cloud.at(x, y, z);
                v = float(double(v) * toMean * envelope * cloudFaceFade(px, py, pz));
            }
        }
    });
    return cloud;
}

}  // namespace nebula
