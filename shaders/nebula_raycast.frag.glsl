#version 330 compatibility
// Single-pass GPU ray casting of one nebula (thesis 2.4.2 / 3.4.1, with the ray origin at the
// camera as in thesis 3.5). Emission-absorption optics of src/physics/emission_absorption.h.
// Output is premultiplied radiance plus per-band transmittance, blended with dual-source
// blending dst = src0 + src1 * dst, so nebulae drawn back to front composite per band.
#include "common/ray_box.glsl"
#include "common/jitter.glsl"
#include "common/compositing.glsl"
#include "common/ray_segments.glsl"
#include "common/projection.glsl"
#include "common/time_blend.glsl"

uniform sampler3D u_volume;       // r: density rho, g: emission e
uniform vec3 u_cameraTex;         // eye in texture space, computed per draw in double precision
uniform vec3 u_orthoDirTex;       // orthographic view direction; 0: perspective (NebulaDrawable)
uniform float u_stepLength;       // texture-space length of one segment (1 / steps)
uniform float u_densityScale;
uniform float u_viewOpacity;  // [render] opacity: here simply a factor on the density (no light is swept)
uniform vec3 u_extinctionRatio;
uniform vec3 u_dustColor;
uniform vec3 u_emissionColor;
uniform float u_emissionStrength;
uniform bool u_jitterEnabled;
uniform uint u_jitterSeed;
uniform float u_occupiedRadius;   // outside this sphere every sample is exactly zero

in vec3 v_texPos;
uniform mat3 u_texFromEyeDir;     // non-planar projections: eye-frame direction -> texture space
layout(location = 0, index = 0) out vec4 o_radiance;
layout(location = 0, index = 1) out vec4 o_transmittance;

// Upper bound on segments: the cube diagonal at the finest step the schema allows
// (kMaxRaySegments, src/render/ShaderConstants.h).
const int kMaxSegments = NEBULA_MAX_SEGMENTS;

void main()
{
    RaySegments ray;
    vec3 texPos = v_texPos;
    vec3 origin = u_cameraTex;
    // Under a non-planar projection the pixel's ray is the projection's, not the cube's (it
    // starts off the camera for an ODS eye); beginRay is the same.
    if (u_projection != 0 &&
        !projectionTextureRay(gl_FragCoord.xy, u_cameraTex, u_texFromEyeDir, origin, texPos))
        discard;
    if (!beginRay(origin, u_orthoDirTex, texPos, u_stepLength, u_occupiedRadius, u_jitterEnabled,
                  u_jitterSeed, ray))
        discard;
    vec3 dir = ray.dir;
    vec2 span = ray.span;
    float stop = ray.stop;
    float jitter = ray.jitter;
    vec3 radiance = vec3(0.0);
    vec3 transmittance = vec3(1.0);
    for (int k = ray.firstSegment; k < kMaxSegments; ++k) {
        // a_k = tEnter + k D, not a running sum, so float error does not drift along the ray.
        float start = span.x + float(k) * u_stepLength;
        if (start >= stop) break;
        float len = min(u_stepLength, span.y - start);
        vec3 p = ray.origin + dir * (start + jitter * len);
        vec2 s = volumeAt(u_volume, p).rg;
        float rho = max(s.r, 0.0) * u_viewOpacity;
        vec3 sigma = u_densityScale * rho * u_extinctionRatio;
        vec3 source = u_densityScale * rho * u_dustColor +
                      u_emissionStrength * max(s.g, 0.0) * u_emissionColor;
        addSegment(radiance, transmittance, source, sigma, len);
        if (all(lessThan(transmittance, vec3(kEarlyTerminationTransmittance)))) break;
    }
    float meanTransmittance = dot(transmittance, vec3(1.0 / 3.0));
    o_radiance = vec4(radiance, 1.0 - meanTransmittance);
    o_transmittance = vec4(transmittance, meanTransmittance);
}
