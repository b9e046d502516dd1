#pragma once
// Multiple scattering as a transport solve: the radiance of starlight scattered one or more
// times, computed on a coarse grid by discrete ordinates, so the ray caster adds the light
// scattered two or more times toward the eye from a 3D texture (docs/optics.md, "Multiple
// scattering"). It replaces the multi-resolution approximation of the thesis (3.4.2, 2.5.5),
// which multiplies only the *direct* light by a cell's gain and so cannot carry light to where
// the star's direct light does not reach: against the path tracer it recovered less than half
// of a dense nebula's scattered light.
//
// The equation (per band b, lengths in cube edges, directions omega of propagation):
//
//   omega . grad I(x, omega) = -sigma_t I + sigma_s [ p_HG(omega . omega_*(x)) E_*(x)
//                                                    + integral p_HG(omega . omega') I(x, omega')
//                                                    domega' ]
//
// I is the scattered radiance (orders >= 1; the direct beam E_* = Phi / (4 pi r^2) exp(-tau)
// is the star sweep's, eq. 2.6), sigma_s = densityScale rho A_b/A_V, sigma_t = sigma_s / a.
// Solved order by order (the Neumann series, "source iteration"): order 1 from the direct
// source with the exact phase function per direction, order n + 1 from the in-scattering of
// order n. Each order is one sweep per direction of a Fibonacci set of `directions` equally
// weighted directions, by short characteristics: every voxel centre is reached from the plane
// of voxel centres one layer upwind along the direction's dominant axis, where radiance, source
// and sigma_t are bilinear; along that step the source is linear and the extinction the mean of
// its ends (exact integral of a linear source through a homogeneous segment). Vacuum outside
// the cube: nothing enters.
//
// Between orders and in the caster the angular shape of a voxel's scattered radiance is kept
// by its first angular moments in the V band: the fluence phi = integral I domega (per band),
// the mean flow f = F / phi, F = integral I omega domega (|f| <= 1), and the second Legendre
// moment along it, k2 = < P_2(omega . f^) > (from K = integral I omega omega^T domega). The
// radiance is taken as the Henyey-Greenstein lobe of mean cosine |f| about f, with its second
// moment corrected to k2 (an HG lobe of g has k2 = g^2):
//
//   I(omega) = phi [ p_HG(omega . f^; |f|) + 5 / (4 pi) (k2 - |f|^2) P_2(omega . f^) ].
//
// The in-scattered source follows exactly, because the Legendre coefficients of HG phase
// functions multiply (an HG lobe convolved with HG(g) is HG(g |f|), and P_2 is scaled by g^2):
//
//   J_b(x, omega) = sigma_s,b phi_b [ p_HG(mu; g_b |f|) + 5 / (4 pi) g_b^2 (k2 - |f|^2) P_2(mu) ],
//   mu = omega . f^, clamped at 0                                      (diffuseInScattering)
//
// It keeps the moments l <= 2 exactly, those above from the lobe, and is continuous in them
// (a truncated series 1 + 3 g |f| mu + ... alone goes negative for g = 0.6 and a directed
// field). The correction matters: near the surface of a dense nebula the light streams out
// through a whole hemisphere, broader than a lobe of its mean cosine, and a lobe alone left the
// light scattered toward the eye at the rim of a sphere 18 % short of the path tracer. The
// caster's sample x adds J_b(x, toward the eye) with sigma_s from its own (finer) density, the
// moments trilinear from this grid: the scattered radiance field is smooth where the dust is not.
//
// Per-band fluence, one angular shape (the V band's) for all bands, between orders too.
// Emission (H-alpha, [OIII]) is not scattered: as in single scattering, only star light is.
//
// Determinism: directions are swept in fixed chunks, each into its own moment buffer, and the
// buffers summed in chunk order: the field is bitwise identical for any thread count.

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "physics/illumination.h"
#include "physics/reflection_optics.h"
#include "physics/star_transmittance.h"

namespace nebula {

// The medium on the solve's grid of n^3 voxels (unit cube, voxel centres at (i + 0.5) / n).
struct DiffuseLightMedium {
    int n = 0;
    std::vector<glm::vec3> sigmaS;  // per voxel, per band, per cube edge
    double albedo = 0.6;            // sigma_t = sigma_s / albedo
    glm::dvec3 g{0.6};              // HG asymmetry per band
    // The direct light's first scattering, per star: sigma_s E_* averaged over each voxel
    // (L_sun pc^-2 per cube edge), and the star's position in the unit cube.
    struct Star {
        glm::dvec3 positionTex{0.5};
        std::vector<glm::vec3> firstScattering;
    };
    std::vector<Star> stars;
};

struct DiffuseLightOptions {
    int directions = 64;             // discrete ordinates of orders >= 2
    int firstOrderDirections = 256;  // of order 1, whose point-like source shows ray effects first
    int maxOrders = 200;
    double tolerance = 1e-4;  // stop when an order adds less than this of the total
    int threads = 0;          // <= 0: the process's thread count (parallel.h)
};

// The solve's moments: linear in the stars' light, so the fields of several stars add.
struct DiffuseLightField {
    int n = 0;
    std::vector<glm::vec3> fluence;            // phi_b, L_sun pc^-2, orders >= 1
    std::vector<glm::vec3> flux;               // F, V band
    std::vector<glm::vec3> momentDiagonal;     // K_xx, K_yy, K_zz, V band
    std::vector<glm::vec3> momentOffDiagonal;  // K_xy, K_xz, K_yz
    int orders = 0;                            // orders summed
    std::vector<double> fluenceByOrder;        // sum over voxels of phi_V, per order (1 ...)
};

// The angular model of one voxel: what the caster's textures hold.
struct DiffuseLobe {
    glm::vec3 fluence{0.0f};  // phi_b
    glm::vec3 flow{0.0f};     // f = F / phi, V band
    float k2 = 0.0f;          // < P_2(omega . f^) >, V band
};
DiffuseLobe diffuseLobe(const glm::vec3& fluence, const glm::vec3& flux, const glm::vec3& diagonal,
                        const glm::vec3& offDiagonal);
std::vector<DiffuseLobe> diffuseLobes(const DiffuseLightField& field);

// The lobes at uvw as the caster's GL_LINEAR / CLAMP_TO_EDGE textures give them: fluence and
// k2 (one texture), flow (another), each trilinear between voxel centres (i + 0.5) / n.
DiffuseLobe sampleDiffuseLobes(const std::vector<DiffuseLobe>& lobes, int n, const glm::dvec3& uvw);

// J_b / (sigma_s,b phi_b): the model's phase function toward the cosine mu from the flow, sr^-1.
double diffusePhase(double mu, double meanCosine, double k2, double g);

// J_b of a lobe toward `direction` (unit), per band, per unit length.
glm::dvec3 diffuseInScattering(const glm::dvec3& sigmaS, const DiffuseLobe& lobe,
                               const glm::dvec3& g, const glm::dvec3& direction);

// The medium of a nebula on a grid of `resolution`^3 voxels from a finer density grid (its
// dimensions a multiple of resolution): sigma_s box-averaged, and each star's first scattering
// sigma_s E_* (eq. 2.6 with the r clamp of half a fine voxel, T from `transmittance`, the sweep of
// that grid) averaged over the fine voxels of each coarse one, so the source keeps the detail
// of the star light the coarse grid cannot hold.
DiffuseLightMedium makeDiffuseLightMedium(const DensityGridView& density,
                                          const std::vector<StarTransmittanceField>& transmittance,
                                          const std::vector<IlluminatingStar>& stars,
                                          const ReflectionEmissionOptics& optics, double sizePc,
                                          int resolution);

DiffuseLightField solveDiffuseLight(const DiffuseLightMedium& medium,
                                    const DiffuseLightOptions& options = {});

// Equal-weight directions on the sphere (spherical Fibonacci lattice), unit vectors.
std::vector<glm::dvec3> fibonacciDirections(int count);

}  // namespace nebula
