// Per-band exposure and histogram normalisation (thesis 3.4.3, eq. 3.1).
// Mirror of src/physics/histogram.cpp (normalizePixel); the tests compare the two.
const int kNormalizationOff = 0;
const int kNormalizationLuminance = 1;
const int kNormalizationPerBand = 2;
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
