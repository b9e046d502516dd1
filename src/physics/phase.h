#pragma once
// Scattering phase functions of interstellar dust (thesis eq. 2.7; Henyey & Greenstein 1941).
//
// Normalisation: every phase function here is a density over the unit sphere,
//   integral over 4 pi sr of p(cos theta) dOmega = 1,
// so p = 1 / (4 pi) is isotropic. The thesis writes eq. 2.7 normalised over cos theta instead
// ((1 - g^2) / (2 (1 + g^2 - 2 g cos)^1.5), integral over [-1, 1] d cos = 1); the two differ by
// the factor 2 pi of the azimuth integral. theta is the deflection angle: cos theta = 1 means
// the photon keeps its direction (forward scattering). g is the mean cosine of the deflection,
// g > 0 scatters forward; interstellar dust has g ~ 0.6 (Magnor et al. 2005).

#include <glm/vec3.hpp>

namespace nebula {

// |g| is clamped to this before use. At |g| = 1 HG is a delta function (infinite at the peak);
// with |g| <= 1 - 1e-6 the denominator 1 + g^2 - 2 g cos theta stays >= (1 - |g|)^2 = 1e-12,
// so p <= ~1.6e11 sr^-1: large but finite in double and float, never inf or NaN.
constexpr double kMaxAbsG = 1.0 - 1e-6;

// Henyey-Greenstein phase function p_HG(cos theta; g) in sr^-1 (Henyey & Greenstein 1941;
// thesis eq. 2.7 times 1/(2 pi)):
//   p_HG = (1 / 4 pi) (1 - g^2) / (1 + g^2 - 2 g cos theta)^(3/2).
// cosTheta is clamped to [-1, 1] (dot products of unit vectors overshoot by an ulp), g to
// [-kMaxAbsG, kMaxAbsG]. The denominator is evaluated as a sum of two non-negative terms,
// (1 -+ g)^2 +- 2 g (1 -+ cos theta), so it does not cancel near its minimum as |g| -> 1.
double henyeyGreenstein(double cosTheta, double g);

// Probability that the deflection has cos theta' <= cosTheta: the CDF of the HG density over
// cos theta (integral of 2 pi p_HG from -1 to cosTheta). Exact closed form, written without a
// division by g (the textbook form (1 - g^2)/(2g) (1/d - 1/(1 + g)) is 0/0 at g = 0):
//   F = (1 - g)(1 + cos) / (d (1 + g + d)),  d = sqrt(1 + g^2 - 2 g cos).
// Used to compare a histogram or a table bin with the bin-averaged phase function.
double henyeyGreensteinCdf(double cosTheta, double g);

// Draws cos theta from HG by inverting the CDF above, u uniform in [0, 1):
//   d = (1 - g^2) / (1 - g + 2 g u),  1 + cos theta = u d (1 + g + d) / (1 - g).
// The usual form (1 + g^2 - d^2) / (2g) cancels catastrophically as g -> 0; this one has no
// division by g, so g = 0 needs no special case: it gives exactly cos theta = 2u - 1 (isotropic).
// Result clamped to [-1, 1].
double sampleHenyeyGreenstein(double u, double g);

// The unit vector at angle acos(mu) from the unit vector d, at azimuth phi about it: a sampled
// deflection applied to a direction. The orthonormal basis about d is the branch-free one of
// Duff et al. 2017, "Building an Orthonormal Basis, Revisited" (no branch on |d.z| ~ 1).
glm::dvec3 deflect(const glm::dvec3& d, double mu, double phi);

// Rayleigh phase function (3 / 16 pi) (1 + cos^2 theta), sr^-1: the small-particle limit, for
// comparison with HG (Rayleigh scattering of gas, not dust).
double rayleigh(double cosTheta);

}  // namespace nebula
