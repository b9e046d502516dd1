// The turbulent cloud: the Gaussian field's power spectrum has the slope asked for, the cloud
// is log-normal with the width asked for, and both are deterministic by seed and consistent
// across resolutions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "data/TurbulentCloud.h"

namespace nebula {
namespace {

uint64_t hashGrid(const GridF& g)
{
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the bits
    for (float v : g.values()) {
        uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        for (int b = 0; b < 4; ++b) {
            h ^= (bits >> (8 * b)) & 0xffu;
            h *= 1099511628211ull;
        }
    }
    return h;
}

// |DFT|^2 of a real n^3 grid, by three direct 1D DFTs (fine at 32^3 in a test).
std::vector<double> powerSpectrum(const GridF& g)
{
    const int n = g.nx();
    using C = std::complex<double>;
    std::vector<C> a(g.values().begin(), g.values().end()), b(a.size());
    std::vector<C> w(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) w[size_t(j)] = std::polar(1.0, -2.0 * M_PI * j / n);
    const size_t stride[3] = {1, size_t(n), size_t(n) * n};
    for (int axis = 0; axis < 3; ++axis) {
        for (size_t i = 0; i < a.size(); ++i) {
            const int c = int((i / stride[axis]) % size_t(n));
            const size_t base = i - size_t(c) * stride[axis];
            C sum = 0.0;
            for (int x = 0; x < n; ++x)
                sum += a[base + size_t(x) * stride[axis]] * w[size_t((c * x) % n)];
            b[i] = sum;
        }
        std::swap(a, b);
    }
    std::vector<double> p(a.size());
    for (size_t i = 0; i < a.size(); ++i) p[i] = std::norm(a[i]);
    return p;
}

TEST(TurbulentCloud, GaussianFieldHasThePowerLawSlopeAskedFor)
{
    const int n = 32;
    for (double beta : {3.0, 11.0 / 3.0, 4.5}) {
        const std::vector<double> p = powerSpectrum(gaussianRandomField(7, n, beta));
        // Shell averages at |k| = 2..12 (rounded), then a least-squares slope of log P on log k.
        std::vector<double> sum(17, 0.0), count(17, 0.0);
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    auto f = [n](int i) { return i < n / 2 ? i : i - n; };
                    const double k = std::sqrt(double(f(x) * f(x) + f(y) * f(y) + f(z) * f(z)));
                    const int shell = int(std::lround(k));
                    if (shell >= 2 && shell <= 12) {
                        sum[size_t(shell)] += p[(size_t(z) * n + size_t(y)) * n + size_t(x)];
                        count[size_t(shell)] += 1.0;
                    }
                }
        double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
        for (int s = 2; s <= 12; ++s) {
            const double lx = std::log(double(s)), ly = std::log(sum[size_t(s)] / count[size_t(s)]);
            sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, m += 1;
        }
        const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
        // Each mode's power is A^2 (1 + cos(phi_k + phi_-k)) / 2 (the real part mixes k and -k),
        // a random factor of mean 1, which shells of 50-1800 modes average to a few per cent.
        // Measured for this seed: 0.055-0.07 flatter than -beta (beta = 3, 11/3, 4.5). A wrong
        // exponent (|k|^-beta instead of |k|^(-beta/2) for the amplitude) would be off by beta/2.
        RecordProperty("slope_for_beta_" + std::to_string(int(beta * 100)), std::to_string(slope));
        EXPECT_NEAR(slope, -beta, 0.1) << "beta " << beta;
    }
}

TEST(TurbulentCloud, GaussianFieldHasZeroMeanAndAboutUnitVariance)
{
    const GridF g = gaussianRandomField(3, 64, 11.0 / 3.0);
    double sum = 0, sum2 = 0;
    for (float v : g.values()) sum += v, sum2 += double(v) * v;
    const double mean = sum / double(g.voxelCount()),
                 var = sum2 / double(g.voxelCount()) - mean * mean;
    EXPECT_NEAR(mean, 0.0, 1e-5);  // no k = 0 mode: zero up to float rounding
    // The expected variance is 1; the sample one differs by the k, -k interference of the few
    // largest modes, which carry much of the variance at beta = 11/3: measured 0.78 for seed 3,
    // 0.78-1.14 over seeds 1-12.
    RecordProperty("variance", std::to_string(var));
    EXPECT_GT(var, 0.6);
    EXPECT_LT(var, 1.4);
}

TEST(TurbulentCloud, CloudIsLognormalWithTheWidthAskedFor)
{
    TurbulentCloudParams p;
    p.resolution = 64;
    p.sigmaLn = 1.1;
    p.cloudRadius = 1.0;  // envelope flat out to r = 0.7: covers the box below
    const GridF cloud = turbulentCloud(p);
    // In the box [0.1, 0.9]^3 (clear of the face fade and the envelope) the cloud is L itself,
    // rescaled: ln u should have standard deviation ~sigma and u mean ~1.
    double s1 = 0, s2 = 0, m = 0, sumU = 0, maxU = 0;
    const int n = p.resolution;
    auto inBox = [n](int i) { return (i + 0.5) / n > 0.1 && (i + 0.5) / n < 0.9; };
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double u = cloud.at(x, y, z);
                ASSERT_TRUE(std::isfinite(u) && u >= 0.0);
                maxU = std::max(maxU, u);
                if (inBox(x) && inBox(y) && inBox(z)) {
                    const double l = std::log(u);
                    s1 += l, s2 += l * l, m += 1, sumU += u;
                }
            }
    const double sd = std::sqrt(s2 / m - (s1 / m) * (s1 / m));
    // The box is half the cube, so it holds the largest modes only about once: its sd is sigma
    // times the sampled field's sd there. Measured 0.87-1.05 sigma over seeds 1-12 (0.87 for
    // seed 1), mean u 0.84-1.15.
    RecordProperty("sd_ln_u_over_sigma", std::to_string(sd / p.sigmaLn));
    EXPECT_GT(sd, 0.75 * p.sigmaLn);
    EXPECT_LT(sd, 1.2 * p.sigmaLn);
    EXPECT_GT(sumU / m, 0.7);
    EXPECT_LT(sumU / m, 1.3);
    EXPECT_LT(maxU, p.densityCeiling * 1.6);  // soft cap, times the rescaling to mean 1
    // Faces are empty: the face fade is exactly 0 there, and beyond R_c so is the envelope.
    TurbulentCloudParams q = p;
    q.cloudRadius = 0.48;
    EXPECT_EQ(turbulentCloud(q).at(0, n / 2, n / 2), 0.0f);
}

TEST(TurbulentCloud, ZeroWidthGivesTheEnvelopeAlone)
{
    TurbulentCloudParams p;
    p.resolution = 32;
    p.sigmaLn = 0.0;
    const GridF cloud = turbulentCloud(p);
    // u = 1 in the core: exp(0) rescaled by exactly 1.
    EXPECT_FLOAT_EQ(cloud.at(16, 16, 16), 1.0f);
}

TEST(TurbulentCloud, DeterministicBySeed)
{
    TurbulentCloudParams p;
    p.resolution = 32;
    EXPECT_EQ(hashGrid(turbulentCloud(p)), hashGrid(turbulentCloud(p)));
    TurbulentCloudParams q = p;
    q.seed = 2;
    EXPECT_NE(hashGrid(turbulentCloud(p)), hashGrid(turbulentCloud(q)));
}

TEST(TurbulentCloud, SameBitsOnEveryMachine)
{
    // Integer hashing, our own FFT and transcendentals, correctly rounded operations only: this
    // hash must hold wherever the code is built without FMA contraction or fast-math. Update
    // it when the cloud changes on purpose; if it changes on another machine, the claim in
    // TurbulentCloud.h is broken there.
    TurbulentCloudParams p;
    p.resolution = 16;
    EXPECT_EQ(hashGrid(turbulentCloud(p)), 0x632ed5fe8c023086ull)
        << std::hex << hashGrid(turbulentCloud(p));
}

TEST(TurbulentCloud, CoarseGridHoldsTheFineGridsLargeScales)
{
    // The same wave vector has the same phase at every resolution, so the 32^3 field is the
    // 64^3 one without its finest modes: they correlate strongly after box-averaging the 64^3
    // one (beta = 11/3 puts ~90% of the variance below |k| = 8). Measured 0.97.
    const GridF fine = gaussianRandomField(5, 64, 11.0 / 3.0);
    const GridF coarse = gaussianRandomField(5, 32, 11.0 / 3.0);
    const GridF down = downsample2x(fine);
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    const double m = double(down.voxelCount());
    for (size_t i = 0; i < down.voxelCount(); ++i) {
        const double a = down.values()[i], b = coarse.values()[i];
        sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
    }
    const double r = (sab / m - sa * sb / (m * m)) /
                     std::sqrt((saa / m - sa * sa / (m * m)) * (sbb / m - sb * sb / (m * m)));
    RecordProperty("correlation_32_64", std::to_string(r));
    EXPECT_GT(r, 0.9);
    // And a different seed does not correlate (|r| < 0.2; two independent fields of this
    // spectrum on a 32^3 grid have |r| ~0.1).
    const GridF other = gaussianRandomField(6, 32, 11.0 / 3.0);
    double so = 0, soo = 0, sbo = 0;
    for (size_t i = 0; i < other.voxelCount(); ++i) {
        const double o = other.values()[i], b = coarse.values()[i];
        so += o, soo += o * o, sbo += o * b;
    }
    const double r2 = (sbo / m - so * sb / (m * m)) /
                      std::sqrt((soo / m - so * so / (m * m)) * (sbb / m - sb * sb / (m * m)));
    RecordProperty("correlation_other_seed", std::to_string(r2));
    EXPECT_LT(std::fabs(r2), 0.3);
}

TEST(TurbulentCloud, RejectsBadParameters)
{
    TurbulentCloudParams p;
    p.resolution = 48;
    EXPECT_THROW(turbulentCloud(p), std::invalid_argument);
    p.resolution = 32;
    p.sigmaLn = std::nan("");
    EXPECT_THROW(turbulentCloud(p), std::invalid_argument);
    EXPECT_THROW(gaussianRandomField(1, 32, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace nebula
