#version 330 compatibility
// HDR frame -> display-referred sRGB (thesis 3.4.3's exposure step, done after compositing), and
// the linear frame at output size for EXR. A render made at a reduced resolution_scale is
// up-sampled here with bilinear filtering; at full size texels are fetched one to one.
#include "common/tone_mapping.glsl"
#include "common/histogram_normalization.glsl"
#include "common/histogram_overlay.glsl"

uniform sampler2D u_hdr;
uniform bool u_upsample;
uniform float u_exposureScale;  // 2^exposure
uniform int u_toneMap;
// Grading before the display steps (src/render/PostProcess.h): per-band exposure, then eq. 3.1.
uniform vec3 u_bandScale;        // 2^band_exposure
uniform int u_normalization;     // kNormalization* of common/histogram_normalization.glsl
uniform vec3 u_normOffset;       // K_min per band, or the luminance's in .x
uniform vec3 u_normScale;        // 1 / (K_max - K_min) likewise

in vec2 v_uv;
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_hdr;

void main()
{
    vec4 hdr = u_upsample ? texture(u_hdr, v_uv) : texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0);
    vec3 graded = normalizeHistogram(hdr.rgb * u_bandScale, u_normalization, u_normOffset, u_normScale);
    vec3 display = toneMapPixel(graded, u_exposureScale, u_toneMap);
    o_color = vec4(drawHistogramOverlay(display, ivec2(gl_FragCoord.xy)), 1.0);
    o_hdr = vec4(graded, hdr.a);
}
