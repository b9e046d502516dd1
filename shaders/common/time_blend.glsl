// Time-evolving nebulae (src/render/NebulaPlayback.h): the volume between two time steps is
// their linear blend, (1 - b) * earlier + b * later (thesis eq. 3.2). Compiled in only for
// NEBULA_TIME_BLEND, so a still nebula keeps its one fetch a sample (llvmpipe would fetch both
// textures even behind a uniform branch). Star light stays consistent with the blended density:
// the star-depth channels hold tau, a line integral of density, so blending tau is the optical
// depth of the blended density (docs/time-evolution.md says how exact).

#ifdef NEBULA_TIME_BLEND
uniform sampler3D u_volumeNext;      // the later step of u_volume's texture layout
uniform sampler3D u_starDepthsNext;  // the later step's tau of stars 1..3 (two or more stars)
uniform float u_timeBlend;           // b in [0, 1]
#define NEBULA_WITH_NEXT_STEP(earlier, next, p) mix(earlier, texture(next, p), u_timeBlend)
#else
#define NEBULA_WITH_NEXT_STEP(earlier, next, p) (earlier)
#endif

vec4 volumeAt(sampler3D volume, vec3 p)
{
    return NEBULA_WITH_NEXT_STEP(texture(volume, p), u_volumeNext, p);
}

vec4 starDepthsAt(sampler3D starDepths, vec3 p)
{
    return NEBULA_WITH_NEXT_STEP(texture(starDepths, p), u_starDepthsNext, p);
}
