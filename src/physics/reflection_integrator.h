#pragma once
// Double-precision CPU mirror of the reflection/emission ray caster: the model of
// reflection_optics.h (thesis eqs. 2.6-2.9 with per-band extinction), evaluated along the same
// rays, segments and jitter as the emission-absorption reference (reference_integrator.h), so a
// GL image can be compared with it pixel by pixel and the model with the path tracer.
//
// Per sample x of a view ray (unit direction d, texture space):
//   rho, e_Ha, e_O3                     from the volume's sample function (trilinear)
//   T_s,b                               exp(-tau_s A_b/A_V), tau_s trilinear (GL_LINEAR) from the
//   grid
//                                       with clamp-to-edge (voxel centres at (i + 0.5) / n)
//   L_ill,s,b = Phi_s,b / (4 pi max(r, r_min)^2) T_s,b       eq. 2.6, r and r_min in parsecs
//   Q_b       = bandTable(tau_cell,V, cos theta_s),  tau_cell,V = densityScale rho cell
//   j_b       = sum_s L_ill,s,b Q_b sigma_sct,b + emission    eq. 2.8 per unit length
//   sigma_opt,b = sigma_sct,b / a                              extinction, eq. 2.9
// composited per segment exactly (compositing.h), then times 2^bandExposure_b.

#include <functional>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "physics/illumination.h"
#include "physics/reference_integrator.h"
#include "physics/reflection_optics.h"
#include "physics/scattering_table.h"
#include "physics/star_transmittance.h"

namespace nebula {

// What the caster reads from the volume's textures at one point.
struct ReflectionSample {
    double density = 0.0;  // rho >= 0
    double eHa = 0.0;      // H-alpha emissivity >= 0
    double eO3 = 0.0;      // [OIII] emissivity >= 0
};

// Samples the volume at texture coordinates uvw in [0,1]^3.
using ReflectionSampleFunction = std::function<ReflectionSample(const glm::dvec3& uvw)>;

// The GL_LINEAR / CLAMP_TO_EDGE sampler of the caster over density and emission grids (any of
// them may be empty: it then reads 0). Non-owning: the grids must outlive the function.
ReflectionSampleFunction trilinearReflectionSampler(const DensityGridView& density,
                                                    const DensityGridView& eHa = {},
                                                    const DensityGridView& eO3 = {});

// Per-band transmittance of a star at uvw: its tau trilinear (clamp to edge), then
// exp(-tau A_b / A_V), as the caster samples its texture.
glm::dvec3 sampleStarTransmittance(const StarTransmittanceField& field, const glm::dvec3& uvw);

struct ReflectionVolume {
    ReflectionSampleFunction sample;
    glm::dmat4 worldFromTexture{1.0};  // unit cube -> world (pc); optics stay per cube edge
    double sizePc = 1.0;               // parsecs per cube edge, for the 1/r^2 of eq. 2.6
    double cell = 1.0 / 128.0;         // voxel size of the rendered level, cube edges
    ReflectionEmissionOptics optics;
    // At most kMaxIlluminatingStars; transmittance[i] belongs to stars[i]. r_min is half a
    // voxel of that star's transmittance grid (illumination.h minimumStarDistance).
    std::vector<IlluminatingStar> stars;
    std::vector<StarTransmittanceField> transmittance;
};

// The tables every volume is shaded with: the band table made with the volumes'
// relativeExtinctionRgb(R_V) from Monte-Carlo tables of their albedo and per-band g, and one of
// those tables (they share their axes), whose tau/theta texture coordinates the lookup uses.
struct ReflectionTables {
    const ScatteringTable* table = nullptr;
    const BandScatteringTable* band = nullptr;
};

// Radiance (times 2^bandExposure) and transmittance along one world-space ray through one
// volume; `jitter` in [0, 1) places the sample within each segment (0.5: midpoint rule).
// Throws std::invalid_argument when the volume and tables disagree (see above).
RayResult integrateReflectionRay(const ReflectionVolume& volume, const ReflectionTables& tables,
                                 const glm::dvec3& origin, const glm::dvec3& unitDir, double jitter,
                                 const IntegratorOptions& options);

// Renders volumes over black, back to front by the depth of their centres (as
// renderReference), threaded over rows. Alpha = 1 - mean transmittance.
HdrImage renderReflectionReference(const std::vector<ReflectionVolume>& volumes,
                                   const ReflectionTables& tables, const PinholeCamera& camera,
                                   const IntegratorOptions& options);

}  // namespace nebula
