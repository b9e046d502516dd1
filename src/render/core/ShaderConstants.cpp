#include "render/core/ShaderConstants.h"

#include <cstdio>

namespace nebula {

namespace {

std::string define(const char* name, int value)
{
    return std::string("#define ") + name + ' ' + std::to_string(value) + '\n';
}

// A GLSL float literal that reads back as the float nearest `value`.
std::string define(const char* name, double value)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", value);
    std::string literal(text);
    if (literal.find_first_of(".e") == std::string::npos) literal += ".0";
    return std::string("#define ") + name + ' ' + literal + '\n';
}

}  // namespace

std::string shaderConstantsPreamble()
{
    return define("NEBULA_MAX_SEGMENTS", kMaxRaySegments) +
           define("NEBULA_MAX_ILLUMINATING_STARS", kMaxIlluminatingStars) +
           define("NEBULA_MAX_STAR_NEBULAE", kMaxStarNebulae) +
           define("NEBULA_HISTOGRAM_BINS", kHistogramBins) +
           define("NEBULA_TONE_MAP_LINEAR", toneMapCode(ToneMap::Linear)) +
           define("NEBULA_TONE_MAP_REINHARD", toneMapCode(ToneMap::Reinhard)) +
           define("NEBULA_TONE_MAP_ACES", toneMapCode(ToneMap::Aces)) +
           define("NEBULA_NORMALIZATION_OFF", normalizationCode(HistogramNormalization::Off)) +
           define("NEBULA_NORMALIZATION_LUMINANCE",
                  normalizationCode(HistogramNormalization::Luminance)) +
           define("NEBULA_NORMALIZATION_PER_BAND",
                  normalizationCode(HistogramNormalization::PerBand)) +
           define("NEBULA_EARLY_TERMINATION_TRANSMITTANCE", kEarlyTerminationTransmittance) +
           define("NEBULA_STAR_CORE_SIGMA", kStarCoreSigmaPx) +
           define("NEBULA_STAR_HALO_SIGMA", kStarHaloSigmaPx) +
           define("NEBULA_STAR_HALO_FRACTION", kStarHaloFraction) +
           define("NEBULA_STAR_VISIBLE_RADIANCE", kStarVisibleRadiance) +
           define("NEBULA_STAR_MIN_RADIUS", kStarMinRadiusPx) +
           define("NEBULA_STAR_MAX_RADIUS", kStarMaxRadiusPx) +
           define("NEBULA_STAR_BLOOM_REFERENCE_FLUX", kStarBloomReferenceFlux) +
           define("NEBULA_STAR_BLOOM_MAX_SIGMA", kStarBloomMaxSigmaPx) +
           define("NEBULA_STAR_BLOOM_MAX_RADIUS", kStarBloomMaxRadiusPx) +
           define("NEBULA_STAR_BLOOM_FRACTION_PER_DECADE", kStarBloomFractionPerDecade) +
           define("NEBULA_STAR_BLOOM_MAX_FRACTION", kStarBloomMaxFraction);
}

}  // namespace nebula
