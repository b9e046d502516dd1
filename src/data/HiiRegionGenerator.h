#pragma once
// The time-evolving nebula: an HII region growing in a turbulent molecular cloud around a young
// massive star at the cube centre. The physics and its equations (H1)-(H7) are in
// HiiRegionModel.h; the cloud in TurbulentCloud.h. Per time step t:
//
//  - Front. Along each ray from the star the ionised gas has the cloud's density profile diluted
//    by s(t) = n_i / n0 = (R_S / R(t))^(3/2) (H4), R(t) the Spitzer radius (H2) of a uniform
//    cloud of the mean density n0. The star's photons per steradian, Q / 4 pi, balance the
//    recombinations alpha_B (s n)^2 r^2 dr along the ray, so the front r_f is where
//        integral_0^r_f u^2 r^2 dr = R(t)^3 / 3,     u = n / n0.
//    In a uniform cloud this is exactly R(t); behind a dense clump (u^2 large) the budget runs
//    out early: the clump's star-facing skin is ionised (a bright rim) and the cone behind it
//    stays neutral (a pillar or a globule's tail). Where the budget outlasts the cube the front
//    breaks out (the photons escape, as in a champagne flow).
//  - Fingers. Ray by ray, a thin low-density channel lets a narrow spike of ionised gas reach
//    the cloud's edge; real fronts are smoother there (the ionised gas expands sideways at
//    ~c_s). A morphological opening of r_f over directions (cone of 8.5 degrees) removes
//    outward fingers narrower than that, never moving a front outward, so pillars and shadows
//    stay; the photons it takes away are handed back to the whole front by raising the budget
//    until the rays that do not break out use it all (to 0.5%).
//  - Ionised gas inside the front: density s u, emission (s u)^2 (recombination ~ n_e n_p;
//    so the total emission, ~ Q, stays constant while the region is ionisation-bounded).
//  - Swept-up shell just outside: the mass the dilution took out of the ray, (1 - s) integral_0
//    ^r_f u r^2 dr per steradian, is put back in a profile x e^-x, x = (r - r_f) / Delta, Delta
//    from pressure balance (H6) but at least one voxel (the physical shell is far thinner). So
//    mass is conserved ray by ray up to the voxelisation and what leaves the cube.
//  - Neutral gas outside the front keeps the cloud's density: the dust of the density channel.
//  - [OIII]: the emission times exp(-(r / r_O3)^2), r_O3 = oiiiFraction R(t): the inner, highly
//    ionised zone (IonizedEmission.h), growing with the region.
//
// Channels are in units of the cloud's mean: density n / n0, emission emissionStrength (n_e /
// n0)^2. Levels from the resolution down to 16^3. Same parameters, seed and time give
// bit-identical volumes on every machine (integer hashing and correctly rounded operations).

#include <cstdint>
#include <vector>

#include "data/Grid3.h"
#include "data/NebulaVolume.h"

namespace nebula {

struct HiiRegionParams {
    uint32_t seed = 1;
    int resolution = 128;  // finest level, a power of two in [16, 512]
    double sizePc = 12.0;  // cube edge, pc
    double ionizingPhotonRate =
        1e49;                     // Q, ionising (> 13.6 eV) photons per second: ~ an O6.5 V star
    double cloudDensity = 500.0;  // n0, mean hydrogen density of the cloud, cm^-3
    double mach = 4.0;            // sonic Mach number of the cloud's turbulence (H7)
    double spectralSlope = 11.0 / 3.0;  // beta of P(k) ~ k^-beta of ln(n / n0): Kolmogorov
    double soundSpeedKms = 10.0;        // c_s of the ionised gas (10^4 K), km/s
    double shellSoundSpeedKms = 1.0;    // c_n of the swept-up shell, thermal and turbulent, km/s
    double cloudRadius = 0.48;          // the cloud's outer edge, fraction of the cube edge
    double oiiiFraction = 0.6;          // [OIII] zone's 1/e radius as a fraction of R(t)
    double emissionStrength = 1.0;      // scale of the emission channels
};

// Driving parameter b of (H7): 0.4, a natural mix of solenoidal and compressive forcing
// (Federrath et al. 2010 find b ~ 0.4 for the natural mixture).
constexpr double kTurbulenceDrivingB = 0.4;

// Throws std::invalid_argument naming the parameter when one is out of range (or NaN).
void checkHiiRegionParams(const HiiRegionParams& params);

// The times of `steps` steps from startMyr over spanMyr: start + i span / (steps - 1), the
// last exactly start + span; one step is at startMyr. Throws std::invalid_argument on bad input.
std::vector<double> hiiTimeStepsMyr(int steps, double startMyr, double spanMyr);

// What one step came out as, for progress lines and tests.
struct HiiStepReport {
    double timeMyr = 0.0;
    double spitzerRadiusPc = 0.0;      // R(t) (H2)
    double ionizedDensityRatio = 1.0;  // s = n_i / n0 (H4)
    double medianFrontPc = 0.0;        // median of the front radius over the rays
    double breakoutFraction = 0.0;     // fraction of rays whose front reached the cube's face
    double shellThicknessPc = 0.0;     // Delta (H6) at R(t), before the one-voxel floor
    double massRatio = 1.0;            // total density of the step / of the cloud (finest level)
};

class HiiRegionGenerator {
public:
    // Builds the turbulent cloud of `params` (the costly part shared by every step).
    explicit HiiRegionGenerator(const HiiRegionParams& params);
    // Uses a given cloud, n / n0 at voxel centres, a cube of params.resolution (tests: uniform
    // clouds, placed clumps).
    HiiRegionGenerator(const HiiRegionParams& params, GridF cloud);

    const HiiRegionParams& params() const { return _params; }
    const GridF& cloud() const { return _cloud; }
    double stromgrenRadiusPc() const { return _stromgrenPc; }
    double spitzerRadiusPc(double tMyr) const;

    // The nebula at tMyr after the star switched on, levels finest..16.
    NebulaVolume generate(double tMyr, HiiStepReport* report = nullptr) const;

private:
    HiiRegionParams _params;
    GridF _cloud;
    double _stromgrenPc = 0.0;
    double _cloudSum = 0.0;
};

}  // namespace nebula
