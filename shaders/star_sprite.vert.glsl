#version 330 compatibility
#extension GL_ARB_gpu_shader5 : enable
// One star per vertex (GL_POINTS). Mirrors src/physics/star_sprite.h: apparent magnitude from
// the camera's own distance, flux, sprite size; then the star's per-band transmittance through
// up to four nebulae along the segment star -> camera, so the sprite (drawn after every nebula,
// added on top) is dimmed and reddened by exactly the dust in front of it: none for a star in
// front, the part up to its depth for a star inside, all of it for a star behind.
#include "common/ray_box.glsl"
#include "common/projection.glsl"

// gl_Vertex + gl_MultiTexCoord0.yzw: position relative to the field's origin (pc) as high + low
// floats (StarField.h on precision); gl_Color.rgb: colour of unit luminance;
// gl_MultiTexCoord0.x: absolute V magnitude.
uniform vec3 u_cameraHigh;      // camera in the field's frame, high + low (double on the CPU)
uniform vec3 u_cameraLow;
uniform mat3 u_eyeFromLocalRotation;  // the model-view's rotation; no translation reaches float
uniform vec4 u_viewport;        // x, y, width, height in pixels
uniform float u_fluxFactor;     // 2^brightness * kStarFluxScale
// Non-planar projections (u_projection != 0, common/projection.glsl): the star's window position
// comes from the projection per vertex; the sprite stays a round PSF in the image's pixels, and
// the fragment shader scales its radiance by the pixel's solid angle so the flux is kept.
// u_seamPass 1 (equirectangular only): the second draw, of the sprites crossing the left or
// right edge, one image width over.
uniform int u_seamPass;
// Apparent V (from the camera) of the faintest star drawn: the star octree's limit
// (StarField::setMagLimit); FLT_MAX for a flat catalogue, cut on the CPU.
uniform float u_magLimit;

// GPU compilers may reassociate float sums (fast math is their default) and so lose the low
// parts of the high/low positions: `precise` (ARB_gpu_shader5, core in GLSL 4.00) forbids it.
#ifdef GL_ARB_gpu_shader5
#define STAR_PRECISE precise
#else
#define STAR_PRECISE
#endif

const int kMaxNebulae = NEBULA_MAX_STAR_NEBULAE;  // kMaxStarNebulae, src/render/ShaderConstants.h
#if NEBULA_MAX_STAR_NEBULAE != 4
#error "star_sprite.vert.glsl declares exactly four nebula samplers"
#endif
uniform int u_nebulaCount;
uniform mat4 u_texFromLocal[kMaxNebulae];  // field frame -> nebula texture space
uniform vec3 u_cameraTex[kMaxNebulae];     // camera in each nebula's texture space (double on CPU)
uniform float u_densityScale[kMaxNebulae];  // times [render] opacity: the column the eye sees
uniform vec3 u_extinctionRatio[kMaxNebulae];
uniform sampler3D u_nebulaVolume0;         // separate samplers: GLSL 3.30 indexes sampler
uniform sampler3D u_nebulaVolume1;         // arrays with constants only
uniform sampler3D u_nebulaVolume2;
uniform sampler3D u_nebulaVolume3;

// physics/star_sprite.h, through the preamble (render/core/ShaderConstants.cpp).
const float kCoreSigma = NEBULA_STAR_CORE_SIGMA;
const float kHaloSigma = NEBULA_STAR_HALO_SIGMA;
const float kHaloFraction = NEBULA_STAR_HALO_FRACTION;
const float kVisibleRadiance = NEBULA_STAR_VISIBLE_RADIANCE;
const float kMinRadius = NEBULA_STAR_MIN_RADIUS;
const float kMaxRadius = NEBULA_STAR_MAX_RADIUS;
const float kBloomReferenceFlux = NEBULA_STAR_BLOOM_REFERENCE_FLUX;
const float kBloomMaxSigma = NEBULA_STAR_BLOOM_MAX_SIGMA;
const float kBloomMaxRadius = NEBULA_STAR_BLOOM_MAX_RADIUS;
const float kBloomFractionPerDecade = NEBULA_STAR_BLOOM_FRACTION_PER_DECADE;
const float kBloomMaxFraction = NEBULA_STAR_BLOOM_MAX_FRACTION;
uniform int u_bloom;  // [stars] bloom: bright stars' halo widens (starHaloSigmaPx)
// Segments per cube edge for the transmittance march (the nebula ray caster's default is 128;
// the transmittance of a smooth density needs fewer, and this runs per star per nebula).
const float kStepsPerEdge = 64.0;
const int kMaxSteps = 112;  // the cube diagonal, sqrt(3) * 64, rounded up

flat out vec2 v_centre;       // window position of the star (pixels)
flat out vec4 v_box;          // first and last pixel column and row covered: x0, y0, x1, y1
flat out vec2 v_norm;         // 1 / (sum of each gaussian over the box): core, halo
flat out vec3 v_flux;         // per band, transmittance included
flat out float v_haloSigma;   // kHaloSigma, or wider with bloom
flat out float v_haloFraction;  // kHaloFraction, or more with bloom

// toStar: star - camera in the field's frame (pc).
vec3 transmittanceThrough(sampler3D volume, int i, vec3 toStar)
{
    vec3 camera = u_cameraTex[i];
    vec3 d = mat3(u_texFromLocal[i]) * toStar;
    vec2 span = intersectUnitBox(camera, d);  // t in units of the whole segment
    float t0 = span.x;
    float t1 = min(span.y, 1.0);               // the star itself ends the segment
    if (t1 <= t0) return vec3(1.0);
    float len = (t1 - t0) * length(d);         // texture units inside the cube
    int n = clamp(int(ceil(len * kStepsPerEdge)), 1, kMaxSteps);
    float dt = (t1 - t0) / float(n);
    float rhoSum = 0.0;
    for (int k = 0; k < n; ++k)
        rhoSum += max(textureLod(volume, camera + d * (t0 + (float(k) + 0.5) * dt), 0.0).r, 0.0);
    // sigma_b = density_scale rho ratio_b per texture unit (emission_absorption.h)
    vec3 tau = u_densityScale[i] * u_extinctionRatio[i] * rhoSum * (len / float(n));
    return exp(-tau);
}

// Sum over pixel centres first..last of a unit-peak gaussian about c.
float gaussianSum(float first, float last, float c, float sigma)
{
    float s = 0.0;
    for (float p = first; p <= last; p += 1.0) {
        float x = p + 0.5 - c;
        s += exp(-x * x / (2.0 * sigma * sigma));
    }
    return s;
}

float visibleRadius(float energy, float sigma)
{
    float peak = energy / (6.2831853 * sigma * sigma);
    return peak > kVisibleRadiance ? sigma * sqrt(2.0 * log(peak / kVisibleRadiance)) : 0.0;
}

void cullStar()
{
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    gl_PointSize = 1.0;
    v_flux = vec3(0.0);
}

void main()
{
    // Each difference pairs nearby values, so both are exact or nearly (Sterbenz); their sum
    // is star - camera to float rounding of the result.
    STAR_PRECISE vec3 toStar = (gl_Vertex.xyz - u_cameraHigh) + (gl_MultiTexCoord0.yzw - u_cameraLow);
    vec3 eye = u_eyeFromLocalRotation * toStar;
    vec4 clip;
    vec2 window = vec2(0.0);
    bool inView = true;
    if (u_projection != 0) {
        inView = projectionWindowOf(eye, window);
        clip = vec4((window - u_viewport.xy) / u_viewport.zw * 2.0 - 1.0, 0.0, 1.0);
    } else {
        clip = gl_ProjectionMatrix * vec4(eye, 1.0);
        // Stars have no depth (the depth test is off): one nearer than the near plane (1e-4 pc)
        // or beyond the far one is still drawn, at mid-depth inside the clip volume.
        clip.z = 0.0;
    }
    float distancePc = length(toStar);
    if (!inView) {
        cullStar();
        return;
    }
    if (clip.w <= 0.0 || distancePc <= 0.0) {
        // Behind the camera (or at it): outside every clip plane.
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        gl_PointSize = 1.0;
        v_flux = vec3(0.0);
        return;
    }
    float m = gl_MultiTexCoord0.x + 5.0 * log(distancePc / 10.0) / log(10.0);
    if (m > u_magLimit) {
        cullStar();
        return;
    }
    float flux = pow(10.0, -0.4 * m) * u_fluxFactor;
    // The size follows the unattenuated flux: dust dims a star, it does not shrink its image.
    float haloSigma = kHaloSigma;
    float haloFraction = kHaloFraction;
    if (u_bloom != 0 && flux > kBloomReferenceFlux) {
        haloSigma = min(kHaloSigma * pow(flux / kBloomReferenceFlux, 0.25), kBloomMaxSigma);
        haloFraction = min(kHaloFraction + kBloomFractionPerDecade *
                                               log(flux / kBloomReferenceFlux) / log(10.0),
                           kBloomMaxFraction);
    }
    v_haloSigma = haloSigma;
    v_haloFraction = haloFraction;
    float r = max(visibleRadius(flux * (1.0 - haloFraction), kCoreSigma),
                  visibleRadius(flux * haloFraction, haloSigma));
    r = clamp(r, kMinRadius, u_bloom != 0 ? kBloomMaxRadius : kMaxRadius);
    if (u_seamPass != 0) {
        float shift = window.x - u_viewport.x < r + 1.0 ? u_viewport.z
                      : u_viewport.x + u_viewport.z - window.x < r + 1.0 ? -u_viewport.z : 0.0;
        if (shift == 0.0) {
            cullStar();
            return;
        }
        window.x += shift;
        clip.x += 2.0 * shift / u_viewport.z;
    }

    vec3 transmittance = vec3(1.0);
    if (u_nebulaCount > 0) transmittance *= transmittanceThrough(u_nebulaVolume0, 0, toStar);
    if (u_nebulaCount > 1) transmittance *= transmittanceThrough(u_nebulaVolume1, 1, toStar);
    if (u_nebulaCount > 2) transmittance *= transmittanceThrough(u_nebulaVolume2, 2, toStar);
    if (u_nebulaCount > 3) transmittance *= transmittanceThrough(u_nebulaVolume3, 3, toStar);
    v_flux = flux * gl_Color.rgb * transmittance;

    if (u_projection != 0) {
        v_centre = window;
    } else {
        vec2 ndc = clip.xy / clip.w;
        v_centre = u_viewport.xy + (ndc * 0.5 + 0.5) * u_viewport.zw;
    }
    // Pixels whose centres lie within r of the star, per axis.
    vec2 first = ceil(v_centre - r - 0.5);
    vec2 last = floor(v_centre + r - 0.5);
    v_box = vec4(first, last);
    v_norm = vec2(1.0 / (gaussianSum(first.x, last.x, v_centre.x, kCoreSigma) *
                         gaussianSum(first.y, last.y, v_centre.y, kCoreSigma)),
                  1.0 / (gaussianSum(first.x, last.x, v_centre.x, haloSigma) *
                         gaussianSum(first.y, last.y, v_centre.y, haloSigma)));
    gl_Position = clip;
    // Covers the box with a pixel to spare on each side, whatever the rasteriser's rounding;
    // the fragment shader keeps exactly the box.
    gl_PointSize = 2.0 * r + 3.0;
    if (u_seamPass != 0) {
        // The wrapped copy's centre lies off the viewport, and GL discards a point whose centre
        // is outside the clip volume: draw it from the nearest column inside, grown to still
        // cover the box (the fragment shader keeps exactly the box).
        float inside = clamp(window.x, u_viewport.x + 0.5, u_viewport.x + u_viewport.z - 0.5);
        gl_Position.x = ((inside - u_viewport.x) / u_viewport.z * 2.0 - 1.0) * gl_Position.w;
        gl_PointSize += 2.0 * abs(window.x - inside);
    }
}
