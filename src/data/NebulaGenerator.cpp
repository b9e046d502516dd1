#include "data/NebulaGenerator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "data/DirectionMap.h"
#include "data/IonizedEmission.h"
#include "data/Noise.h"
#include "data/ParallelFor.h"

namespace nebula {

namespace {

// Independent noise streams of one seed; the numbers only need to differ.
enum Stream : uint32_t { Warp = 1, Dust, Lanes, ShellShape, CavityShape, EnvelopeShape, CloudSide };

// Large-scale shapes, as functions of direction, normalised to unit rms (fbm's rms is ~0.17)
// so that amplitudes in the generator read directly as fractions of a radius.
enum Shape { ShellR, CavityR, EnvelopeR, Side, ShapeCount };
using ShapeMap = DirectionMap<ShapeCount>;

ShapeMap buildShapeMap(uint32_t seed)
{
    // 65 nodes per face edge: ~1.4 degrees apart, under a voxel on the shell even at 256^3.
    ShapeMap map(65);
    const FbmSettings low{3, 1.4f, 2.0f, 0.5f, 0.0f};
    const FbmSettings veryLow{2, 0.7f, 2.0f, 0.5f, 0.0f};
    const float toUnit = 1.0f / 0.17f;
    const Fbm fields[ShapeCount] = {
        Fbm(deriveSeed(seed, ShellShape), low), Fbm(deriveSeed(seed, CavityShape), low),
        Fbm(deriveSeed(seed, EnvelopeShape), low), Fbm(deriveSeed(seed, CloudSide), veryLow)};
    parallelForEach(map.nodeCount(), [&](int k) {
        const glm::vec3 d = glm::normalize(map.direction(k));
        for (int f = 0; f < ShapeCount; ++f) map.node(k)[f] = toUnit * fields[f](d);
    });
    return map;
}

// The gas density as a continuous function of position in the unit cube. Every level samples
// it at voxel centres with noise octaves above the level's Nyquist limit faded out, so a coarse
// level is a filtered version of a fine one and not a different cloud.
class DensityField {
public:
    // `resolution`: voxels per cube edge of the grid that samples the field; it sets the noise
    // band limit and the least width of sharp edges. `shapes` must outlive the field.
    DensityField(const GeneratorParams& params, const ShapeMap& shapes, int resolution)
        : _p(params),
          _edge(1.0 / resolution),
          _shapes(shapes),
          // The warp is low-frequency: two octaves from 0.6 x the base frequency (a third
          // costs 8% of the generator and is lost among the dust's own fine octaves).
          _warp(deriveSeed(params.seed, Warp),
                {2, float(params.baseFrequency) * 0.6f, 2.0f, 0.5f, 0.5f * resolution}),
          // Gain 0.62 (above the 0.5 of smooth clouds) keeps power in the fine octaves: sharp
          // filaments and knots.
          _dust(deriveSeed(params.seed, Dust),
                {params.octaves, float(params.baseFrequency), 2.0f, 0.62f, 0.5f * resolution}),
          // Dust lanes: the zero set of a smooth two-octave field, i.e. large curved sheets.
          _lanes(deriveSeed(params.seed, Lanes),
                 {2, float(params.baseFrequency) * 0.8f, 2.0f, 0.4f, 0.5f * resolution})
    {
    }

    double operator()(const glm::vec3& p) const
    {
        const double turb = _p.turbulence;
        // A zero thickness means the thinnest shell a grid shows, not a division by zero.
        const double thick = std::max(_p.shellThickness, 1e-3);

        // Domain warp: a low-frequency displacement bends the noise into swirls and drags the
        // shell into lobes, as supersonic turbulence does. The shell is bent less than the
        // dust, so it stays one coherent, limb-brightened bubble.
        const glm::vec3 q = p - glm::vec3(0.5f);
        const glm::vec3 w = _warp.sample3(p);
        const glm::vec3 qDust = q + w * float(0.35 * turb);
        const glm::vec3 qShell = q + w * float(0.12 * turb);
        const double r = glm::length(qShell);
        const ShapeMap::Values shape = _shapes(qShell);

        // Outside the envelope, a little beyond the shell, there is nothing: skip the costly
        // dust noise (~60% of the cube at the default radii).
        const double envelopeR = (_p.shellRadius + 0.12) * (1.0 + 0.12 * shape[EnvelopeR]);
        const double envelope = 1.0 - smoothstep(envelopeR - 0.14, envelopeR + 0.06, r);
        if (envelope <= 0.0) return 0.0;

        // Turbulent dust: smooth fBm plus ridges (filaments and sheets), thresholded so the
        // cloud has gaps and edges instead of filling space like fog; denser on one side, as
        // when a star is born at the edge of its molecular cloud.
        const FbmRidged n = _dust.sampleRidged(qDust);
        const double v = n.fbm / 0.16 + turb * 1.6 * (n.ridged - 0.63) / 0.134 + 0.6 * shape[Side];
        // Zero below the threshold, rising smoothly (x^2) with no plateau; the soft ceiling
        // below bounds the densest clumps.
        const double x = std::max(v - kCoverLow, 0.0) / (kCoverHigh - kCoverLow);
        // Lanes: thin dense sheets where the lane field crosses zero (~0.035 thick), broken up
        // where the cloud is thin; seen edge-on against the glow they are the dark lanes
        // across real emission nebulae.
        const double laneDistance = std::fabs(_lanes(qDust)) / kLaneWidth;
        const double lane = laneDistance < 1.0 ? (1.0 - laneDistance) * (1.0 - laneDistance) : 0.0;
        const double ambient = kAmbient * x * x + kLane * lane * smoothstep(-1.0, 0.5, v);

        // Radial structure: a hot, nearly empty cavity; the swept-up shell with a sharp inner
        // face and a gradual outer one; the parent cloud, inside the envelope.
        const double shellR = _p.shellRadius * (1.0 + 0.12 * shape[ShellR]);
        const double cavityR = _p.cavityRadius * (1.0 + 0.15 * shape[CavityR]);
        // Where the cloud was densest the wind has pushed the shell less far: the inner face
        // follows the clumps, leaving fingers and knots that reach in toward the star.
        const double innerR = std::max(shellR - thick * (0.5 + 0.35 * v), cavityR);
        // The inner face is sharp, but never sharper than ~a voxel: a point-sampled step would
        // alias on coarse grids where a box filter would blur it.
        const double inner = smoothstep(innerR - std::max(0.15 * thick, _edge),
                                        innerR + std::max(0.1 * thick, _edge), r);
        const double outer = smoothstep(shellR + 0.3 * thick, shellR + 1.5 * thick, r);
        const double cavityGas = 0.05 + 0.2 * smoothstep(cavityR, innerR, r);
        // The shell is swept-up cloud, so it keeps the cloud's clumps, and a floor so the star
        // is enclosed by gas in (almost) every direction.
        const double shellGas = _p.shellDensity * (ambient + kShellFloor);
        const double radial = (1.0 - inner) * cavityGas * (ambient + kShellFloor) +
                              inner * ((1.0 - outer) * shellGas + outer * ambient);

        // Soft ceiling (linear for small values, tending to kDensityCeiling): dense cores are
        // small in reality too, and a renderer wants rho within ~[0, 3].
        const double raw = radial * envelope * faceFade(p);
        const double t = raw / kDensityCeiling;
        return raw / std::sqrt(1.0 + t * t);
    }

private:
    static constexpr double kDensityCeiling = 3.0;
    static constexpr double kAmbient = 2.0;
    static constexpr double kShellFloor = 0.15;
    static constexpr double kCoverLow = -0.5, kCoverHigh = 2.5;
    static constexpr double kLane = 1.5, kLaneWidth = 0.035;

    // Exactly 0 on the cube faces and flat zero-slope there, so no box edge can show.
    static double faceFade(const glm::vec3& p)
    {
        double fade = 1.0;
        for (int a = 0; a < 3; ++a) {
            const double s = smoothstep(0.0, 0.12, std::min(p[a], 1.0f - p[a]));
            fade *= s * s;
        }
        return fade;
    }

    GeneratorParams _p;
    double _edge;
    const ShapeMap& _shapes;
    Fbm _warp, _dust, _lanes;
};

// The ionisation front: along each ray from the star (at the cube centre) the star's ionising
// photons are used up by recombinations, n_e n_p ~ rho^2 per volume, i.e. rho^2 r^2 dr per
// solid angle (the Stromgren sphere, in each direction separately). The front therefore sits
// close to the star behind dense clumps, which cast shadows, and far out where gas is thin.
using FrontMap = DirectionMap<1>;

FrontMap buildFrontMap(const GeneratorParams& params, const ShapeMap& shapes)
{
    // The march samples the density with a fixed band limit, so every resolution sees the same
    // front; 33 nodes per face edge (~2.8 degrees) keep it cheap next to the voxel pass.
    const DensityField density(params, shapes, 64);
    FrontMap map(33);
    // Photons enough for a uniform cloud of density 0.45 out to the shell radius. This sets
    // how deep the front eats into the shell: a skin ~0.01-0.02 thick, resolved at 64^3.
    const double budgetDensity = 0.45, R = params.shellRadius;
    const double budget = budgetDensity * budgetDensity * R * R * R / 3.0;
    // Steps of 1/128 resolve the band-limited density (4 steps per shortest wavelength); the
    // crossing is interpolated within a step so the front moves smoothly between rays.
    const double step = 1.0 / 128.0, rMax = 0.5;
    parallelForEach(map.nodeCount(), [&](int k) {
        const glm::vec3 d = glm::normalize(map.direction(k));
        double used = 0.0, r = 0.0, frontR = rMax;
        for (; r < rMax; r += step) {
            const double rm = r + 0.5 * step;
            const double rho = density(glm::vec3(0.5f) + d * float(rm));
            const double cost = rho * rho * rm * rm * step;
            if (used + cost >= budget) {
                frontR = r + step * (budget - used) / cost;
                break;
            }
            used += cost;
        }
        map.node(k)[0] = float(frontR);
    });
    return map;
}

void require(bool ok, const char* what, double value)
{
    if (!ok) {
        std::ostringstream message;
        message << "generateNebula: " << what << ", got " << value;
        throw std::invalid_argument(message.str());
    }
}

void checkParams(const GeneratorParams& p)
{
    const int n = p.resolution;
    require(n >= 16 && n <= 512 && (n & (n - 1)) == 0,
            "resolution must be a power of two in [16, 512]", n);
    require(p.octaves >= 1 && p.octaves <= 12, "octaves must be in [1, 12]", p.octaves);
    // Every check is a conjunction of comparisons, so NaN fails it too.
    require(p.baseFrequency > 0.0 && p.baseFrequency < 1e4, "baseFrequency must be in (0, 1e4)",
            p.baseFrequency);
    require(p.turbulence >= 0.0 && p.turbulence <= 10.0, "turbulence must be in [0, 10]",
            p.turbulence);
    require(p.cavityRadius >= 0.0 && p.cavityRadius < 1.0, "cavityRadius must be in [0, 1)",
            p.cavityRadius);
    require(p.shellRadius >= 0.0 && p.shellRadius < 1.0, "shellRadius must be in [0, 1)",
            p.shellRadius);
    require(p.shellThickness >= 0.0 && p.shellThickness < 1.0, "shellThickness must be in [0, 1)",
            p.shellThickness);
    require(p.shellDensity >= 0.0 && p.shellDensity < 1e3, "shellDensity must be in [0, 1e3)",
            p.shellDensity);
    require(p.emissionStrength >= 0.0 && p.emissionStrength < 1e6,
            "emissionStrength must be in [0, 1e6)", p.emissionStrength);
}

// Emission per rho^2: the ionised skin (rho ~0.5-1) then emits ~1, the order of the density
// channel, so renderers need no rescaling.
constexpr double kEmissionScale = 2.5;

}  // namespace

NebulaVolume generateNebula(const GeneratorParams& params)
{
    checkParams(params);
    const int n = params.resolution;
    const ShapeMap shapes = buildShapeMap(params.seed);
    const FrontMap front = buildFrontMap(params, shapes);
    const DensityField density(params, shapes, n);

    VolumeLevel level;
    level.density = GridF(n, n, n);
    level.emission = GridF(n, n, n);
    level.oiii = GridF(n, n, n);
    // The front's soft edge: fixed in cube units where voxels resolve it, widened to about a
    // voxel on coarse grids, where a sharper step would alias (as a box filter would blur it).
    const double edge = std::max(0.006, 1.0 / n);
    parallelForEach(n, [&](int z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const glm::vec3 p((x + 0.5f) / n, (y + 0.5f) / n, (z + 0.5f) / n);
                const double rho = density(p);
                const glm::vec3 q = p - glm::vec3(0.5f);
                const double frontR = front(q)[0];
                const double r = glm::length(q);
                const double ionised = 1.0 - smoothstep(frontR - edge, frontR + edge, r);
                level.density.at(x, y, z) = float(rho);
                const float e =
                    float(params.emissionStrength * kEmissionScale * ionised * rho * rho);
                level.emission.at(x, y, z) = e;
                // The star sits at the cube centre: the inner, highly ionised zone glows in [OIII].
                level.oiii.at(x, y, z) = float(e * oiiiWeight(r, kDefaultOiiiRadius));
            }
        }
    });

    NebulaVolume volume;
    volume.levels.push_back(std::move(level));
    buildMipPyramid(volume, 16);
    return volume;
}

}  // namespace nebula
