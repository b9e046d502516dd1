#version 330 compatibility
// One difference image of the multi-resolution multiple-scattering approximation (thesis
// 3.4.2, 2.5.5; Magnor et al. 2005; docs/optics.md): along each ray of a reduced-size image
// the nebula is integrated twice at the same sample points, once from level k (coarse cells,
// whose Monte-Carlo P holds more in-cell multiple scattering) and once from level k - 1, and
// the difference of the two radiances is written. The main pass adds these images,
// up-sampled, to its own radiance.
#include "common/ray_box.glsl"
#include "common/jitter.glsl"
#include "common/compositing.glsl"
#include "common/reflection_source.glsl"

uniform sampler3D u_volume;          // level k - 1 (finer)
uniform sampler3D u_transmittance0;
uniform sampler3D u_transmittance1;
uniform sampler3D u_transmittance2;
uniform sampler3D u_transmittance3;
uniform sampler3D u_coarseVolume;    // level k
uniform sampler3D u_coarseTransmittance0;
uniform sampler3D u_coarseTransmittance1;
uniform sampler3D u_coarseTransmittance2;
uniform sampler3D u_coarseTransmittance3;
uniform float u_cell;                // voxel size of level k - 1
uniform float u_coarseCell;          // voxel size of level k
uniform float u_rMinPc;
uniform float u_coarseRMinPc;
uniform vec3 u_bandGain;

uniform vec3 u_cameraTex;
uniform float u_stepLength;
uniform bool u_jitterEnabled;
uniform uint u_jitterSeed;

in vec3 v_texPos;
out vec4 o_difference;

const int kMaxSegments = 7100;

void main()
{
    vec3 dir = normalize(v_texPos - u_cameraTex);
    vec2 span = intersectUnitBox(u_cameraTex, dir);
    if (span.y <= span.x) discard;
    float jitter = u_jitterEnabled ? pixelJitter(uvec2(gl_FragCoord.xy), u_jitterSeed) : 0.5;
    vec3 toEye = -dir;
    vec3 fine = vec3(0.0), fineT = vec3(1.0);
    vec3 coarse = vec3(0.0), coarseT = vec3(1.0);
    for (int k = 0; k < kMaxSegments; ++k) {
        float start = span.x + float(k) * u_stepLength;
        if (start >= span.y) break;
        float len = min(u_stepLength, span.y - start);
        vec3 p = u_cameraTex + dir * (start + jitter * len);
        vec3 source, sigma;
        reflectionSample(u_volume, u_transmittance0, u_transmittance1, u_transmittance2,
                         u_transmittance3, u_cell, u_rMinPc, p, toEye, source, sigma);
        addSegment(fine, fineT, source, sigma, len);
        reflectionSample(u_coarseVolume, u_coarseTransmittance0, u_coarseTransmittance1,
                         u_coarseTransmittance2, u_coarseTransmittance3, u_coarseCell,
                         u_coarseRMinPc, p, toEye, source, sigma);
        addSegment(coarse, coarseT, source, sigma, len);
        if (all(lessThan(max(fineT, coarseT), vec3(kEarlyTerminationTransmittance)))) break;
    }
    o_difference = vec4((coarse - fine) * u_bandGain, 1.0);
}
