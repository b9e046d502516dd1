#pragma once
// The reflection/emission optics of a nebula (thesis 2.5, eqs. 2.6-2.9; Magnor et al. 2005),
// as the GL ray caster (shaders/nebula_reflection.frag.glsl) and its CPU mirror
// (reflection_integrator.h) both compute it. Everything is per band b in render order
// (R, V, B; extinction.h), lengths in cube edges (texture space), as in illumination.h.
//
// Per voxel the data hold density rho, H-alpha emissivity e_Ha and [OIII] emissivity e_O3 and,
// per illuminating star s, the transmitted fraction of its light
//   T_s,b(x) = exp(-tau_opt,b(s -> x))          (illumination.h, swept per band)
// sampled trilinearly like the density. At a point x of a view ray (unit direction d, camera
// at the ray's origin):
//
//   sigma_sct,b = densityScale * rho * A_b/A_V                scattering coefficient (2.5.1)
//   sigma_opt,b = sigma_sct,b / albedo                       extinction coefficient
//   L_ill,s,b   = Phi_s,b / (4 pi max(r_s, r_min)^2) * T_s,b      eq. 2.6, r_s = |x - star s|
//                 (r in parsecs: the cube-edge distance times the nebula's size_pc; Phi in
//                 solar luminosities, so L_ill is in L_sun pc^-2; r_min is half a voxel of
//                 the transmittance grid, illumination.h minimumStarDistance, in parsecs)
//   cos theta_s = dot(normalize(x - star s), -d)               light direction vs toward eye
//                 (0 at the star itself, where the direction is undefined)
//   j_b         = sum_s L_ill,s,b * Q_b(tau_cell,V, theta_s) * sigma_sct,b   eq. 2.8, per length
//               + haStrength * e_Ha * haColor_b + o3Strength * e_O3 * o3Color_b
//   tau_cell,b  = sigma_sct,b * cell                           scattering depth of one cell
//
// The opacity control (thesis 3.4.3, "opacity correction"): viewOpacity k multiplies the dust's
// coefficients along the view ray only, sigma_sct,b and sigma_opt,b above become k times as
// large where they scatter toward and dim the eye, while T_s,b (the star light) and tau_cell
// (the cell's own table row) keep the true density. It changes how much dust the eye looks
// through without a new sweep of the star light, which is why the thesis calls it not quite
// physical: an instant, artistic control. k = 1 is the physical image.
//
// and the ray integral is the one of the emission-absorption caster (compositing.h: exact per
// segment, C += T j (1 - e^-x)/x len, T *= e^-x, x = sigma_opt len), times 2^bandExposure_b.
//
// The cell. P(tau, theta) (scattering_table.h) is what a sphere of scattering depth tau (along
// its diameter) sends toward theta per unit power of a thin beam through it, all orders of
// scattering inside it. Q (below) turns it into a phase function, and Q * sigma_sct is a
// coefficient per unit length: as cell -> 0 it tends to sigma_sct p_HG(theta), exact single
// scattering (eq. 2.7/2.8), so the image converges with resolution. `cell` is the voxel size of the
// level being rendered (1 / resolution), so coarser levels see deeper cells with more in-cell
// multiple scattering: the "density rescaled per level" of thesis 3.4.2.
//
// The in-cell attenuation. P(tau) already includes the extinction of the beam and of the
// scattered light inside the cell, and the caster applies the same dust's extinction again
// along the star's path (T_s) and the view ray: dividing P by tau would make the image darker
// by ~0.8 tau_opt,cell (measured). So Q divides by the first-order escape fraction S_1(tau)
// (ScatteringTable::escapedByOrder, order 1: light scattered once and leaving the cell)
// instead:
//   Q(tau, theta) = P(tau, theta) / S_1(tau)                                (sr^-1)
// As tau -> 0, S_1 -> tau and P -> tau p_HG, so Q -> p_HG: exact single scattering. For deep
// cells Q = p_eff(theta) * (all orders escaping / first order escaping): the phase function of
// the cell's light times its multiple-scattering gain, without the cell's own extinction,
// which the caster supplies. Coarser levels (deeper cells) so gain more: the multi-resolution
// approximation of multiple scattering adds exactly that gain (docs/optics.md).
//
// The band table. The three bands' tau_cell,b are fixed multiples of tau_cell,V, so one 2D
// texture holds all three. Q is computed at the Monte-Carlo table's own rows (no interpolation
// of P, which is ~linear in tau and would be biased by interpolating it in log tau), then
// interpolated linearly in the table's tau coordinate to tau_i * A_b/A_V:
//   Q_b(i, j) = Q_rows(tau_i * A_b/A_V, theta_j)
// clamped to the first row below tau_0 (Q is constant there: single scattering) and to the last
// row above tau_max (Q, a ratio, varies slowly there). Emission and scattered light share one
// unit: L_sun pc^-2 sr^-1 per cube edge of path for the source j, so emission strengths are
// radiances per cube edge at e = 1 in that unit.

#include <glm/vec3.hpp>
#include <vector>

#include "physics/scattering_table.h"

namespace nebula {

constexpr int kMaxIlluminatingStars = 4;

struct ReflectionEmissionOptics {
    double densityScale = 4.0;  // V-band scattering depth of one cube edge at density 1
    double albedo = 0.6;        // Magnor et al. 2005; the table must be made with the same a, g
    glm::dvec3 g{0.6};          // Henyey-Greenstein asymmetry per band (R, V, B)
    double R_V = 3.1;
    glm::dvec3 haColor{1.0, 0.12, 0.16};  // linear RGB of H-alpha (656 nm, with a little H-beta)
    double haStrength = 1.0;
    glm::dvec3 o3Color{0.10, 0.85, 0.75};  // linear RGB of [OIII] 496/501 nm
    double o3Strength = 0.0;
    glm::dvec3 bandExposure{0.0};  // stops per band (R, V, B)
    double viewOpacity = 1.0;      // the opacity control above ([render] opacity)
};

// An illuminating star in texture space, with its light per band.
struct IlluminatingStar {
    glm::dvec3 positionTex{0.5};    // unit-cube coordinates of the nebula
    glm::dvec3 luminosityRgb{0.0};  // Phi_b per band, L_sun (photometry.h starSpectrumRgb)
};

// Q_b, RGB interleaved, row-major: values[(i * thetaBins + j) * 3 + b]. Rows are the
// Monte-Carlo table's (tauTexCoord). Columns are uniform in u = sin(theta / 2) =
// sqrt((1 - cos theta) / 2), column j at u = (j + 0.5) / thetaBins, twice as many as the table
// has: near the forward peak of HG u ~ theta / 2, so the resolution is where the phase function
// changes fastest, and the shader needs a sqrt where theta itself would need an acos per sample
// (measured ~3 % of a frame on llvmpipe). Q between the table's own columns is linear in theta.
struct BandScatteringTable {
    int tauBins = 0, thetaBins = 0;
    std::vector<float> values;
    glm::dvec3 relativeExtinction{1.0};  // A_b / A_V it was made for
    double albedo = 0.0;                 // of the Monte-Carlo tables
    glm::dvec3 g{0.0};                   // of each band's table
    bool firstOrder = true;              // Q_1 = P_1 / S_1 (else P / S_1)
};

constexpr int kBandColumnsPerTableColumn = 2;

// The band table's column coordinate of a scattering angle, sqrt((1 - cos theta) / 2), and the
// angle at the centre of column j of `columns`.
double bandThetaTexCoord(double cosTheta);
double bandColumnTheta(int column, int columns);

// firstOrder (what the renderer draws): Q_1 = P_1 / S_1, the cell's light scattered exactly
// once, so single scattering is single scattering at any resolution and multiple scattering
// (diffuse_light.h) adds the other orders once; false: Q = P / S_1, the thesis's in-cell gain
// (kept for comparison). A table without P_1 (made by hand: P = tau p) uses P.
BandScatteringTable makeBandScatteringTable(const ScatteringTable& table,
                                            const glm::dvec3& relativeExtinction,
                                            bool firstOrder = true);
// The same with each band's Q from its own table (per-band g): the three tables must share
// their tau and theta axes (tauBins, thetaBins, tauMin, tauMax, spacing); throws otherwise.
BandScatteringTable makeBandScatteringTable(const ScatteringTable* tablePerBand[3],
                                            const glm::dvec3& relativeExtinction,
                                            bool firstOrder = true);

// GL_LINEAR / CLAMP_TO_EDGE lookup of Q at (tau_cell,V, cos theta), as the shader samples it
// (texture coordinates from the Monte-Carlo table's tauTexCoord and bandThetaTexCoord).
glm::dvec3 lookupBandScattering(const BandScatteringTable& bandTable, const ScatteringTable& table,
                                double tauCellV, double cosTheta);

// Eq. 2.6 with the r clamp: Phi_b / (4 pi max(r, rMin)^2) * T_b.
glm::dvec3 illuminationFromTransmittance(const glm::dvec3& luminosityRgb, double rPc, double rMinPc,
                                         const glm::dvec3& transmittance);

}  // namespace nebula
