#include "physics/phase.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "physics/constants.h"

namespace nebula {

namespace {

double clampG(double g) { return std::clamp(g, -kMaxAbsG, kMaxAbsG); }
double clampCos(double c) { return std::clamp(c, -1.0, 1.0); }

// 1 + g^2 - 2 g mu as a sum of non-negative terms (no cancellation at its minimum).
double hgDenominator(double mu, double g)
{
    return g >= 0.0 ? (1.0 - g) * (1.0 - g) + 2.0 * g * (1.0 - mu)
                    : (1.0 + g) * (1.0 + g) - 2.0 * g * (1.0 + mu);
}

}  // namespace

double henyeyGreenstein(double cosTheta, double g)
{
    // Henyey & Greenstein 1941; thesis eq. 2.7 divided by 2 pi (sphere normalisation).
    g = clampG(g);
    const double mu = clampCos(cosTheta);
    const double d2 = hgDenominator(mu, g);  // >= (1 - |g|)^2 >= 1e-12
    return (1.0 - g) * (1.0 + g) / (4.0 * kPi * d2 * std::sqrt(d2));
}

double henyeyGreensteinCdf(double cosTheta, double g)
{
    g = clampG(g);
    const double mu = clampCos(cosTheta);
    const double d = std::sqrt(hgDenominator(mu, g));
    return std::clamp((1.0 - g) * (1.0 + mu) / (d * (1.0 + g + d)), 0.0, 1.0);
}

double sampleHenyeyGreenstein(double u, double g)
{
    g = clampG(g);
    u = std::clamp(u, 0.0, 1.0);
    // Inverse of henyeyGreensteinCdf: F = u  <=>  d = (1 - g^2) / (1 - g + 2 g u).
    const double d = (1.0 - g) * (1.0 + g) / (1.0 - g + 2.0 * g * u);
    const double onePlusMu = u * d * (1.0 + g + d) / (1.0 - g);
    return clampCos(onePlusMu - 1.0);
}

double rayleigh(double cosTheta)
{
    const double mu = clampCos(cosTheta);
    return 3.0 / (16.0 * kPi) * (1.0 + mu * mu);
}

glm::dvec3 deflect(const glm::dvec3& d, double mu, double phi)
{
    const double sign = std::copysign(1.0, d.z);
    const double a = -1.0 / (sign + d.z);
    const double b = d.x * d.y * a;
    const glm::dvec3 t(1.0 + sign * d.x * d.x * a, sign * b, -sign * d.x);
    const glm::dvec3 u(b, sign + d.y * d.y * a, -d.y);
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    return glm::normalize(sinTheta * (std::cos(phi) * t + std::sin(phi) * u) + mu * d);
}

}  // namespace nebula
