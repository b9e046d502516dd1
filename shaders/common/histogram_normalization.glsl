// Per-band exposure and histogram normalisation (thesis 3.4.3, eq. 3.1).
// Mirror of src/physics/histogram.cpp (normalizePixel); the tests compare the two.
// Codes of u_normalization: normalizationCode in src/render/ShaderConstants.h.
const int kNormalizationOff = NEBULA_NORMALIZATION_OFF;
const int kNormalizationLuminance = NEBULA_NORMALIZATION_LUMINANCE;
const int kNormalizationPerBand = NEBULA_NORMALIZATION_PER_BAND;
const vec3 kLuminanceWeights = vec3(0.2126, 0.7152, 0.0722);

// K_out = (K - offset) * scale per band (PerBand), or on the luminance in .x (Luminance, which
// scales the pixel by L_out / L so its chromaticity is kept). Below K_min clamps to 0.
vec3 normalizeHistogram(vec3 k, int mode, vec3 offset, vec3 scale)
{
    if (mode == kNormalizationPerBand) return max((k - offset) * scale, vec3(0.0));
    if (mode == kNormalizationLuminance) {
        float l = dot(k, kLuminanceWeights);
        if (!(l > 0.0)) return vec3(0.0);
        return k * (max((l - offset.x) * scale.x, 0.0) / l);
    }
    return k;
}
