#version 330 compatibility
// Single-pass GPU ray casting of one reflection/emission nebula (thesis 3.4.1; Magnor et al.
// 2005): star light scattered by dust through the Monte-Carlo band table, H-alpha and [OIII]
// emission, extinction per band toward the eye. Same ray set-up, segment rule, jitter,
// empty-space skip and output as nebula_raycast.frag.glsl (dual-source blending
// dst = src0 + src1 * dst). With multiple scattering on (NEBULA_DIFFUSE_LIGHT), every sample
// adds the light scattered two or more times from the transport solve's textures
// (common/reflection_source.glsl, physics/diffuse_light.h).
#include "common/ray_box.glsl"
#include "common/jitter.glsl"
#include "common/compositing.glsl"
#include "common/ray_segments.glsl"
#include "common/projection.glsl"
#include "common/reflection_source.glsl"

uniform sampler3D u_volume;           // rho, e_Ha, e_O3, tau of star 0
uniform sampler3D u_starDepths;      // tau of stars 1..3 (with two or more)
uniform float u_cell;                 // voxel size of this level, cube edges
uniform float u_rMinPc;               // inverse-square clamp: half a voxel, pc
uniform vec3 u_bandGain;              // 2^band_exposure

uniform vec3 u_cameraTex;
uniform vec3 u_orthoDirTex;      // orthographic view direction; 0: perspective (NebulaDrawable)
uniform float u_stepLength;
uniform bool u_jitterEnabled;
uniform uint u_jitterSeed;
uniform float u_occupiedRadius;

in vec3 v_texPos;
uniform mat3 u_texFromEyeDir;     // non-planar projections: eye-frame direction -> texture space
layout(location = 0, index = 0) out vec4 o_radiance;
layout(location = 0, index = 1) out vec4 o_transmittance;

const int kMaxSegments = NEBULA_MAX_SEGMENTS;  // kMaxRaySegments, src/render/ShaderConstants.h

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
    vec3 toEye = -dir;
    vec3 radiance = vec3(0.0);
    vec3 transmittance = vec3(1.0);
    for (int k = ray.firstSegment; k < kMaxSegments; ++k) {
        float start = span.x + float(k) * u_stepLength;
        if (start >= stop) break;
        float len = min(u_stepLength, span.y - start);
        vec3 p = ray.origin + dir * (start + jitter * len);
        vec3 source, sigma;
        reflectionSample(u_volume, u_starDepths, u_cell, u_rMinPc, p, toEye, source, sigma);
        addSegment(radiance, transmittance, source, sigma, len);
        if (all(lessThan(transmittance, vec3(kEarlyTerminationTransmittance)))) break;
    }
    radiance *= u_bandGain;
    float meanTransmittance = dot(transmittance, vec3(1.0 / 3.0));
    o_radiance = vec4(radiance, 1.0 - meanTransmittance);
    o_transmittance = vec4(transmittance, meanTransmittance);
}
