#pragma once
// HDR -> display: exposure in photographic stops, a tone curve, then sRGB encoding.
// Mirrored in shaders/post_tonemap.frag.glsl; tests compare the two.

#include <glm/vec3.hpp>
#include <string>

namespace nebula {

enum class ToneMap { Linear, Reinhard, Aces };

// "linear" | "reinhard" | "aces"; returns false for anything else.
bool parseToneMap(const std::string& name, ToneMap& out);
const char* toneMapName(ToneMap op);

double exposureScale(double exposureStops);   // 2^stops
double applyToneCurve(ToneMap op, double x);  // x >= 0 linear; result in [0,1]
double linearToSrgb(double x);                // IEC 61966-2-1, input clamped to [0,1]
double srgbToLinear(double x);

// exposure, tone curve, sRGB, per channel; result in [0,1].
glm::dvec3 toneMapPixel(const glm::dvec3& hdr, double exposureStops, ToneMap op);

}  // namespace nebula
