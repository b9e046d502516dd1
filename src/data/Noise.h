#pragma once
// Deterministic procedural noise for the nebula generator: integer hashing only, no
// std::rand, no <random> distributions and no libm transcendentals (their last bits differ
// between standard libraries), so a seed gives the same volume on every machine.

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace nebula {

// A well-mixed 32-bit hash (the "lowbias32" finaliser: every input bit flips ~half the output).
uint32_t hashMix(uint32_t value);
// An independent seed for stream `stream` of a user seed, e.g. one per noise field or octave.
uint32_t deriveSeed(uint32_t seed, uint32_t stream);

// Perlin's improved gradient noise (2002): a seeded permutation picks one of 12 edge gradients
// per lattice corner, quintic fade. Roughly in [-1, 1] (rms ~0.27), zero on the integer
// lattice, period 256 cells. Up to three channels with independent gradients share one
// lattice lookup, for 1.2x / 1.5x the cost of one channel instead of 2x / 3x.
class GradientNoise {
public:
    explicit GradientNoise(uint32_t seed);
    float operator()(const glm::vec3& p) const;
    glm::vec2 sample2(const glm::vec3& p) const;
    glm::vec3 sample3(const glm::vec3& p) const;

private:
    template <int C>
    void sample(const glm::vec3& p, float* out) const;

    uint8_t _perm[512];        // a permutation of 0..255, twice, so lookups need no masking
    uint16_t _gradients[256];  // per corner hash: one 4-bit gradient index for each channel
};

struct FbmSettings {
    int octaves = 6;
    float frequency = 1.0f;   // cycles per unit at the first octave
    float lacunarity = 2.0f;  // frequency ratio between octaves
    float gain = 0.5f;        // amplitude ratio between octaves
    // Octaves above this frequency (cycles per unit) fade out, so a grid of n voxels per unit
    // passes no more than n/2 and does not alias; the sum keeps the normalisation of all
    // octaves so coarse and fine grids describe the same field. <= 0 disables the limit.
    float maxFrequency = 0.0f;
};

struct FbmRidged {
    float fbm;
    float ridged;
};

// Fractal Brownian motion: octaves of gradient noise, each rotated (to hide the lattice axes)
// and independently seeded, normalised by the summed amplitudes: rms ~0.17 for gain 0.5.
class Fbm {
public:
    Fbm(uint32_t seed, const FbmSettings& settings);
    float operator()(const glm::vec3& p) const;
    glm::vec3 sample3(const glm::vec3& p) const;
    // Plain fBm (channel 0) and, from the same lattice lookups, ridged fBm (channel 1): the
    // normalised sum of (1 - |n|)^2 per octave, in [0, 1] with mean ~0.63, whose thin maxima
    // (sheets where the noise crosses zero) read as filaments.
    FbmRidged sampleRidged(const glm::vec3& p) const;

private:
    template <class Visit>
    void forEachOctave(const glm::vec3& p, Visit visit) const;

    FbmSettings _settings;
    std::vector<GradientNoise> _octaves;
    std::vector<float> _weights;  // amplitude times band-limit weight, per octave
    float _norm = 1.0f;           // 1 / sum of all amplitudes
};

// exp(x) from + - * / and ldexp only (correctly rounded operations), relative error < 1e-13
// for |x| < 700: identical on every IEEE machine, unlike std::exp.
double expDeterministic(double x);

// Hermite smoothstep: 0 below edge0, 1 above edge1, C1 in between.
inline double smoothstep(double edge0, double edge1, double x)
{
    double t = (x - edge0) / (edge1 - edge0);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return t * t * (3.0 - 2.0 * t);
}

}  // namespace nebula
