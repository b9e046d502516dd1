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
#endif

vec4 volumeAt(sampler3D volume, vec3 p)
{
    vec4 s = texture(volume, p);
#ifdef NEBULA_TIME_BLEND
    s = mix(s, texture(u_volumeNext, p), u_timeBlend);
#endif
    return s;
}

vec4 starDepthsAt(sampler3D starDepths, vec3 p)
{
    vec4 t = texture(starDepths, p);
#ifdef NEBULA_TIME_BLEND
    t = mix(t, texture(u_starDepthsNext, p), u_timeBlend);
#endif
    return t;
}
