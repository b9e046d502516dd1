#pragma once
// How a star becomes pixels: its flux in the HDR image and the point-spread it is spread over.
// shaders/star_sprite.vert.glsl mirrors these functions and gets these constants through the
// shader preamble (render/core/ShaderConstants.cpp, checked by ShaderConstantsTest); the GL test
// tests/gl/StarCompositingTest.cpp compares the rendered sums with these values.
//
// The point-spread is two separable gaussians, a narrow core and a wide faint halo, each
// normalised over exactly the pixels the sprite covers, so the HDR radiance summed over a
// sprite is the star's flux whatever its size or sub-pixel position (energy is conserved; a
// faint star shrinks to the minimum size and then only its flux goes down, never abruptly).

namespace nebula {

// HDR radiance summed over the sprite of a V = 0 star, before exposure. With it, a V = 0 star's
// core pixel is about kStarFluxScale * (1 - halo) / (2 pi 0.7^2) ~ 1.3: bright (it saturates
// under the ACES curve at exposure 0) while its halo stays a glow of a few pixels, not a disc;
// a V = 6.5 star peaks near 3e-3, one or two 8-bit levels above black after sRGB encoding.
constexpr double kStarFluxScale = 4.0;

constexpr double kStarCoreSigmaPx = 0.7;  // about the width of a well-sampled star image
constexpr double kStarHaloSigmaPx = 3.0;
constexpr double kStarHaloFraction = 0.1;  // of the flux, in the halo
// The sprite reaches out to where the point-spread falls below this HDR radiance (below one
// 8-bit level near black at exposure 0), so brighter stars get bigger sprites ...
constexpr double kStarVisibleRadiance = 2e-4;
// ... clamped: at least a 1.5 px box (one or two pixels per axis, so faint stars keep their
// place) and at most 24 px (bright stars glow but do not become discs).
constexpr double kStarMinRadiusPx = 0.75;
constexpr double kStarMaxRadiusPx = 12.0;

// The bloom look ([stars] bloom, a planetarium's): bright stars drawn bigger by a wider, stronger
// halo, the flux unchanged (the point-spread stays normalised over its box, so the EXR keeps each
// star's flux; light only moves from the core to the halo). Above the flux of a V = 3 star seen
// at brightness 0, the halo's sigma grows as the fourth root of the flux, to at most
// kStarBloomMaxSigmaPx, and its share of the flux from kStarHaloFraction by
// kStarBloomFractionPerDecade per decade of flux, to at most kStarBloomMaxFraction; the sprite
// may reach kStarBloomMaxRadiusPx. Sirius (V -1.46): a halo 8.4 px wide holding 31 % of the
// light instead of 3 px and 10 %; a V = 3 star is unchanged.
constexpr double kStarBloomReferenceFlux = 0.2523829377920773;  // starSpriteFlux(3.0, 0.0)
constexpr double kStarBloomMaxSigmaPx = 12.0;
constexpr double kStarBloomMaxRadiusPx = 48.0;
constexpr double kStarBloomFractionPerDecade = 0.12;
constexpr double kStarBloomMaxFraction = 0.5;

// HDR flux of a star of apparent magnitude m: 10^(-0.4 m) 2^brightness kStarFluxScale
// (DESIGN.md: flux ~ 10^(-0.4 m)).
double starSpriteFlux(double apparentMagnitude, double brightnessStops);

// The halo's sigma (px) and share of the flux for a star of the given flux: kStarHaloSigmaPx and
// kStarHaloFraction, or with bloom the law above.
double starHaloSigmaPx(double flux, bool bloom);
double starHaloFraction(double flux, bool bloom);

// Half-width of the sprite box in pixels for a star of the given flux (see the constants).
double starSpriteRadiusPx(double flux, bool bloom = false);

// The limiting magnitude at a field of view: magLimit + 5 log10(referenceFov / fov), Stellarium's
// law, and this renderer's own physics: a sprite's radiance is its flux over a pixel's solid
// angle, which goes as fov^2, so a star at the limit keeps its on-screen brightness whatever the
// field. referenceFov or fov <= 0: magLimit.
double starMagLimitAtField(double magLimit, double referenceFovDeg, double fovDeg);

}  // namespace nebula
