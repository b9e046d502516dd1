#version 330 compatibility
// One HDR texel per block of u_stride x u_stride pixels, band exposure applied, into a small
// float target that src/render/HistogramCache.cpp reads back to measure K_min and K_max.
// Point samples, not block means: averaging would pull in the tails the percentiles are about.
uniform sampler2D u_hdr;
uniform int u_stride;
uniform vec3 u_bandScale;  // 2^band_exposure, as the post pass applies it

layout(location = 0) out vec4 o_sample;

void main()
{
    ivec2 size = textureSize(u_hdr, 0);
    ivec2 texel = min(ivec2(gl_FragCoord.xy) * u_stride + u_stride / 2, size - 1);
    vec4 hdr = texelFetch(u_hdr, texel, 0);
    o_sample = vec4(hdr.rgb * u_bandScale, hdr.a);
}
