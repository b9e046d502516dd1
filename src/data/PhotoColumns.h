#pragma once
// The per-pixel pieces of photo reconstruction (PhotoReconstruction.h), each a small pure
// function so the tests can check it alone: resampling the photograph to the cube's columns,
// the colour model's non-negative least squares, the spherical Abel inversion of planetary
// nebulae, and the smoothing that estimates the large-scale glow behind dark lanes.

#include <array>
#include <glm/vec3.hpp>
#include <vector>

namespace nebula {

// Area resampling of a w x h image (row 0 the top) to n x n: each output pixel is the mean of
// the input over its footprint (the input taken as constant over each of its pixels), so the
// total flux is kept exactly whatever the two sizes.
std::vector<glm::dvec3> resampleArea(const std::vector<glm::dvec3>& image, int w, int h, int n);

// min |sum_k x_k c_k - t|^2 over x >= 0, with only the enabled columns (the others get 0): the
// exact solution by enumerating the active sets (at most 7 for three columns; Lawson & Hanson
// 1974, ch. 23: the optimum is the unconstrained least squares on the columns it leaves
// positive, so the best feasible one of those is it). Columns that are (near) dependent are
// skipped as a set, the smaller sets cover them.
glm::dvec3 nonNegativeLeastSquares3(const std::array<glm::dvec3, 3>& columns,
                                    const std::array<bool, 3>& enabled, const glm::dvec3& target);

// Spherical Abel inversion (the spherical case of Magnor, Kindlmann, Hansen & Duric 2005):
// `column` is an n x n image (row 0 the top, pixel (i, j) at x = (i + 1/2)/n,
// y = 1 - (j + 1/2)/n) of line integrals through the cube along z of an emissivity that depends
// only on r, the distance from the cube's centre. The emissivity is sought as piecewise linear
// in r, nodes at r_k = k/n (k = 0 .. n/2; 0 beyond r = 1/2), and fitted to every pixel by
// non-negative least squares, each pixel's column computed as the voxel-centre sum a grid of n^3
// (and the renderer, to its midpoint rule) gives it: the discrete Abel transform, inverted in the
// least-squares sense instead of by onion peeling, whose ring-by-ring subtraction carries every
// error inward and goes negative inside thin shells. Returns the n/2 + 1 node values.
// `weight` (n^3 voxels, x fastest; empty: 1) multiplies the emissivity along the columns: the
// dust seen by its scattered light, whose image is the column of rho times the light each voxel
// scatters toward the viewer (1/r^2 from the star and the phase function), is inverted for rho.
std::vector<double> abelInvertSpherical(const std::vector<double>& column, int n,
                                        const std::vector<float>& weight = {});
// The emissivity at r of such nodes (linear between them, 0 from r = 1/2 on).
double abelProfileAt(const std::vector<double>& nodes, double r);

// Axisymmetric Abel inversion, the case of Magnor, Kindlmann, Hansen & Duric 2005 with the
// symmetry axis in the plane of the sky (inclination 90 deg): the emissivity depends on h, the
// position along the axis (through the cube's centre, at axisRad from the image's x toward its
// y, up), and rho, the distance from it. A line of sight crosses one h, so each of n slices of h
// (1/n wide) is an Abel transform in rho of its own, inverted as the spherical one is (the
// same nodes rho_k = k/n, the same non-negative least squares on the voxel-centre columns) from
// the pixels whose centre falls in it. Pixels beyond |h| = 1/2 and slices no pixel sees stay 0.
struct AxisymmetricNodes {
    double axisRad = 0.0;
    std::vector<std::vector<double>> slices;  // n, each n/2 + 1 node values
    // The emissivity at a point, cube coordinates centred (-1/2 .. 1/2, z toward the viewer).
    double at(const glm::dvec3& centred) const;
};
AxisymmetricNodes abelInvertAxisymmetric(const std::vector<double>& column, int n, double axisRad,
                                         const std::vector<float>& weight = {});
// The direction of an n x n image's major axis (the luminance's second moments), radians from
// x toward y (up): a bipolar or prolate nebula's symmetry axis as the sky shows it.
double principalAxisRad(const std::vector<double>& image, int n);

// Separable Gaussian blur of an n x n image, sigma in pixels, borders mirrored.
std::vector<double> gaussianBlur2(const std::vector<double>& image, int n, double sigma);
// Grey dilation and erosion (max, min over a square of half-width radius pixels) and their
// closing, erode(dilate(image)): it fills valleys and holes narrower than 2 radius + 1 pixels
// with the level around them and leaves monotone slopes (a nebula's edge) as they are.
std::vector<double> maxFilter2(const std::vector<double>& image, int n, int radius);
std::vector<double> minFilter2(const std::vector<double>& image, int n, int radius);
std::vector<double> greyClosing2(const std::vector<double>& image, int n, int radius);

}  // namespace nebula
