#include "data/Noise.h"

#include <cmath>
#include <utility>

namespace nebula {

uint32_t hashMix(uint32_t h)
{
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

uint32_t deriveSeed(uint32_t seed, uint32_t stream)
{
    return hashMix(hashMix(seed ^ 0x9e3779b9u) + stream * 0x632be5abu);
}

namespace {

// Quintic fade 6t^5 - 15t^4 + 10t^3: C2, so warped and summed noise shows no lattice creases.
inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

inline float lerp(float a, float b, float t) { return a + t * (b - a); }

// Perlin's 12 cube-edge gradients, four repeated to make 16. A table lookup instead of his
// branches: those are unpredictable and cost more than the whole dot product.
const float kGradients[16][3] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {0, -1, 1}, {-1, 1, 0}, {0, -1, -1}};

// floor() without a libm call (baseline x86-64 has no SSE4.1 round instruction).
inline float floorFast(float a)
{
    const float t = float(int32_t(a));
    return t > a ? t - 1.0f : t;
}

// A rotation (orthonormal, det +1) applied between octaves so their lattices never align.
inline glm::vec3 rotateOctave(const glm::vec3& p)
{
    return glm::vec3(0.00f * p.x + 0.80f * p.y + 0.60f * p.z,
                     -0.80f * p.x + 0.36f * p.y - 0.48f * p.z,
                     -0.60f * p.x - 0.48f * p.y + 0.64f * p.z);
}

// Mean of (1 - |n|)^2 over space for this noise: what a band-limited ridged octave fades to,
// so dropping fine octaves leaves a coarse grid's average unchanged.
constexpr float kRidgeMean = 0.63f;

}  // namespace

GradientNoise::GradientNoise(uint32_t seed)
{
    // Fisher-Yates driven by the hash: the same permutation on every machine.
    for (int i = 0; i < 256; ++i) _perm[i] = uint8_t(i);
    for (uint32_t i = 255; i > 0; --i) {
        const uint32_t j = hashMix(seed + i * 0x9e3779b9u) % (i + 1u);
        std::swap(_perm[i], _perm[j]);
    }
    for (int i = 0; i < 256; ++i) {
        _perm[256 + i] = _perm[i];
        _gradients[i] = uint16_t(hashMix(seed ^ (0x85ebca6bu + uint32_t(i) * 0xc2b2ae35u)));
    }
}

template <int C>
void GradientNoise::sample(const glm::vec3& p, float* out) const
{
    const float fx = floorFast(p.x), fy = floorFast(p.y), fz = floorFast(p.z);
    const float x = p.x - fx, y = p.y - fy, z = p.z - fz;
    // Unsigned wrap-around then masking: negative cells tile like positive ones.
    const uint32_t X = uint32_t(int32_t(fx)) & 255u, Y = uint32_t(int32_t(fy)) & 255u,
                   Z = uint32_t(int32_t(fz)) & 255u;
    // Perlin's nested lookup, perm[perm[perm[x] + y] + z], shared by the eight corners.
    const uint32_t A = _perm[X] + Y, B = _perm[X + 1] + Y;
    const uint32_t corner[8] = {_perm[_perm[A] + Z],         _perm[_perm[B] + Z],
                                _perm[_perm[A + 1] + Z],     _perm[_perm[B + 1] + Z],
                                _perm[_perm[A] + Z + 1],     _perm[_perm[B] + Z + 1],
                                _perm[_perm[A + 1] + Z + 1], _perm[_perm[B + 1] + Z + 1]};
    float dots[C][8];
    for (int k = 0; k < 8; ++k) {
        const float ox = x - float(k & 1), oy = y - float((k >> 1) & 1), oz = z - float(k >> 2);
        const uint32_t g = _gradients[corner[k]];
        for (int c = 0; c < C; ++c) {
            const float* v = kGradients[(g >> (4 * c)) & 15u];
            dots[c][k] = v[0] * ox + v[1] * oy + v[2] * oz;
        }
    }
    const float u = fade(x), v = fade(y), w = fade(z);
    for (int c = 0; c < C; ++c) {
        const float* d = dots[c];
        const float y0 = lerp(lerp(d[0], d[1], u), lerp(d[2], d[3], u), v);
        const float y1 = lerp(lerp(d[4], d[5], u), lerp(d[6], d[7], u), v);
        out[c] = lerp(y0, y1, w);
    }
}

float GradientNoise::operator()(const glm::vec3& p) const
{
    float out[1];
    sample<1>(p, out);
    return out[0];
}

glm::vec2 GradientNoise::sample2(const glm::vec3& p) const
{
    float out[2];
    sample<2>(p, out);
    return {out[0], out[1]};
}

glm::vec3 GradientNoise::sample3(const glm::vec3& p) const
{
    float out[3];
    sample<3>(p, out);
    return {out[0], out[1], out[2]};
}

Fbm::Fbm(uint32_t seed, const FbmSettings& settings) : _settings(settings)
{
    float amplitude = 1.0f, frequency = settings.frequency, sum = 0.0f;
    for (int o = 0; o < settings.octaves; ++o) {
        // Band limit: full weight up to half of maxFrequency, none at or above it.
        float band = 1.0f;
        if (settings.maxFrequency > 0.0f) {
            band = float(1.0 -
                         smoothstep(0.5 * settings.maxFrequency, settings.maxFrequency, frequency));
        }
        _octaves.emplace_back(deriveSeed(seed, uint32_t(o)));
        _weights.push_back(amplitude * band);
        sum += amplitude;
        amplitude *= settings.gain;
        frequency *= settings.lacunarity;
    }
    _norm = sum > 0.0f ? 1.0f / sum : 0.0f;
}

template <class Visit>
void Fbm::forEachOctave(const glm::vec3& p, Visit visit) const
{
    glm::vec3 q = p * _settings.frequency;
    const float amplitudeRatio = _settings.gain;
    float amplitude = 1.0f;
    for (size_t o = 0; o < _octaves.size(); ++o) {
        visit(_octaves[o], q, amplitude, _weights[o]);
        amplitude *= amplitudeRatio;
        q = rotateOctave(q) * _settings.lacunarity;
    }
}

float Fbm::operator()(const glm::vec3& p) const
{
    float sum = 0.0f;
    forEachOctave(p, [&](const GradientNoise& n, const glm::vec3& q, float, float weight) {
        if (weight > 0.0f) sum += weight * n(q);
    });
    return sum * _norm;
}

glm::vec3 Fbm::sample3(const glm::vec3& p) const
{
    glm::vec3 sum(0.0f);
    forEachOctave(p, [&](const GradientNoise& n, const glm::vec3& q, float, float weight) {
        if (weight > 0.0f) sum += weight * n.sample3(q);
    });
    return sum * _norm;
}

FbmRidged Fbm::sampleRidged(const glm::vec3& p) const
{
    float sumF = 0.0f, sumR = 0.0f;
    forEachOctave(p,
                  [&](const GradientNoise& n, const glm::vec3& q, float amplitude, float weight) {
                      float ridge = kRidgeMean;
                      if (weight > 0.0f) {
                          const glm::vec2 v = n.sample2(q);
                          const float r = 1.0f - std::fabs(v.y);
                          sumF += weight * v.x;
                          ridge = lerp(kRidgeMean, r * r, weight / amplitude);
                      }
                      sumR += amplitude * ridge;
                  });
    const float ridged = sumR * _norm;
    return {sumF * _norm, ridged < 0.0f ? 0.0f : (ridged > 1.0f ? 1.0f : ridged)};
}

double expDeterministic(double x)
{
    if (x < -700.0) return 0.0;
    if (x > 700.0) x = 700.0;
    // exp(x) = 2^n exp(r) with |r| <= ln2/2; 14 Taylor terms of exp(r) leave < 1e-17, ldexp
    // is exact, and the reduction's error is n * 1e-17.
    const double ln2 = 0.6931471805599453;
    const double n = std::floor(x / ln2 + 0.5);
    const double r = x - n * ln2;
    double term = 1.0, sum = 1.0;
    for (int k = 1; k <= 13; ++k) {
        term *= r / k;
        sum += term;
    }
    return std::ldexp(sum, int(n));
}

}  // namespace nebula
