#include "physics/compositing.h"

#include <cmath>

namespace nebula {

double segmentEscapeFraction(double x)
{
    // Below 1e-4 the series' first dropped term (x^3/24) is < 5e-14 relative, and it avoids
    // the 0/0 at x = 0. Above, expm1 keeps 1 - e^-x accurate without cancellation.
    if (std::abs(x) < 1e-4) return 1.0 - x / 2.0 + x * x / 6.0;
    return -std::expm1(-x) / x;
}

void RadianceAccumulator::addSegment(const glm::dvec3& source, const glm::dvec3& sigma,
                                     double length)
{
    for (int b = 0; b < 3; ++b) {
        const double tau = sigma[b] * length;
        // Exact solution of eq. 2.1 over a constant segment; this is eq. 2.2 with
        // alpha_src = 1 - e^-tau and C_src = j / sigma, kept finite as sigma -> 0.
        radiance[b] += transmittance[b] * source[b] * length * segmentEscapeFraction(tau);
        transmittance[b] *= std::exp(-tau);  // eq. 2.3 written for T = 1 - alpha_out
    }
}

bool RadianceAccumulator::opaque(double threshold) const
{
    return transmittance.r < threshold && transmittance.g < threshold &&
           transmittance.b < threshold;
}

uint32_t pcgHash(uint32_t v)
{
    // Jarzynski & Olano 2020, "Hash Functions for GPU Rendering", pcg; uint32 wraps as in GLSL.
    const uint32_t state = v * 747796405u + 2891336453u;
    const uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

double pixelJitter(uint32_t x, uint32_t y, uint32_t seed)
{
    // Nested hashing decorrelates neighbouring pixels and seeds. Only the top 24 bits are kept,
    // as in shaders/common/jitter.glsl, where a float holds no more: the two agree exactly.
    return (pcgHash(x + pcgHash(y + pcgHash(seed))) >> 8) / 16777216.0;
}

}  // namespace nebula
