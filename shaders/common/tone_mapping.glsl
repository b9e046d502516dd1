// Exposure, tone curve and sRGB encoding. Mirror of src/physics/tone_mapping.cpp.
// Codes of u_toneMap: toneMapCode in src/render/ShaderConstants.h.
const int kToneMapLinear = NEBULA_TONE_MAP_LINEAR;
const int kToneMapReinhard = NEBULA_TONE_MAP_REINHARD;
const int kToneMapAces = NEBULA_TONE_MAP_ACES;

float applyToneCurve(int op, float x)
{
    if (op == kToneMapReinhard) return x / (1.0 + x);
    if (op == kToneMapAces)  // Narkowicz 2015 fit of the ACES filmic curve
        return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    return clamp(x, 0.0, 1.0);
}

float linearToSrgb(float x)  // IEC 61966-2-1
{
    x = clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

vec3 toneMapPixel(vec3 hdr, float exposureScale, int op)
{
    vec3 x = max(hdr, vec3(0.0)) * exposureScale;
    return vec3(linearToSrgb(applyToneCurve(op, x.r)), linearToSrgb(applyToneCurve(op, x.g)),
                linearToSrgb(applyToneCurve(op, x.b)));
}
