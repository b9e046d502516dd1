#include "physics/tone_mapping.h"

#include <algorithm>
#include <cmath>

namespace nebula {

bool parseToneMap(const std::string& name, ToneMap& out)
{
    if (name == "linear") {
        out = ToneMap::Linear;
    } else if (name == "reinhard") {
        out = ToneMap::Reinhard;
    } else if (name == "aces") {
        out = ToneMap::Aces;
    } else {
        return false;
    }
    return true;
}

const char* toneMapName(ToneMap op)
{
    switch (op) {
        case ToneMap::Linear:
            return "linear";
        case ToneMap::Reinhard:
            return "reinhard";
        case ToneMap::Aces:
            return "aces";
    }
    return "unknown";
}

double exposureScale(double exposureStops) { return std::exp2(exposureStops); }

double applyToneCurve(ToneMap op, double x)
{
    x = std::max(x, 0.0);  // negative radiance is a numerical artefact, never a colour
    switch (op) {
        case ToneMap::Linear:
            return std::min(x, 1.0);
        case ToneMap::Reinhard:
            return x / (1.0 + x);
        case ToneMap::Aces: {
            // Narkowicz 2015, "ACES Filmic Tone Mapping Curve": a rational fit of the RRT+ODT.
            // It exceeds 1 for large x (2.51 / 2.43 > 1), hence the clamp.
            const double y = (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
            return std::clamp(y, 0.0, 1.0);
        }
    }
    return 0.0;
}

double linearToSrgb(double x)
{
    // IEC 61966-2-1 transfer function.
    x = std::clamp(x, 0.0, 1.0);
    if (x <= 0.0031308) return 12.92 * x;
    return 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double srgbToLinear(double x)
{
    x = std::clamp(x, 0.0, 1.0);  // pow of a negative base would be NaN
    if (x <= 0.04045) return x / 12.92;
    return std::pow((x + 0.055) / 1.055, 2.4);
}

glm::dvec3 toneMapPixel(const glm::dvec3& hdr, double exposureStops, ToneMap op)
{
    const double scale = exposureScale(exposureStops);
    glm::dvec3 out;
    for (int c = 0; c < 3; ++c) {
        out[c] = linearToSrgb(applyToneCurve(op, std::max(hdr[c], 0.0) * scale));
    }
    return out;
}

}  // namespace nebula
