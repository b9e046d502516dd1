#version 330 compatibility
// A star's point-spread: core and halo gaussians, each normalised over exactly the pixels of
// the box the vertex shader chose (see star_sprite.vert.glsl), so the sprite's pixels sum to
// the star's flux. Pixel offsets come from gl_FragCoord, not gl_PointCoord: the box must be
// the same pixels the vertex shader summed over, independent of how points are rasterised.
// Added to the HDR image (GL_ONE, GL_ONE) after every nebula.

#include "common/projection.glsl"

// physics/star_sprite.h, through the preamble (render/core/ShaderConstants.cpp).
const float kCoreSigma = NEBULA_STAR_CORE_SIGMA;

flat in vec2 v_centre;
flat in vec4 v_box;
flat in vec2 v_norm;
flat in vec3 v_flux;
flat in float v_haloSigma;     // kHaloSigma, or wider with [stars] bloom
flat in float v_haloFraction;  // kHaloFraction, or more with [stars] bloom

out vec4 o_radiance;

void main()
{
    vec2 pixel = floor(gl_FragCoord.xy);
    if (any(lessThan(pixel, v_box.xy)) || any(greaterThan(pixel, v_box.zw))) discard;
    vec2 d = gl_FragCoord.xy - v_centre;
    float r2 = dot(d, d);
    float psf = (1.0 - v_haloFraction) * v_norm.x * exp(-r2 / (2.0 * kCoreSigma * kCoreSigma)) +
                v_haloFraction * v_norm.y * exp(-r2 / (2.0 * v_haloSigma * v_haloSigma));
    // Alpha 0: stars add light, they cover nothing.
    // Non-planar projections: radiance is flux over the pixel's solid angle, relative to the
    // centre's, so the sum of radiance times solid angle is the flux wherever the star lands.
    if (u_projection != 0) psf /= projectionPixelSolidAngleRatio(gl_FragCoord.xy);
    o_radiance = vec4(v_flux * psf, 0.0);
}
