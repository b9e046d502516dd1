#version 330 compatibility
// One difference image of the multi-resolution multiple-scattering approximation (thesis
// 3.4.2, 2.5.5; Magnor et al. 2005; docs/optics.md). Along each ray of a reduced-size image the
// nebula's level k is integrated twice at the same sample points: once with the cells of level
// k (voxel size u_coarseCell, whose band-table rows hold more of the cells' own multiple
// scattering) and once with the cells of level k - 1 (u_cell). Density, emission, star light and
// extinction are the same in both, so the difference is only the light the larger cells
// scatter more than the smaller ones: the multiple scattering of that scale, never the loss of
// detail of a coarser volume. The main pass adds these images, up-sampled, to its radiance.
#include "common/ray_box.glsl"
#include "common/jitter.glsl"
#include "common/compositing.glsl"
#include "common/reflection_source.glsl"

uniform sampler3D u_volume;          // level k: rho, e_Ha, e_O3, tau of star 0
uniform sampler3D u_starDepths;      // tau of stars 1..3 (with two or more)
uniform float u_cell;                // voxel size of level k - 1
uniform float u_coarseCell;          // voxel size of level k
uniform float u_rMinPc;              // half a voxel of level k, pc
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
    vec3 fine = vec3(0.0), coarse = vec3(0.0);
    vec3 transmittance = vec3(1.0), unused = vec3(1.0);
    for (int k = 0; k < kMaxSegments; ++k) {
        float start = span.x + float(k) * u_stepLength;
        if (start >= span.y) break;
        float len = min(u_stepLength, span.y - start);
        vec3 p = u_cameraTex + dir * (start + jitter * len);
        vec3 sourceFine, sourceCoarse, sigma;
        reflectionSample(u_volume, u_starDepths, u_cell, u_rMinPc, p, toEye, sourceFine, sigma);
        reflectionSample(u_volume, u_starDepths, u_coarseCell, u_rMinPc, p, toEye, sourceCoarse, sigma);
        vec3 before = transmittance;
        addSegment(coarse, transmittance, sourceCoarse, sigma, len);
        addSegment(fine, before, sourceFine, sigma, len);
        if (all(lessThan(transmittance, vec3(kEarlyTerminationTransmittance)))) break;
    }
    o_difference = vec4((coarse - fine) * u_bandGain, 1.0);
}
