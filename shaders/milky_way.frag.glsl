#version 330 compatibility
// The Milky Way panorama as HDR background radiance: each pixel's ICRS view direction looked up
// in an equatorial equirectangular image (catalogs/sky/README.md: u = 0.25 - RA / 360, mod 1;
// top row Dec +90). The texture is sRGB, so the GPU decodes it to linear before filtering.
// Added (GL_ONE, GL_ONE) to the clear colour before anything else is drawn: the nebulae then
// composite over it through their per-band transmittance, so dark clouds silhouette against it.

#include "common/projection.glsl"

uniform sampler2D u_sky;
uniform mat3 u_worldFromEyeDir;  // non-planar projections: eye-frame direction -> ICRS
uniform vec3 u_dirCentre;  // world (ICRS) ray direction at NDC (0, 0), unnormalised
uniform vec3 u_dirPerX;    // change of that direction per unit NDC x
uniform vec3 u_dirPerY;    // ... per unit NDC y
uniform float u_scale;     // 2^brightness

in vec2 v_ndc;
out vec4 o_radiance;

const float kInvTwoPi = 0.15915494309189535;
const float kInvPi = 0.3183098861837907;

void main()
{
    vec3 d;
    bool inside = true;
    if (u_projection != 0) {
        // No discard: the derivatives below need the neighbours of a pixel at the circle too.
        vec3 eyeDir;
        inside = projectionEyeRay(gl_FragCoord.xy, eyeDir);
        d = normalize(u_worldFromEyeDir * eyeDir);
    } else {
        d = normalize(u_dirCentre + v_ndc.x * u_dirPerX + v_ndc.y * u_dirPerY);
    }
    // RA grows to the left in the image (the sky seen from inside); column 0 is RA 90 deg.
    float u = fract(0.25 - atan(d.y, d.x) * kInvTwoPi);
    // OSG loads images bottom row first, so t = 0 is the image's bottom row: Dec -90.
    float v = 0.5 + asin(clamp(d.z, -1.0, 1.0)) * kInvPi;

    // u jumps by 1 at RA 90 deg; a derivative taken across the jump would select the coarsest
    // mip level along a whole line of pixels. The same u shifted by half a turn jumps elsewhere:
    // of the two derivatives, the smaller is the true one (Tarini 2012, "Cylindrical and
    // toroidal parameterizations without vertex seams").
    float uShifted = fract(u + 0.5);
    vec2 dudx = vec2(dFdx(u), dFdx(uShifted));
    vec2 dudy = vec2(dFdy(u), dFdy(uShifted));
    // Then scaled by cos(dec): toward the poles a texel row shrinks on the sky by cos(dec), and
    // the GPU's isotropic mip choice would take that stretch as blur in Dec too (a few degrees of
    // haze about each pole). A real panorama is band-limited on the sphere, so rows near the pole
    // hold nothing finer than that footprint, and nothing aliases. (Anisotropic filtering would
    // do this in hardware, but llvmpipe's gives wrong texels with textureGrad: measured.)
    float cosDec = sqrt(max(0.0, 1.0 - d.z * d.z));
    float gradUx = cosDec * (abs(dudx.x) <= abs(dudx.y) ? dudx.x : dudx.y);
    float gradUy = cosDec * (abs(dudy.x) <= abs(dudy.y) ? dudy.x : dudy.y);
    vec3 texel = textureGrad(u_sky, vec2(u, v), vec2(gradUx, dFdx(v)), vec2(gradUy, dFdy(v))).rgb;

    // Alpha 0: the background covers nothing, so alpha stays the coverage of what is drawn.
    o_radiance = vec4(inside ? u_scale * texel : vec3(0.0), 0.0);
}
