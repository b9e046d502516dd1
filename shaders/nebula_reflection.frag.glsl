#version 330 compatibility
// Single-pass GPU ray casting of one reflection/emission nebula (thesis 3.4.1; Magnor et al.
// 2005): star light scattered by dust through the Monte-Carlo band table, H-alpha and [OIII]
// emission, extinction per band toward the eye. Same ray set-up, segment rule, jitter,
// empty-space skip and output as nebula_raycast.frag.glsl (dual-source blending
// dst = src0 + src1 * dst). With multiple scattering on, the up-sampled difference images of the
// coarser levels (nebula_ms_difference.frag.glsl) are added to the radiance.
#include "common/ray_box.glsl"
#include "common/jitter.glsl"
#include "common/compositing.glsl"
#include "common/ray_segments.glsl"
#include "common/reflection_source.glsl"

uniform sampler3D u_volume;           // rho, e_Ha, e_O3, tau of star 0
uniform sampler3D u_starDepths;      // tau of stars 1..3 (with two or more)
uniform float u_cell;                 // voxel size of this level, cube edges
uniform float u_rMinPc;               // inverse-square clamp: half a voxel, pc
uniform vec3 u_bandGain;              // 2^band_exposure
uniform int u_multipleScatteringLevels;  // 0: off; else difference images 1 .. this
uniform sampler2D u_multipleScattering1;  // level 1's, at 1/2 of the render size
uniform sampler2D u_multipleScattering2;  // level 2's, at 1/4
uniform sampler2D u_multipleScattering3;  // ...
uniform sampler2D u_multipleScattering4;
uniform sampler2D u_multipleScattering5;
uniform sampler2D u_multipleScattering6;
uniform vec2 u_viewportSize;

uniform vec3 u_cameraTex;
uniform float u_stepLength;
uniform bool u_jitterEnabled;
uniform uint u_jitterSeed;
uniform float u_occupiedRadius;

in vec3 v_texPos;
layout(location = 0, index = 0) out vec4 o_radiance;
layout(location = 0, index = 1) out vec4 o_transmittance;

const int kMaxSegments = 7100;

void main()
{
    RaySegments ray;
    if (!beginRay(u_cameraTex, v_texPos, u_stepLength, u_occupiedRadius, u_jitterEnabled,
                  u_jitterSeed, ray))
        discard;
    vec3 dir = ray.dir;
    vec2 span = ray.span;
    float stop = ray.stop;
    float jitter = ray.jitter;
    vec3 toEye = -dir;
    vec3 radiance = vec3(0.0);
    vec3 transmittance = vec3(1.0);
    for (int k = ray.firstSegment; k < kMaxSegments; ++k) {
        float start = span.x + float(k) * u_stepLength;
        if (start >= stop) break;
        float len = min(u_stepLength, span.y - start);
        vec3 p = u_cameraTex + dir * (start + jitter * len);
        vec3 source, sigma;
        reflectionSample(u_volume, u_starDepths, u_cell, u_rMinPc, p, toEye, source, sigma);
        addSegment(radiance, transmittance, source, sigma, len);
        if (all(lessThan(transmittance, vec3(kEarlyTerminationTransmittance)))) break;
    }
    radiance *= u_bandGain;
    // Bilinear up-sampling of each difference image to this pixel (thesis 3.4.2).
    vec2 screen = gl_FragCoord.xy / u_viewportSize;
    if (u_multipleScatteringLevels > 0) radiance += texture(u_multipleScattering1, screen).rgb;
    if (u_multipleScatteringLevels > 1) radiance += texture(u_multipleScattering2, screen).rgb;
    if (u_multipleScatteringLevels > 2) radiance += texture(u_multipleScattering3, screen).rgb;
    if (u_multipleScatteringLevels > 3) radiance += texture(u_multipleScattering4, screen).rgb;
    if (u_multipleScatteringLevels > 4) radiance += texture(u_multipleScattering5, screen).rgb;
    if (u_multipleScatteringLevels > 5) radiance += texture(u_multipleScattering6, screen).rgb;
    float meanTransmittance = dot(transmittance, vec3(1.0 / 3.0));
    o_radiance = vec4(radiance, 1.0 - meanTransmittance);
    o_transmittance = vec4(transmittance, meanTransmittance);
}
