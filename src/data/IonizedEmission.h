#pragma once
// The emission channels derived from density when a data set has none, shared by `nebula prep`
// (VolumePrep) and the generator so both make the same [OIII] zone. Distances are in units of
// the cube edge; r is the distance of a voxel centre from the ionising star.
//
//   e    = rho^2 * m(r)        recombination emission ~ n_e n_p ~ rho^2 (thesis 3.3.1,
//                              "ionization from density squared")
//   m(r) = 1 - smoothstep(0.9 R, R, r)   for an ionised radius R > 0 (1 everywhere when R = 0):
//                              a Stromgren sphere with a soft edge, so no hard shell shows
//   e_O3 = e * w(r),  w(r) = exp(-(r / r_O3)^2)
//                              O++ needs 35 eV photons, which only the inner, highly ionised
//                              zone near a hot star sees: [OIII] 500.7 nm is bright there and
//                              fades outward, leaving H-alpha (e) to the outer skin, as in
//                              the blue-green cores and red rims of real HII regions.

#include "data/Noise.h"

namespace nebula {

// The [OIII] zone's 1/e radius (fraction of the cube edge) the generator uses, and prep's default.
constexpr double kDefaultOiiiRadius = 0.18;

inline double ionizedFraction(double r, double ionizedRadius)
{
    if (ionizedRadius <= 0.0) return 1.0;
    return 1.0 - smoothstep(0.9 * ionizedRadius, ionizedRadius, r);
}

inline double oiiiWeight(double r, double oiiiRadius)
{
    if (oiiiRadius <= 0.0) return 0.0;
    const double x = r / oiiiRadius;
    // Deterministic exp: generated nebulae are bit-identical on every machine.
    return expDeterministic(-x * x);
}

}  // namespace nebula
