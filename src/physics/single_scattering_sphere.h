#pragma once
// Semi-analytic single scattering of a homogeneous dust sphere lit by one point star at its
// centre: the answer the reflection integrator (thin limit) and the path tracer (maxOrder = 1)
// are measured against. With the star at the centre, the light reaching any point of the sphere
// has crossed exactly r of dust, so eq. 2.6 is closed-form and only the view-ray integral of
// eq. 2.9 is left to quadrature:
//
//   I_b = 2^bandExposure_b * integral over the chord inside the sphere of
//         sigma_sct,b p_HG(cos theta) Phi_b / (4 pi max(r, r_min)^2) exp(-sigma_opt,b r)
//                                     * exp(-sigma_opt,b (s - s_0)) ds
//
// s along the ray, s_0 where the ray enters the sphere (or its origin, if inside), r = |x(s) -
// centre| in parsecs where it meets Phi and in cube edges in the exponents (sigma per cube edge,
// as reflection_optics.h), cos theta = dot(normalize(x - centre), -d). The peak of 1/r^2 at the
// point of closest approach (width b, the impact parameter) is removed by the substitution
// s - s_c = b tan(phi), which turns ds / r^2 into dphi / b; the smooth rest is integrated by
// adaptive Gauss-Legendre on pieces split at s_c and where r crosses r_min, to ~1e-12 relative.

#include <glm/vec3.hpp>

#include "physics/reflection_optics.h"

namespace nebula {

struct HomogeneousSphereScene {
    double radius = 0.4;              // cube edges, centre (0.5, 0.5, 0.5)
    double density = 1.0;             // rho_0 inside, 0 outside
    double sizePc = 1.0;              // parsecs per cube edge
    glm::dvec3 luminosityRgb{1.0};    // Phi_b of the star at the centre, L_sun
    double rMinPc = 0.0;              // the r clamp of eq. 2.6 (0: none)
    ReflectionEmissionOptics optics;  // densityScale, albedo, g, R_V, bandExposure
};

// Single-scattered radiance along the ray origin + s unitDir (texture space, s >= 0), per band
// (R, V, B), in L_sun pc^-2 sr^-1 times 2^bandExposure. Infinite for a ray through the star
// with rMinPc = 0 (the integral of 1/r^2 diverges there).
glm::dvec3 singleScatteringSphereRadiance(const HomogeneousSphereScene& scene,
                                          const glm::dvec3& origin, const glm::dvec3& unitDir);

}  // namespace nebula
