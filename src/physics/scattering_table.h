#pragma once
// Monte-Carlo scattering table P(tau_sct, theta) (thesis 2.5.2, eq. 2.8, and 3.3.1; Magnor et
// al. 2005 sec. 3), computed by our own photon tracer instead of the thesis's MATLAB script.
//
// What is tabulated. A "cell" is a homogeneous sphere of dust with albedo a and Henyey-Greenstein
// phase function g. A thin collimated beam of unit power enters it at a pole and, if it did not
// interact, would cross it along the diameter; the scattering depth along that diameter is
// tau_sct (so its extinction depth is tau_opt = tau_sct / a, extinction.h). Every photon that
// leaves the sphere after scattering at least once (any number of times: multiple scattering
// inside the cell is included) is recorded by the angle theta between its final direction and
// the beam. Then
//
//   P(tau_sct, theta) = (power leaving with direction in the bin of theta) / (bin solid angle),
//
// per unit incident power, in sr^-1. Properties the tests check:
//   - single-scattering limit: P -> tau_sct * p_HG(theta) as tau_sct -> 0 (the scattered power
//     is a (1 - exp(-tau_sct / a)) ~ tau_sct, spread by the phase function);
//   - energy: integral of P over the sphere + exp(-tau_sct / a) (unscattered) + absorbed = 1;
//     for a = 1 nothing is absorbed and the first two sum to 1;
//   - g = 0 and small tau_sct: isotropic. (At larger tau_sct even g = 0 is not isotropic: the
//     beam enters from one side, so light scattered backward escapes more easily than light
//     scattered deeper into the cell. That is the physics of the cell, not noise.)
// Eq. 2.8 then reads L_sct = L_ill * P(tau_sct, theta) per sample, theta being the angle between
// the direction of the light from the star and the direction toward the observer.
//
// Axes. Row i (tau axis) is one Monte-Carlo run at exactly tau_i:
//   log spacing:    tau_i = tauMin * (tauMax / tauMin)^(i / (tauBins - 1))
//   linear spacing: tau_i = tauMin + (tauMax - tauMin) * i / (tauBins - 1)
// Column j (theta axis) is the bin theta in [j, j + 1) * pi / thetaBins, uniform in theta (not in
// cos theta: resolution where the forward peak of HG is). Values are bin averages.
// As a texture (width thetaBins, height tauBins, row i at texel row i), tau_i and the centre of
// column j sit at texel centres: see tauTexCoord / thetaTexCoord, which a shader must mirror.
//
// Determinism. Each row is traced in chunks of kPhotonsPerChunk photons; chunk c of row i uses
// its own xoshiro256** generator seeded from (seed, i, c) by SplitMix64, whichever thread runs
// it, and chunk results are summed in chunk order. The table is bitwise identical for any thread
// count. Writing it to EXR is the app layer's job; this is the array and its metadata.
//
// Variance reduction (unbiased): the first interaction is forced inside the cell (weight
// 1 - exp(-tau_opt)); absorption is by survival weights (weight *= a per scattering), with
// Russian roulette once a weight falls below 1e-4 of its start.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nebula {

// xoshiro256** 1.0 (Blackman & Vigna 2018), seeded by SplitMix64 (Steele et al. 2014). Our own,
// so tables do not depend on a standard library's distributions.
uint64_t splitMix64(uint64_t& state);

class Xoshiro256 {
public:
    explicit Xoshiro256(uint64_t seed);
    uint64_t next();
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1), 53 random bits

private:
    uint64_t _s[4];
};

enum class TauSpacing { Log, Linear };

struct ScatteringTableParams {
    double g = 0.6;       // HG anisotropy (Magnor et al. 2005)
    double albedo = 0.6;  // a (Magnor et al. 2005)
    int tauBins = 64;
    int thetaBins = 180;
    double tauMin = 1e-3;  // scattering depth of row 0 (> 0 for log spacing)
    double tauMax = 10.0;  // scattering depth of the last row
    TauSpacing tauSpacing = TauSpacing::Log;
    uint64_t photonsPerTau = uint64_t(1) << 20;  // rounded up to whole chunks
    uint64_t seed = 1;
    int maxOrder = 0;  // 0: all scattering orders; k > 0: only light scattered at most k times
    int threads = 0;   // <= 0: std::thread::hardware_concurrency()
};

constexpr uint64_t kPhotonsPerChunk = 16384;
constexpr int kTrackedOrders = 16;  // escapedByOrder: orders 1 .. 15, and 16 or more

struct ScatteringTable {
    ScatteringTableParams params;
    uint64_t photonsPerRow = 0;
    std::vector<double> tau;           // tau_sct of each row
    std::vector<float> P;              // tauBins x thetaBins, P[i * thetaBins + j], sr^-1
    std::vector<float> standardError;  // 1-sigma Monte-Carlo error of each P entry, sr^-1
    // The part of P scattered exactly once (P_1 <= P), sr^-1: the direct light's phase function
    // of the cell, which multiple scattering (diffuse_light.h) adds the other orders to.
    std::vector<float> firstOrderP;
    // Per row, as fractions of the incident power:
    std::vector<double> unscattered;     // exp(-tau_sct / a), analytic
    std::vector<double> scattered;       // left after >= 1 scattering = sum_j P_ij dOmega_j
    std::vector<double> absorbed;        // absorbed in the cell (exact in expectation: roulette)
    std::vector<double> escapedByOrder;  // tauBins x kTrackedOrders: `scattered` by order

    int tauBins() const { return params.tauBins; }
    int thetaBins() const { return params.thetaBins; }
    float at(int i, int j) const { return P[size_t(i) * params.thetaBins + j]; }
    float firstOrderAt(int i, int j) const { return firstOrderP[size_t(i) * params.thetaBins + j]; }
    // The fraction of the incident power leaving after exactly `order` scatterings (1 ..
    // kTrackedOrders; the last holds all higher orders).
    double escaped(int row, int order) const
    {
        return escapedByOrder[size_t(row) * kTrackedOrders + (order - 1)];
    }
    double thetaEdge(int j) const;   // radians, j = 0 .. thetaBins
    double solidAngle(int j) const;  // of column j, sr
    // Texture coordinates (row / column k centred at (k + 0.5) / count), clamped to the centres
    // of the first and last rows / columns.
    double tauTexCoord(double tau_sct) const;
    double thetaTexCoord(double cosTheta) const;
    // Linear interpolation between row and column centres, clamped at the edge ones, as
    // GL_LINEAR with CLAMP_TO_EDGE samples the texture; below tau_0 the single-scattering limit
    // scales row 0 by tau_sct / tau_0.
    double lookup(double tau_sct, double cosTheta) const;
};

// Traces params.photonsPerTau photons for each row. Cost ~ rows x photons x (1 + mean number of
// scatterings); the default (64 rows x 2^20 photons, tau up to 10) takes ~10 s on two cores.
ScatteringTable buildScatteringTable(const ScatteringTableParams& params);

}  // namespace nebula
