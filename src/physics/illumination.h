#pragma once
// Illumination of every voxel of a nebula by point stars, in every wavelength band separately
// (thesis eq. 2.6 and 2.5.4; the thesis computed one band and called that its major mistake):
//
//   L_ill,b(x) = sum over stars  Phi_star,b / (4 pi r^2) * exp(-tau_opt,b(star -> x)),
//   tau_opt,b  = (A_b / A_V) * (sigmaSctScale / a) * integral of rho ds   (extinction.h)
//
// Geometry: the volume is the unit cube [0,1]^3 (texture space); voxel (i, j, k) has its centre
// at ((i + 0.5)/nx, (j + 0.5)/ny, (k + 0.5)/nz); lengths (r, ds) are in cube edges. Density
// between centres is trilinear with clamp-to-edge inside the cube (GL_LINEAR on a
// CLAMP_TO_EDGE 3D texture, what the ray caster samples) and zero outside the cube. Stars may be
// inside or outside the cube; light from an outside star is unattenuated until it enters.
//
// r is clamped below at half a voxel (of the finest axis), the same in every method: a star at
// a voxel centre is treated as spread over a sphere of half a voxel for the inverse-square law.
//
// Two methods compute the optical depth from a star to every voxel centre:
//   - opticalDepthSweep: O(N^3) per star, a "short characteristics" scheme (Kunasz & Auer
//     1988) made accurate enough for 1 %:
//       * Voxels are visited in order of their Chebyshev distance v from the star (voxel
//         units); all voxels at one distance are independent and shared among threads, so the
//         result is bitwise independent of the thread count.
//       * A voxel steps toward the star along its dominant axis to the nearest "anchor" plane
//         of voxel centres (index a multiple of anchorSpacing B; 1 .. B layers away) and takes
//         the value there at the point p where its ray crosses it, interpolated from the
//         centres around p: biquadratic on the 3 x 3 around p, limited to the range of the
//         2 x 2 cell around p so a knot's shadow does not overshoot (bilinear for a step of one
//         layer, where the 3 x 3 would reach voxels as far from the star as x). Those centres
//         are all nearer the star (Chebyshev), so already done. Only voxels on anchor planes
//         are ever interpolated from, so a light path sees ~N / B interpolations (each smears
//         shadows a little: the scheme's one real error) while the mean step is (B + 1) / 2.
//       * The segment p -> x is integrated by the midpoint rule with at least samplesPerVoxel
//         samples per voxel length (default 2, thesis 3.3.1: "double frequency").
//       * What is interpolated is rhoBar = tau / r, the mean extinction along the path, not
//         tau: in a homogeneous medium rhoBar is constant (interpolation exact), while
//         tau = sigma r is convex across the rays and interpolating it overestimates at every
//         layer (by 0.07 RMS in tau, 7 % of the illumination, in the 32^3 homogeneous test
//         with bilinear tau and one layer per step).
//       * The ghost layer sits on the faces of the cube, and a crossing point p outside the
//         cube has tau(p) = 0 exactly (the cube is convex: the rest of the way to the star is
//         outside it), so light from an outside star enters without interpolation error.
//       * Voxels nearer the star than their step integrate straight to it, exactly.
//   - opticalDepthBruteForce: O(N^4). For every voxel the line integral to the star is exact:
//     the segment is cut where it crosses a plane of voxel centres (or a face of the cube);
//     between cuts the trilinear density is a cubic in the ray parameter, integrated exactly by
//     2-point Gauss-Legendre. The reference the sweep is tested against.
// Measured (tests/unit/physics/illumination_test.cpp): RMS relative error of the illumination, all
// bands, vs brute force on clumpy noise with tau_V up to ~5: 0.3 % (star inside) to 0.8 % (star
// outside) at 40^3, 0.2 % at 64^3; exact (1e-7) in a homogeneous medium.

#include <cstddef>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace nebula {

// A density volume as the physics layer sees it: nx * ny * nz floats, x fastest, covering the
// unit cube. Non-owning: values must outlive the view.
struct DensityGridView {
    int nx = 0, ny = 0, nz = 0;
    const float* values = nullptr;
    float at(int x, int y, int z) const { return values[(size_t(z) * ny + y) * nx + x]; }
    size_t size() const { return size_t(nx) * ny * nz; }
};

// Trilinear, clamp-to-edge density at uvw in the unit cube; 0 outside it.
double sampleDensity(const DensityGridView& density, const glm::dvec3& uvw);

// Exact integral of rho ds along the segment a -> b (unit-cube coordinates; ds in cube edges).
// Additive: integral(a, c) = integral(a, b) + integral(b, c) for b on the segment.
double densityLineIntegral(const DensityGridView& density, const glm::dvec3& a,
                           const glm::dvec3& b);

// Thesis eq. 2.6 for one band: Phi / (4 pi r^2) * exp(-tau_opt).
double L_ill(double Phi_star, double r, double tau_opt);

// The lower clamp on r (cube edges): half the smallest voxel size.
double minimumStarDistance(const DensityGridView& density);

struct PointStar {
    glm::dvec3 position{0.5};        // unit-cube coordinates; may lie outside the cube
    std::vector<double> luminosity;  // Phi_star per band (photometry.h: starSpectrum)
};

struct IlluminationMedium {
    double sigmaSctScale = 1.0;  // V-band scattering depth of one cube edge at density 1
    double albedo = 0.6;         // a; tau_opt = tau_sct / a
    std::vector<double> relativeExtinction{1.0, 1.0, 1.0};  // A_b / A_V per band
};

struct IlluminationOptions {
    int threads = 0;               // <= 0: std::thread::hardware_concurrency()
    double samplesPerVoxel = 2.0;  // sweep: samples per voxel of path (>= 1; >= 2 a segment)
    int anchorSpacing = 5;         // sweep: B, layers between the planes it interpolates on
};

// Per-voxel, per-band illumination: values[voxelIndex * bands + b], voxelIndex x fastest.
struct IlluminationField {
    int nx = 0, ny = 0, nz = 0, bands = 0;
    std::vector<float> values;
    float at(int x, int y, int z, int b) const
    {
        return values[((size_t(z) * ny + y) * nx + x) * bands + b];
    }
};

// V-band tau_opt = sigmaOptScale * integral of rho ds from the star to each voxel centre
// (sigmaOptScale = sigmaSctScale / a). nx * ny * nz values, x fastest.
std::vector<float> opticalDepthSweep(const DensityGridView& density, const glm::dvec3& star,
                                     double sigmaOptScale, const IlluminationOptions& options = {});
std::vector<float> opticalDepthBruteForce(const DensityGridView& density, const glm::dvec3& star,
                                          double sigmaOptScale, int threads = 0);

// The name of what opticalDepthSweep computes with `options` (all but the thread count, which
// does not change a bit of the result). Stored optical columns carry it (nebula files,
// docs/nebula-file.md), and one made another way is swept again instead of being used.
std::string opticalDepthSweepMethod(const IlluminationOptions& options = {});

// Eq. 2.6 summed over the stars, every band with its own extinction; tau from the sweep.
// Band count = medium.relativeExtinction.size(); a star's missing luminosities count as 0.
IlluminationField illuminate(const DensityGridView& density, const std::vector<PointStar>& stars,
                             const IlluminationMedium& medium,
                             const IlluminationOptions& options = {});
// The same with the brute-force optical depth: the reference for tests and tools.
IlluminationField illuminateBruteForce(const DensityGridView& density,
                                       const std::vector<PointStar>& stars,
                                       const IlluminationMedium& medium, int threads = 0);

}  // namespace nebula
