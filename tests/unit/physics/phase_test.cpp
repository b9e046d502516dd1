// Henyey-Greenstein phase function (Henyey & Greenstein 1941; thesis eq. 2.7): normalisation over
// the sphere, mean cosine, closed-form CDF, sampling statistics, and the |g| -> 1 extremes.
#include "physics/phase.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/geometric.hpp>
#include <vector>

#include "physics/constants.h"
#include "physics/quadrature.h"

using namespace nebula;

namespace {

// Integral of f(mu) over [lo, hi] (with lo or hi at the peak `peak`): 20-point Gauss-Legendre on
// panels whose width doubles away from the peak, from 1e-10 out. Each panel is smooth on its own
// scale, so the forward peak of HG at g = 0.999 (width (1 - g)^2 / g ~ 1e-6 in cos theta, height
// ~1.6e5 sr^-1) is resolved as well as the flat part: the error is ~1e-13 relative.
double integrateFromPeak(const std::function<double(double)>& f, double peak, double length)
{
    static std::vector<double> x, w;
    if (x.empty()) gaussLegendre(20, x, w);
    const double dir = peak > 0.0 ? -1.0 : 1.0;  // from the peak into [-1, 1]
    double sum = 0.0, a = 0.0, b = 1e-10;
    while (a < length) {
        b = std::min(b, length);
        for (int i = 0; i < 20; ++i) {
            const double s = 0.5 * (a + b) + 0.5 * (b - a) * x[i];
            sum += 0.5 * (b - a) * w[i] * f(peak + dir * s);
        }
        a = b;
        b *= 2.0;
    }
    return sum;
}

// Integral over the sphere of f(cos theta) peaked (if at all) at cos theta = +1 (g >= 0) or -1.
double sphereIntegral(const std::function<double(double)>& f, double g = 0.0)
{
    return 2.0 * kPi * integrateFromPeak(f, g >= 0.0 ? 1.0 : -1.0, 2.0);
}

// SplitMix64: a fixed-seed uniform generator local to this test (no std:: distributions, so the
// sample, and the test's verdict, are the same on every platform).
struct Uniform {
    uint64_t state;
    double operator()()
    {
        uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }
};

const double kGs[] = {-0.999, -0.99, -0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 0.9, 0.99, 0.999};

}  // namespace

TEST(Phase, HenyeyGreensteinIntegratesToOneOverTheSphere)
{
    for (double g : kGs) {
        const double total = sphereIntegral([g](double mu) { return henyeyGreenstein(mu, g); }, g);
        // Quadrature error ~1e-13 (see integrateFromPeak); 1e-10 is far below any real defect
        // (a wrong normalisation is off by 2 pi, a wrong exponent by O(g)).
        EXPECT_NEAR(total, 1.0, 1e-10) << "g = " << g;
    }
}

TEST(Phase, MeanCosineEqualsG)
{
    for (double g : kGs) {
        const double mean =
            sphereIntegral([g](double mu) { return mu * henyeyGreenstein(mu, g); }, g);
        EXPECT_NEAR(mean, g, 1e-10) << "g = " << g;  // same quadrature error as above
    }
}

TEST(Phase, IsotropicAndRayleighLimits)
{
    for (double mu : {-1.0, -0.3, 0.0, 0.7, 1.0})
        EXPECT_NEAR(henyeyGreenstein(mu, 0.0), 1.0 / (4.0 * kPi), 1e-17);  // exact formula
    EXPECT_NEAR(sphereIntegral([](double mu) { return rayleigh(mu); }), 1.0, 1e-10);
    EXPECT_NEAR(sphereIntegral([](double mu) { return mu * rayleigh(mu); }), 0.0, 1e-10);
    EXPECT_DOUBLE_EQ(rayleigh(1.0), 2.0 * rayleigh(0.0));  // (1 + mu^2): forward = 2 x sideways
}

TEST(Phase, ForwardScatteringForPositiveG)
{
    // g > 0 puts the peak at theta = 0, and g -> -g mirrors the function.
    EXPECT_GT(henyeyGreenstein(1.0, 0.6), henyeyGreenstein(-1.0, 0.6));
    for (double mu : {-0.9, -0.2, 0.4, 1.0})
        EXPECT_NEAR(henyeyGreenstein(mu, 0.6), henyeyGreenstein(-mu, -0.6), 1e-15);
    // Peak value (1 + g) / (4 pi (1 - g)^2): the closed form at cos theta = 1.
    EXPECT_NEAR(henyeyGreenstein(1.0, 0.6), 1.6 / (4.0 * kPi * 0.16), 1e-13);
}

TEST(Phase, CdfMatchesQuadratureOfTheDensity)
{
    for (double g : kGs) {
        EXPECT_EQ(henyeyGreensteinCdf(-1.0, g), 0.0);
        EXPECT_NEAR(henyeyGreensteinCdf(1.0, g), 1.0, 1e-14);  // a few roundings
        for (double mu : {-0.8, -0.1, 0.5, 0.95}) {
            // Integrate from the peak end and take the complement where the peak is at +1.
            const auto p = [g](double m) { return 2.0 * kPi * henyeyGreenstein(m, g); };
            const double numeric = g >= 0.0 ? 1.0 - integrateFromPeak(p, 1.0, 1.0 - mu)
                                            : integrateFromPeak(p, -1.0, mu + 1.0);
            EXPECT_NEAR(henyeyGreensteinCdf(mu, g), numeric, 1e-10) << "g " << g << " mu " << mu;
        }
    }
}

TEST(Phase, SamplingInvertsTheCdf)
{
    for (double g : kGs)
        for (double u : {0.0, 1e-9, 0.1, 0.5, 0.9, 1.0 - 1e-9}) {
            const double mu = sampleHenyeyGreenstein(u, g);
            // Round trip through the CDF; at |g| = 0.999 the CDF is steep near mu = 1
            // (dF/dmu ~ 1e3), so 1e-9 allows a few ulps of mu.
            EXPECT_NEAR(henyeyGreensteinCdf(mu, g), u, 1e-9) << "g " << g << " u " << u;
        }
    // g = 0 needs no branch: the formula is exactly the isotropic inverse CDF.
    for (double u : {0.0, 0.25, 0.5, 0.8125, 1.0})
        EXPECT_DOUBLE_EQ(sampleHenyeyGreenstein(u, 0.0), 2.0 * u - 1.0);
    // Tiny g: no cancellation (the textbook form divides by 2g and loses all digits here).
    EXPECT_NEAR(sampleHenyeyGreenstein(0.3, 1e-12), -0.4, 1e-11);
}

TEST(Phase, SampleHistogramMatchesDensityKolmogorovSmirnov)
{
    constexpr int kSamples = 200000;
    for (double g : {-0.6, 0.0, 0.6, 0.95}) {
        Uniform rng{12345};
        std::vector<double> mu(kSamples);
        double sum = 0.0, sumSq = 0.0;
        for (double& m : mu) {
            m = sampleHenyeyGreenstein(rng(), g);
            sum += m;
            sumSq += m * m;
        }
        std::sort(mu.begin(), mu.end());
        double d = 0.0;
        for (int i = 0; i < kSamples; ++i) {
            const double f = henyeyGreensteinCdf(mu[i], g);
            d = std::max({d, f - double(i) / kSamples, double(i + 1) / kSamples - f});
        }
        // Kolmogorov-Smirnov critical value at significance 0.001: 1.95 / sqrt(n) = 0.0044.
        // A sampler for -g, or for the cos-normalised eq. 2.7 misread, gives D ~ 0.3.
        EXPECT_LT(d, 1.95 / std::sqrt(double(kSamples))) << "g = " << g;
        // Sample mean cosine within 5 standard errors of g.
        const double mean = sum / kSamples;
        const double standardError = std::sqrt((sumSq / kSamples - mean * mean) / kSamples);
        EXPECT_NEAR(mean, g, 5.0 * standardError) << "g = " << g;
    }
}

TEST(Phase, NoNanOrInfAtTheExtremes)
{
    for (double g : {-1.5, -1.0, -0.999999, -0.999, 0.999, 0.999999, 1.0, 1.5}) {
        for (double mu : {-1.0000001, -1.0, -0.5, 0.0, 0.5, 1.0, 1.0000001}) {
            const double p = henyeyGreenstein(mu, g);
            EXPECT_TRUE(std::isfinite(p) && p >= 0.0) << "g " << g << " mu " << mu << " p " << p;
            const double f = henyeyGreensteinCdf(mu, g);
            EXPECT_TRUE(std::isfinite(f) && f >= 0.0 && f <= 1.0) << "g " << g << " mu " << mu;
        }
        for (double u : {0.0, 1e-300, 0.5, 1.0 - 1e-16, 1.0}) {
            const double mu = sampleHenyeyGreenstein(u, g);
            EXPECT_TRUE(std::isfinite(mu) && mu >= -1.0 && mu <= 1.0) << "g " << g << " u " << u;
        }
    }
    // |g| = 1 is clamped to kMaxAbsG: the peak is finite and as documented (~1.6e11 sr^-1).
    EXPECT_NEAR(henyeyGreenstein(1.0, 1.0) / 1.6e11, 1.0, 0.01);
}

// deflect (shared by the scattering table and the path tracer): the new direction is a unit
// vector at cos = mu from d, for every d including the poles the basis has no branch for.
TEST(Phase, DeflectKeepsTheCosineAndTheLength)
{
    const glm::dvec3 directions[] = {{0, 0, 1},
                                     {0, 0, -1},
                                     {1, 0, 0},
                                     {0, -1, 0},
                                     {1e-9, 0, -1.0},
                                     glm::normalize(glm::dvec3(1, 2, -3)),
                                     glm::normalize(glm::dvec3(-0.3, 0.1, 0.95))};
    for (const glm::dvec3& d : directions)
        for (double mu : {-1.0, -0.7, 0.0, 0.3, 0.999, 1.0})
            for (double phi : {0.0, 1.0, 0.5 * kPi, 3.0, 2.0 * kPi - 1e-9}) {
                const glm::dvec3 n = deflect(glm::normalize(d), mu, phi);
                EXPECT_NEAR(glm::length(n), 1.0, 1e-14);
                EXPECT_NEAR(glm::dot(n, glm::normalize(d)), mu, 1e-12);
            }
}
