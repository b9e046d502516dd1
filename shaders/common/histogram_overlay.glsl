// A small graph of the frame's luminance histogram drawn over the display image: log-count
// bars over log2 radiance, with K_min and K_max marked. Only pixels inside the rectangle change
// (tests/gl/HistogramTest.cpp checks). Bars come from src/render/HistogramOverlay.cpp.
const int kOverlayBins = NEBULA_HISTOGRAM_BINS;  // kHistogramBins in src/physics/histogram.h

uniform bool u_overlay;
uniform ivec4 u_overlayRect;                 // x, y (GL origin: bottom left), width, height
uniform float u_overlayBars[kOverlayBins];   // bar heights in [0, 1]
uniform vec2 u_overlayMarkers;               // K_min, K_max across the rectangle, in [0, 1]

vec3 drawHistogramOverlay(vec3 display, ivec2 pixel)
{
    ivec2 local = pixel - u_overlayRect.xy;
    if (!u_overlay || any(lessThan(local, ivec2(0))) || any(greaterThanEqual(local, u_overlayRect.zw)))
        return display;
    vec2 size = vec2(u_overlayRect.zw);
    vec2 at = (vec2(local) + 0.5) / size;
    // Darkened backdrop so the graph reads over a bright nebula.
    vec3 color = display * 0.3;
    int bin = clamp(int(at.x * float(kOverlayBins)), 0, kOverlayBins - 1);
    if (at.y <= u_overlayBars[bin]) color = vec3(0.85);
    vec2 markerPixels = u_overlayMarkers * size.x;
    if (abs(float(local.x) + 0.5 - markerPixels.x) < 0.75 ||
        abs(float(local.x) + 0.5 - markerPixels.y) < 0.75)
        color = vec3(1.0, 0.55, 0.1);
    return color;
}
