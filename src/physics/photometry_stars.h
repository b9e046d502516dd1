#pragma once
// Star photometry: magnitudes, fluxes, distance and colour (B-V -> temperature -> blackbody).
//
// Magnitudes are Johnson V unless noted. Flux ratios are relative to a V = 0 star, so a renderer
// multiplies fluxRatioFromMagnitude(m) by its exposure; colours are normalised to unit luminance
// (Y = 1), which V approximates, so brightness comes only from the magnitude and hue only from
// the colour (DESIGN.md, Physics conventions: "flux ~ 10^(-0.4 m); colour from B-V through a
// blackbody").

#include <glm/vec3.hpp>

namespace nebula {

// Pogson's ratio: a star of magnitude m delivers 10^(-0.4 m) times the flux of a m = 0 star.
double fluxRatioFromMagnitude(double magnitude);
double magnitudeFromFluxRatio(double fluxRatio);  // -2.5 log10(ratio); +inf for ratio <= 0

// Distance modulus m - M = 5 log10(d / 10 pc); NaN for d <= 0.
double distanceModulus(double distancePc);

// Absolute magnitude M = m + 5 + 5 log10(parallax in arcsec); NaN without a positive parallax.
double absoluteMagnitudeFromParallax(double apparentMagnitude, double parallaxMas);

// Apparent magnitude of a star of absolute magnitude M seen from distancePc (the camera's own
// distance to the star, not the Sun's: fly 400 pc and the sky changes).
double apparentMagnitudeAt(double absoluteMagnitude, double distancePc);

// Effective temperature from B-V: Ballesteros 2012, EPL 97, 34008, eq. 14,
//   T = 4600 K (1 / (0.92 (B-V) + 1.7) + 1 / (0.92 (B-V) + 0.62)),
// derived by treating stars as blackbodies through Johnson B and V filters. B-V is clamped to
// [kBvMin, kBvMax]: the formula has a pole at B-V = -0.67 and no star is bluer than about -0.4;
// beyond +2 (carbon stars, heavy reddening) it has no calibration. NaN in, NaN out.
constexpr double kBvMin = -0.4;
constexpr double kBvMax = 2.0;
double temperatureFromBv(double bMinusV);

// CIE 1931 XYZ of a blackbody at temperatureK, scaled to Y = 1: Planck's law integrated against
// the CIE 1931 2-degree colour-matching functions in the multi-lobe fit of Wyman, Sloan &
// Shirley 2013 (JCGT 2(2), eqs. 2-4), 360-830 nm in 1 nm steps. Temperatures are clamped to
// [kBlackbodyMinK, kBlackbodyMaxK]; NaN gives NaN.
constexpr double kBlackbodyMinK = 1000.0;
constexpr double kBlackbodyMaxK = 100000.0;
glm::dvec3 blackbodyXyz(double temperatureK);

// The same colour in linear sRGB (IEC 61966-2-1 primaries, D65 white), clipped into the gamut
// (a cool blackbody has slightly negative blue) and rescaled to luminance
// 0.2126 R + 0.7152 G + 0.0722 B = 1.
glm::dvec3 blackbodyLinearSrgb(double temperatureK);

// A star's colour from its B-V index: blackbodyLinearSrgb(temperatureFromBv(bMinusV)).
// A star without a B-V (NaN) gets kDefaultStarBv's colour rather than none at all.
constexpr double kDefaultStarBv = 0.65;  // the Sun's, 0.653 (Ramirez et al. 2012, ApJ 752, 5)
glm::dvec3 starColourFromBv(double bMinusV);

// starColourFromBv from a table (every 1/2048 mag of B-V over [kBvMin, kBvMax], interpolated):
// the exact one integrates Planck's law over 471 wavelengths, ~25 us a star, 15 s for a 600k
// catalogue's sprites. Within 1e-4 relative of it (6e-5 measured, in blue where the gamut clip
// bends the curve: StarOctreeStreamer.TabulatedColourIsTheExactOne); thread-safe.
glm::dvec3 tabulatedStarColourFromBv(double bMinusV);

}  // namespace nebula
