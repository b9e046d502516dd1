#include "data/HiiRegionGenerator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "data/DirectionMap.h"
#include "data/HiiRegionModel.h"
#include "data/IonizedEmission.h"
#include "data/Noise.h"
#include "data/ParallelFor.h"
#include "data/TurbulentCloud.h"

namespace nebula {

namespace {

void require(bool ok, const char* what, double value)
{
    if (!ok) {
        std::ostringstream message;
        message << "HII-region generator: " << what << ", got " << value;
        throw std::invalid_argument(message.str());
    }
}

// Per ray: the front radius, the swept-up mass per steradian and the shell thickness, all in
// cube edges (mass in n0 x edge^3).
enum Ray { FrontR, ShellMass, ShellDelta, RayFields };
using RayMap = DirectionMap<RayFields>;

// tan of the opening cone's half-angle (8.5 degrees): fingers narrower than ~0.3 R across are
// removed. Chosen by eye on slices at 128^3: 0.05 left thin radial spikes of ionised gas.
constexpr double kFingerConeTan = 0.15;

// The largest finite half float is 65504: a brighter voxel would become infinity in the file.
constexpr float kHalfSafeMax = 65000.0f;

struct Fronts {
    RayMap map;
    double medianFront = 0.0;
    double breakoutFraction = 0.0;
};

// The cloud along one ray: u at the midpoints of half-voxel steps (midpoint rule: a uniform
// cloud's integral of r^2 dr is exact to h^2 / (4 r^2) relative).
struct RayWalk {
    double d[3];
    double exitR;  // where the ray leaves the cube
    double h;
    RayWalk(const glm::vec3& direction, int n) : h(0.5 / n)
    {
        const glm::vec3 dv = glm::normalize(direction);
        d[0] = dv.x, d[1] = dv.y, d[2] = dv.z;
        exitR = 0.5 / std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
    }
    // Trilinear, GL_LINEAR + CLAMP_TO_EDGE as sampleTrilinear (Grid3.h), for points inside the
    // cube: the march's inner loop, without the general version's range guards.
    static double sample(const GridF& g, double x, double y, double z)
    {
        const int n = g.nx();
        int i[3], j[3];
        double f[3];
        const double p[3] = {x * n - 0.5, y * n - 0.5, z * n - 0.5};
        for (int a = 0; a < 3; ++a) {
            const double fl = std::floor(p[a]);
            const int k = int(fl);
            f[a] = p[a] - fl;
            i[a] = k < 0 ? 0 : (k > n - 1 ? n - 1 : k);
            j[a] = k + 1 < 0 ? 0 : (k + 1 > n - 1 ? n - 1 : k + 1);
        }
        const float* v = g.values().data();
        const size_t nn = size_t(n);
        auto at = [&](int xx, int yy, int zz) {
            return double(v[(size_t(zz) * nn + size_t(yy)) * nn + size_t(xx)]);
        };
        const double c00 =
            at(i[0], i[1], i[2]) + f[0] * (at(j[0], i[1], i[2]) - at(i[0], i[1], i[2]));
        const double c10 =
            at(i[0], j[1], i[2]) + f[0] * (at(j[0], j[1], i[2]) - at(i[0], j[1], i[2]));
        const double c01 =
            at(i[0], i[1], j[2]) + f[0] * (at(j[0], i[1], j[2]) - at(i[0], i[1], j[2]));
        const double c11 =
            at(i[0], j[1], j[2]) + f[0] * (at(j[0], j[1], j[2]) - at(i[0], j[1], j[2]));
        const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
        return c0 + f[2] * (c1 - c0);
    }
    // Calls visit(r, step, rm, u) for each step until it returns false or the ray leaves.
    template <class Visit>
    void walk(const GridF& cloud, Visit visit) const
    {
        for (double r = 0.0; r < exitR; r += h) {
            const double step = std::min(h, exitR - r);
            const double rm = r + 0.5 * step;
            const double u = sample(cloud, 0.5 + d[0] * rm, 0.5 + d[1] * rm, 0.5 + d[2] * rm);
            if (!visit(r, step, rm, u)) return;
        }
    }
};

// Directions on two cones, of half-angles atan(t) and atan(t / 2), around d, and d itself: a
// disc-like neighbourhood on the sphere (one ring would let fingers slip between its taps).
std::array<glm::vec3, 17> coneTaps(const glm::vec3& direction, float t)
{
    const glm::vec3 d = glm::normalize(direction);
    const glm::vec3 helper = std::fabs(d.x) < 0.6f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 e1 = glm::normalize(glm::cross(d, helper)), e2 = glm::cross(d, e1);
    const float c = 0.70710678f, a = 0.38268343f, b = 0.92387953f;  // cos 45, sin/cos 22.5 deg
    const float ring[8][2] = {{1, 0}, {c, c}, {0, 1}, {-c, c}, {-1, 0}, {-c, -c}, {0, -1}, {c, -c}};
    const float inner[8][2] = {{b, a},   {a, b},   {-a, b}, {-b, a},
                               {-b, -a}, {-a, -b}, {a, -b}, {b, -a}};
    std::array<glm::vec3, 17> taps;
    taps[0] = d;
    for (int i = 0; i < 8; ++i) {
        taps[size_t(1 + i)] = d + t * (ring[i][0] * e1 + ring[i][1] * e2);
        taps[size_t(9 + i)] = d + 0.5f * t * (inner[i][0] * e1 + inner[i][1] * e2);
    }
    return taps;
}

// Morphological opening of the front radius over directions (a minimum, then a maximum, over a
// cone) and a light average over the inner cone: it removes ionised fingers narrower than the
// cone, which a ray-by-ray balance makes wherever a ray threads a thin low-density channel to
// the cloud's edge. Real fronts are smoother on that scale (the ionised gas expands sideways
// into such a channel's walls at ~c_s); pillars and shadows, narrow *inward* dents, survive the
// opening, which never moves a front outward.
void openFronts(RayMap& map, float coneTan)
{
    RayMap a = map, b = map;
    auto filter = [&](const RayMap& from, RayMap& to, float t, int op) {
        parallelForEach(map.nodeCount(), [&](int k) {
            const std::array<glm::vec3, 17> taps = coneTaps(from.direction(k), t);
            float m = from.node(k)[FrontR], sum = 0.0f;
            for (const glm::vec3& tap : taps) {
                const float v = from(tap)[FrontR];
                m = op == 0 ? std::min(m, v) : std::max(m, v);
                sum += v;
            }
            to.node(k)[FrontR] = op == 2 ? sum / float(taps.size()) : m;
        });
    };
    filter(map, a, coneTan, 0);       // erosion
    filter(a, b, coneTan, 1);         // dilation: b is the opening, <= map everywhere
    filter(b, a, 0.3f * coneTan, 2);  // rounds the polygon corners the cone leaves
    for (int k = 0; k < map.nodeCount(); ++k)
        map.node(k)[FrontR] = std::min(a.node(k)[FrontR], map.node(k)[FrontR]);
}

Fronts marchFronts(const GridF& cloud, double budget, double s, double deltaScale, double minDelta,
                   double openingRadius)
{
    const int n = cloud.nx();
    // Nodes about as far apart as voxels at the cube's half-edge: shadows stay voxel-sharp.
    Fronts out{RayMap(std::clamp(n / 2 + 1, 17, 257))};
    RayMap& map = out.map;
    const size_t count = size_t(map.nodeCount());
    // Solid angle per node, ~1/|d|^3 for a node d on the cube map (face at distance 1).
    std::vector<double> solidAngle(count);
    for (size_t k = 0; k < count; ++k) {
        const glm::vec3 d = map.direction(int(k));
        const double len = glm::length(d);
        solidAngle[k] = 1.0 / (len * len * len);
    }
    std::vector<unsigned char> escaped(count, 0);
    std::vector<double> used(count, 0.0);
    // The photons of the fingers the opening cuts off are handed back to the whole front, as
    // sideways flow and diffuse photons would spread them: the budget is raised until the
    // rays that do not break out use it all (to 0.5%; two or three rounds).
    double scale = 1.0;
    for (int round = 0; round < 4; ++round) {
        const double b = budget * scale;
        // Pass 1: the front, where the recombinations along the ray use up the budget; the
        // crossing is interpolated within the step.
        parallelForEach(map.nodeCount(), [&](int k) {
            const RayWalk ray(map.direction(k), n);
            double cost = 0.0, front = ray.exitR;
            bool stopped = false;
            ray.walk(cloud, [&](double r, double step, double rm, double u) {
                const double c = u * u * rm * rm * step;
                if (cost + c >= b) {
                    front = r + (c > 0.0 ? (b - cost) / c : 0.0) * step;
                    stopped = true;
                    return false;
                }
                cost += c;
                return true;
            });
            map.node(k) = {float(front), 0.0f, 0.0f};
            escaped[size_t(k)] = stopped ? 0 : 1;
        });
        if (openingRadius <= 0.0) break;
        openFronts(map, float(openingRadius));
        // Photons used up to the opened fronts, against the (unscaled) budget, over the rays
        // that keep their photons.
        parallelForEach(map.nodeCount(), [&](int k) {
            const RayWalk ray(map.direction(k), n);
            const double front = map.node(k)[FrontR];
            double cost = 0.0;
            ray.walk(cloud, [&](double r, double step, double rm, double u) {
                cost += u * u * rm * rm * std::min(step, front - r);
                return r + step < front;
            });
            used[size_t(k)] = cost;
        });
        double spent = 0.0, owed = 0.0;
        for (size_t k = 0; k < count; ++k) {
            if (escaped[k]) continue;
            spent += solidAngle[k] * used[k];
            owed += solidAngle[k] * budget;
        }
        if (spent <= 0.0 || std::fabs(spent / owed - 1.0) < 0.005) break;
        scale *= owed / spent;
    }
    // Pass 2: the mass inside the front, of which the dilution sweeps (1 - s) up.
    std::vector<float> fronts(count);
    std::vector<unsigned char> brokeOut(count, 0);
    parallelForEach(map.nodeCount(), [&](int k) {
        const RayWalk ray(map.direction(k), n);
        const double front = map.node(k)[FrontR];
        double mass = 0.0;
        ray.walk(cloud, [&](double r, double step, double rm, double u) {
            mass += u * rm * rm * std::min(step, front - r);
            return r + step < front;
        });
        const double swept = (1.0 - s) * mass;
        // (H6) per ray: Delta = M / (r_f^2 n_sh), n_sh = s c_s^2 / c_n^2 in units of n0.
        const double delta = front > 0.0 ? deltaScale * swept / (front * front) : 0.0;
        map.node(k) = {float(front), float(swept), float(std::max(delta, minDelta))};
        fronts[size_t(k)] = float(front);
        brokeOut[size_t(k)] = front >= ray.exitR * (1.0 - 1e-6) ? 1 : 0;
    });
    std::vector<float> sorted = fronts;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    out.medianFront = sorted[sorted.size() / 2];
    size_t broke = 0;
    for (unsigned char b : brokeOut) broke += b;
    out.breakoutFraction = double(broke) / double(brokeOut.size());
    return out;
}

GridF buildCloud(const HiiRegionParams& p)
{
    checkHiiRegionParams(p);
    TurbulentCloudParams c;
    c.seed = p.seed;
    c.resolution = p.resolution;
    c.sigmaLn = hii::lognormalSigma(p.mach, kTurbulenceDrivingB);
    c.spectralSlope = p.spectralSlope;
    c.cloudRadius = p.cloudRadius;
    return turbulentCloud(c);
}

}  // namespace

void checkHiiRegionParams(const HiiRegionParams& p)
{
    const int n = p.resolution;
    require(n >= 16 && n <= 512 && (n & (n - 1)) == 0,
            "resolution must be a power of two in [16, 512]", n);
    // Every check is a conjunction of comparisons, so NaN fails it too.
    require(p.sizePc > 0.0 && p.sizePc <= 1e4, "size must be in (0, 1e4] pc", p.sizePc);
    require(p.ionizingPhotonRate >= 1e40 && p.ionizingPhotonRate <= 1e54,
            "ionising photon rate Q must be in [1e40, 1e54] s^-1", p.ionizingPhotonRate);
    require(p.cloudDensity >= 1e-3 && p.cloudDensity <= 1e8,
            "cloud density n0 must be in [1e-3, 1e8] cm^-3", p.cloudDensity);
    require(p.mach >= 0.0 && p.mach <= 100.0, "Mach number must be in [0, 100]", p.mach);
    require(p.spectralSlope >= 2.0 && p.spectralSlope <= 6.0, "spectral slope must be in [2, 6]",
            p.spectralSlope);
    require(p.soundSpeedKms > 0.0 && p.soundSpeedKms <= 1000.0,
            "ionised sound speed must be in (0, 1000] km/s", p.soundSpeedKms);
    require(p.shellSoundSpeedKms > 0.0 && p.shellSoundSpeedKms <= p.soundSpeedKms,
            "shell sound speed must be in (0, ionised sound speed] km/s", p.shellSoundSpeedKms);
    require(p.cloudRadius > 0.0 && p.cloudRadius <= 1.0, "cloud radius must be in (0, 1]",
            p.cloudRadius);
    require(p.oiiiFraction >= 0.0 && p.oiiiFraction <= 10.0, "oiii fraction must be in [0, 10]",
            p.oiiiFraction);
    require(p.emissionStrength >= 0.0 && p.emissionStrength < 1e6,
            "emission strength must be in [0, 1e6)", p.emissionStrength);
}

std::vector<double> hiiTimeStepsMyr(int steps, double startMyr, double spanMyr)
{
    require(steps >= 1 && steps <= 100000, "time steps must be in [1, 100000]", steps);
    require(startMyr >= 0.0 && startMyr <= 1e3, "start time must be in [0, 1000] Myr", startMyr);
    require(spanMyr >= 0.0 && spanMyr <= 1e3, "time span must be in [0, 1000] Myr", spanMyr);
    std::vector<double> times(size_t(steps), startMyr);
    for (int i = 1; i < steps; ++i)
        times[size_t(i)] = i == steps - 1 ? startMyr + spanMyr
                                          : startMyr + spanMyr * double(i) / double(steps - 1);
    return times;
}

HiiRegionGenerator::HiiRegionGenerator(const HiiRegionParams& params)
    : HiiRegionGenerator(params, buildCloud(params))
{
}

HiiRegionGenerator::HiiRegionGenerator(const HiiRegionParams& params, GridF cloud)
    : _params(params), _cloud(std::move(cloud))
{
    checkHiiRegionParams(params);
    const int n = params.resolution;
    if (_cloud.nx() != n || _cloud.ny() != n || _cloud.nz() != n)
        throw std::invalid_argument(
            "HII-region generator: the cloud must be a cube of the resolution " +
            std::to_string(n));
    for (float v : _cloud.values())
        if (!(v >= 0.0f && v < 1e30f))
            throw std::invalid_argument(
                "HII-region generator: cloud densities must be finite and >= 0");
    _stromgrenPc = hii::stromgrenRadiusPc(params.ionizingPhotonRate, params.cloudDensity);
    for (float v : _cloud.values()) _cloudSum += v;
}

double HiiRegionGenerator::spitzerRadiusPc(double tMyr) const
{
    return hii::spitzerRadiusPc(_stromgrenPc, _params.soundSpeedKms, tMyr);
}

NebulaVolume HiiRegionGenerator::generate(double tMyr, HiiStepReport* report) const
{
    require(tMyr >= 0.0 && tMyr <= 1e3, "time must be in [0, 1000] Myr", tMyr);
    const HiiRegionParams& p = _params;
    const int n = p.resolution;
    const double L = p.sizePc;
    const double R = spitzerRadiusPc(tMyr);  // pc
    const double s = hii::ionizedDensityRatio(_stromgrenPc, R);
    const double Rc = R / L;  // cube edges
    const double budget = Rc * Rc * Rc / 3.0;
    const double cRatio = p.shellSoundSpeedKms / p.soundSpeedKms;
    const double deltaScale = cRatio * cRatio / s;  // (H6): c_n^2 / (s c_s^2)
    const double voxel = 1.0 / n;
    // The opening cone: two voxels wide at the Spitzer radius, at least two map nodes.
    // The opening cone is a fixed angle, so every resolution sees the same fronts; at least two
    // map nodes wide on coarse grids.
    const double opening = std::max(kFingerConeTan, 8.0 / n);
    const Fronts fronts = marchFronts(_cloud, budget, s, deltaScale, voxel, opening);
    const RayMap& map = fronts.map;

    VolumeLevel level;
    level.density = GridF(n, n, n);
    level.emission = GridF(n, n, n);
    level.oiii = GridF(n, n, n);
    // The front's soft edge: +-0.75 voxel, as a box filter of one voxel would blur a step; the
    // half-maximum of the emission stays exactly at r_f.
    const double edge = 0.75 * voxel;
    const double oiiiRadius = p.oiiiFraction * Rc;
    const double e0 = p.emissionStrength;
    std::vector<double> planeMass(size_t(n), 0.0);
    parallelForEach(n, [&](int z) {
        double mass = 0.0;
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const double px = (x + 0.5) / n, py = (y + 0.5) / n, pz = (z + 0.5) / n;
                const glm::vec3 q(float(px - 0.5), float(py - 0.5), float(pz - 0.5));
                const double r = std::sqrt((px - 0.5) * (px - 0.5) + (py - 0.5) * (py - 0.5) +
                                           (pz - 0.5) * (pz - 0.5));
                const RayMap::Values ray = map(q);
                const double front = ray[FrontR], swept = ray[ShellMass], delta = ray[ShellDelta];
                const double u = _cloud.at(x, y, z);
                const double ionized = 1.0 - smoothstep(front - edge, front + edge, r);
                const double ne = s * u;
                double rho = ionized * ne + (1.0 - ionized) * u;
                const double xi = (r - front) / delta;
                if (xi > 0.0 && xi < 40.0 && swept > 0.0) {
                    // x e^-x normalised over r^2 dr: integral = Delta (r_f^2 + 4 r_f Delta + 6
                    // Delta^2).
                    const double norm =
                        delta * (front * front + 4.0 * front * delta + 6.0 * delta * delta);
                    rho += cloudFaceFade(px, py, pz) * swept * xi * expDeterministic(-xi) / norm;
                }
                const double e = std::min(double(kHalfSafeMax), e0 * ionized * ne * ne);
                level.density.at(x, y, z) = std::min(kHalfSafeMax, float(rho));
                level.emission.at(x, y, z) = float(e);
                // Neutral voxels (most of them) skip the exp: 0 times the weight is 0 anyway.
                level.oiii.at(x, y, z) = e > 0.0 ? float(e * oiiiWeight(r, oiiiRadius)) : 0.0f;
                mass += double(level.density.at(x, y, z));
            }
        }
        planeMass[size_t(z)] = mass;
    });
    double mass = 0.0;
    for (double m : planeMass) mass += m;

    if (report) {
        report->timeMyr = tMyr;
        report->spitzerRadiusPc = R;
        report->ionizedDensityRatio = s;
        report->medianFrontPc = fronts.medianFront * L;
        report->breakoutFraction = fronts.breakoutFraction;
        report->shellThicknessPc =
            hii::shellThicknessFraction(_stromgrenPc, R, p.shellSoundSpeedKms, p.soundSpeedKms) * R;
        report->massRatio = _cloudSum > 0.0 ? mass / _cloudSum : 1.0;
    }
    NebulaVolume volume;
    volume.levels.push_back(std::move(level));
    buildMipPyramid(volume, 16);
    return volume;
}

}  // namespace nebula
