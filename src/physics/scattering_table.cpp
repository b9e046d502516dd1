#include "physics/scattering_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <stdexcept>
#include <thread>

#include "physics/constants.h"
#include "physics/extinction.h"
#include "physics/parallel.h"
#include "physics/phase.h"

namespace nebula {

namespace {

constexpr double kRouletteThreshold = 1e-4;  // of the photon's starting weight
constexpr double kRouletteSurvival = 0.1;

uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

struct ChunkResult {
    std::vector<double> sum, sumSq;  // per theta bin: escaped weight, and its square per photon
    std::vector<double> sumFirst;    // per theta bin: escaped weight after one scattering
    double orders[kTrackedOrders] = {};
    double absorbed = 0.0;
};

// Photons of one chunk through the unit sphere (radius 1), entering at (0, 0, -1) along +z.
// sigma = tau_opt / 2: the extinction coefficient per unit length for a diameter of depth tau_opt.
void traceChunk(const ScatteringTableParams& p, double tauOpt, uint64_t photons, Xoshiro256& rng,
                ChunkResult& out)
{
    out.sum.assign(p.thetaBins, 0.0);
    out.sumSq.assign(p.thetaBins, 0.0);
    out.sumFirst.assign(p.thetaBins, 0.0);
    const double a = clampAlbedo(p.albedo);
    const double sigma = 0.5 * tauOpt;
    const double pInteract = -std::expm1(-tauOpt);  // probability of any interaction
    if (!(pInteract > 0.0)) return;
    for (uint64_t n = 0; n < photons; ++n) {
        // Forced first interaction: distance s along the diameter from the truncated
        // exponential on [0, 2), weight pInteract (the probability that it happens at all).
        const double s = -std::log1p(-rng.uniform() * pInteract) / sigma;
        glm::dvec3 pos(0.0, 0.0, -1.0 + s);
        glm::dvec3 dir(0.0, 0.0, 1.0);
        double w = pInteract;
        int order = 0;
        for (;;) {
            // Interaction: a fraction 1 - a is absorbed, a scatters (survival weights).
            out.absorbed += w * (1.0 - a);
            w *= a;
            ++order;
            if (p.maxOrder > 0 && order > p.maxOrder) break;  // higher orders not wanted
            if (w < kRouletteThreshold * pInteract) {
                if (rng.uniform() >= kRouletteSurvival) break;
                w /= kRouletteSurvival;
            }
            const double mu = sampleHenyeyGreenstein(rng.uniform(), p.g);
            dir = deflect(dir, mu, 2.0 * kPi * rng.uniform());
            // Distance to the sphere along dir from inside: t^2 + 2 b t + c = 0, c <= 0.
            const double b = glm::dot(pos, dir);
            const double c = glm::dot(pos, pos) - 1.0;
            const double tExit = -b + std::sqrt(std::max(0.0, b * b - c));
            const double free = -std::log(1.0 - rng.uniform()) / sigma;  // 1 - u in (0, 1]
            if (free >= tExit) {
                const double theta = std::acos(std::clamp(dir.z, -1.0, 1.0));
                const int j = std::min(p.thetaBins - 1, int(theta / kPi * p.thetaBins));
                out.sum[j] += w;
                out.sumSq[j] += w * w;
                if (order == 1) out.sumFirst[j] += w;
                out.orders[std::min(order, kTrackedOrders) - 1] += w;
                break;
            }
            pos += free * dir;
        }
    }
}

}  // namespace

uint64_t splitMix64(uint64_t& state)
{
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

Xoshiro256::Xoshiro256(uint64_t seed)
{
    uint64_t state = seed;
    for (uint64_t& s : _s) s = splitMix64(state);
}

uint64_t Xoshiro256::next()
{
    const uint64_t result = rotl(_s[1] * 5, 7) * 9;
    const uint64_t t = _s[1] << 17;
    _s[2] ^= _s[0];
    _s[3] ^= _s[1];
    _s[1] ^= _s[2];
    _s[0] ^= _s[3];
    _s[2] ^= t;
    _s[3] = rotl(_s[3], 45);
    return result;
}

double ScatteringTable::thetaEdge(int j) const { return kPi * j / params.thetaBins; }

double ScatteringTable::solidAngle(int j) const
{
    return 2.0 * kPi * (std::cos(thetaEdge(j)) - std::cos(thetaEdge(j + 1)));
}

double ScatteringTable::tauTexCoord(double tau_sct) const
{
    const int n = params.tauBins;
    if (n <= 1) return 0.5;
    double f;
    if (params.tauSpacing == TauSpacing::Log) {
        f = std::log(std::max(tau_sct, 1e-300) / params.tauMin) /
            std::log(params.tauMax / params.tauMin);
    } else {
        f = (tau_sct - params.tauMin) / (params.tauMax - params.tauMin);
    }
    return (std::clamp(f, 0.0, 1.0) * (n - 1) + 0.5) / n;
}

double ScatteringTable::thetaTexCoord(double cosTheta) const
{
    return std::acos(std::clamp(cosTheta, -1.0, 1.0)) / kPi;
}

double ScatteringTable::lookup(double tau_sct, double cosTheta) const
{
    const int n = params.tauBins, m = params.thetaBins;
    const double fr = std::clamp(tauTexCoord(tau_sct) * n - 0.5, 0.0, double(n - 1));
    const double fc = std::clamp(thetaTexCoord(cosTheta) * m - 0.5, 0.0, double(m - 1));
    const int r0 = std::min(int(fr), n - 1), r1 = std::min(r0 + 1, n - 1);
    const int c0 = std::min(int(fc), m - 1), c1 = std::min(c0 + 1, m - 1);
    const double wr = fr - r0, wc = fc - c0;
    auto row = [&](int r) { return (1.0 - wc) * at(r, c0) + wc * at(r, c1); };
    const double v = (1.0 - wr) * row(r0) + wr * row(r1);
    if (tau_sct < tau[0] && tau[0] > 0.0) return v * std::max(0.0, tau_sct) / tau[0];
    return v;
}

ScatteringTable buildScatteringTable(const ScatteringTableParams& params)
{
    if (params.tauBins < 1 || params.thetaBins < 1)
        throw std::invalid_argument("scattering table: tauBins and thetaBins must be >= 1");
    if (params.tauSpacing == TauSpacing::Log && !(params.tauMin > 0.0))
        throw std::invalid_argument("scattering table: log tau spacing needs tauMin > 0");
    if (params.tauMin < 0.0 || params.tauMax < params.tauMin)
        throw std::invalid_argument("scattering table: need 0 <= tauMin <= tauMax");

    ScatteringTable table;
    table.params = params;
    const int rows = params.tauBins, cols = params.thetaBins;
    const uint64_t chunks =
        std::max<uint64_t>(1, (params.photonsPerTau + kPhotonsPerChunk - 1) / kPhotonsPerChunk);
    table.photonsPerRow = chunks * kPhotonsPerChunk;
    table.tau.resize(rows);
    for (int i = 0; i < rows; ++i) {
        const double f = rows > 1 ? double(i) / (rows - 1) : 0.0;
        table.tau[i] = params.tauSpacing == TauSpacing::Log
                           ? params.tauMin * std::pow(params.tauMax / params.tauMin, f)
                           : params.tauMin + (params.tauMax - params.tauMin) * f;
    }

    // Work items (row, chunk), taken in any order by any thread; each has its own generator and
    // result slot, and the slots are summed in a fixed order below.
    const uint64_t items = uint64_t(rows) * chunks;
    std::vector<ChunkResult> results(items);
    ParallelOptions parallel;
    parallel.threads = params.threads;
    parallelFor(
        int64_t(items),
        [&](int64_t i) {
            const uint64_t item = uint64_t(i);
            const int row = int(item / chunks);
            const uint64_t chunk = item % chunks;
            uint64_t state = params.seed;
            state = splitMix64(state) ^ (uint64_t(row) << 40) ^ chunk;
            Xoshiro256 rng(splitMix64(state));
            traceChunk(params, tau_opt(table.tau[row], params.albedo), kPhotonsPerChunk, rng,
                       results[item]);
        },
        parallel);

    table.P.assign(size_t(rows) * cols, 0.0f);
    table.standardError.assign(size_t(rows) * cols, 0.0f);
    table.unscattered.resize(rows);
    table.scattered.assign(rows, 0.0);
    table.absorbed.assign(rows, 0.0);
    table.escapedByOrder.assign(size_t(rows) * kTrackedOrders, 0.0);
    const double nPhotons = double(table.photonsPerRow);
    table.firstOrderP.assign(size_t(rows) * cols, 0.0f);
    std::vector<double> sum(cols), sumSq(cols), sumFirst(cols);
    for (int i = 0; i < rows; ++i) {
        std::fill(sum.begin(), sum.end(), 0.0);
        std::fill(sumSq.begin(), sumSq.end(), 0.0);
        std::fill(sumFirst.begin(), sumFirst.end(), 0.0);
        for (uint64_t c = 0; c < chunks; ++c) {
            const ChunkResult& r = results[uint64_t(i) * chunks + c];
            if (r.sum.empty()) continue;  // tau = 0: nothing interacts
            for (int j = 0; j < cols; ++j) {
                sum[j] += r.sum[j];
                sumSq[j] += r.sumSq[j];
                sumFirst[j] += r.sumFirst[j];
            }
            for (int k = 0; k < kTrackedOrders; ++k)
                table.escapedByOrder[size_t(i) * kTrackedOrders + k] += r.orders[k] / nPhotons;
            table.absorbed[i] += r.absorbed / nPhotons;
        }
        for (int j = 0; j < cols; ++j) {
            const double mean = sum[j] / nPhotons;
            const double variance = std::max(0.0, sumSq[j] / nPhotons - mean * mean);
            const double omega = table.solidAngle(j);
            table.P[size_t(i) * cols + j] = float(mean / omega);
            table.firstOrderP[size_t(i) * cols + j] = float(sumFirst[j] / nPhotons / omega);
            table.standardError[size_t(i) * cols + j] =
                float(std::sqrt(variance / nPhotons) / omega);
            table.scattered[i] += mean;
        }
        table.unscattered[i] = std::exp(-tau_opt(table.tau[i], params.albedo));
    }
    return table;
}

}  // namespace nebula
