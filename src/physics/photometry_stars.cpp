#include "physics/photometry_stars.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <limits>
#include <vector>

namespace nebula {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Planck's law up to a constant factor: B(lambda, T) ~ lambda^-5 / (exp(hc / (lambda k T)) - 1).
// The factor 2hc^2 cancels in the Y = 1 normalisation. hc/k = 1.438776877e-2 m K (CODATA 2018).
double planckShape(double lambdaNm, double temperatureK)
{
    constexpr double kSecondRadiationConstantNmK = 1.438776877e7;  // hc/k in nm K
    const double x = kSecondRadiationConstantNmK / (lambdaNm * temperatureK);
    const double lambdaUm = lambdaNm * 1e-3;  // micrometres keep lambda^-5 near 1
    // expm1 keeps precision for hot stars, where x is small and exp(x) - 1 cancels.
    return 1.0 / (std::pow(lambdaUm, 5.0) * std::expm1(x));
}

// Piecewise Gaussian of Wyman, Sloan & Shirley 2013, eq. 1: different widths either side.
double lobe(double x, double mu, double sigmaBelow, double sigmaAbove)
{
    const double t = (x - mu) / (x < mu ? sigmaBelow : sigmaAbove);
    return std::exp(-0.5 * t * t);
}

// CIE 1931 2-degree colour-matching functions, multi-lobe fit (WSS 2013 eqs. 2-4).
glm::dvec3 cieCmf(double lambdaNm)
{
    const double x = 1.056 * lobe(lambdaNm, 599.8, 37.9, 31.0) +
                     0.362 * lobe(lambdaNm, 442.0, 16.0, 26.7) -
                     0.065 * lobe(lambdaNm, 501.1, 20.4, 26.2);
    const double y =
        0.821 * lobe(lambdaNm, 568.8, 46.9, 40.5) + 0.286 * lobe(lambdaNm, 530.9, 16.3, 31.1);
    const double z =
        1.217 * lobe(lambdaNm, 437.0, 11.8, 36.0) + 0.681 * lobe(lambdaNm, 459.0, 26.0, 13.8);
    return {x, y, z};
}

// XYZ -> linear sRGB, IEC 61966-2-1:1999 (D65 white).
glm::dvec3 xyzToLinearSrgb(const glm::dvec3& xyz)
{
    return {3.2406 * xyz.x - 1.5372 * xyz.y - 0.4986 * xyz.z,
            -0.9689 * xyz.x + 1.8758 * xyz.y + 0.0415 * xyz.z,
            0.0557 * xyz.x - 0.2040 * xyz.y + 1.0570 * xyz.z};
}

double srgbLuminance(const glm::dvec3& rgb)
{
    return 0.2126 * rgb.r + 0.7152 * rgb.g + 0.0722 * rgb.b;
}

}  // namespace

double fluxRatioFromMagnitude(double magnitude) { return std::pow(10.0, -0.4 * magnitude); }

double magnitudeFromFluxRatio(double fluxRatio)
{
    if (fluxRatio <= 0.0) return std::numeric_limits<double>::infinity();
    return -2.5 * std::log10(fluxRatio);
}

double distanceModulus(double distancePc)
{
    if (!(distancePc > 0.0)) return kNaN;
    return 5.0 * std::log10(distancePc) - 5.0;
}

double absoluteMagnitudeFromParallax(double apparentMagnitude, double parallaxMas)
{
    if (!std::isfinite(parallaxMas) || parallaxMas <= 0.0) return kNaN;
    return apparentMagnitude + 5.0 + 5.0 * std::log10(parallaxMas * 1e-3);
}

double apparentMagnitudeAt(double absoluteMagnitude, double distancePc)
{
    return absoluteMagnitude + distanceModulus(distancePc);
}

double temperatureFromBv(double bMinusV)
{
    if (std::isnan(bMinusV)) return kNaN;
    const double bv = std::clamp(bMinusV, kBvMin, kBvMax);
    // Ballesteros 2012, EPL 97, 34008, eq. 14.
    return 4600.0 * (1.0 / (0.92 * bv + 1.7) + 1.0 / (0.92 * bv + 0.62));
}

glm::dvec3 blackbodyXyz(double temperatureK)
{
    if (std::isnan(temperatureK)) return glm::dvec3(kNaN);
    const double t = std::clamp(temperatureK, kBlackbodyMinK, kBlackbodyMaxK);
    glm::dvec3 xyz(0.0);
    // 1 nm steps over 360-830 nm, the CIE tabulation range; the integrand is smooth, so the
    // rectangle rule's error is far below what the CMF fit itself carries (~1 %).
    for (int lambda = 360; lambda <= 830; ++lambda) {
        xyz += planckShape(lambda, t) * cieCmf(lambda);
    }
    return xyz / xyz.y;
}

glm::dvec3 blackbodyLinearSrgb(double temperatureK)
{
    const glm::dvec3 xyz = blackbodyXyz(temperatureK);
    if (std::isnan(xyz.x)) return xyz;
    const glm::dvec3 rgb = glm::max(xyzToLinearSrgb(xyz), glm::dvec3(0.0));
    return rgb / srgbLuminance(rgb);
}

glm::dvec3 starColourFromBv(double bMinusV)
{
    const double bv = std::isnan(bMinusV) ? kDefaultStarBv : bMinusV;
    return blackbodyLinearSrgb(temperatureFromBv(bv));
}

namespace {

// Tabulated every kStep of B-V and interpolated linearly: the colour is smooth in B-V except where
// the gamut clip bends it.
class StarColourTable {
public:
    static constexpr double kStep = 1.0 / 2048.0;
    StarColourTable()
    {
        const int n = int(std::ceil((kBvMax - kBvMin) / kStep));
        _colours.resize(size_t(n) + 1);
        for (int k = 0; k <= n; ++k)
            _colours[size_t(k)] = starColourFromBv(std::min(kBvMin + k * kStep, kBvMax));
        _default = starColourFromBv(kDefaultStarBv);
    }
    glm::dvec3 operator()(double bv) const
    {
        if (std::isnan(bv)) return _default;
        const double x = (std::clamp(bv, kBvMin, kBvMax) - kBvMin) / kStep;
        const size_t k = std::min(size_t(x), _colours.size() - 2);
        const double f = std::min(x - double(k), 1.0);
        return _colours[k] + (_colours[k + 1] - _colours[k]) * f;
    }

private:
    std::vector<glm::dvec3> _colours;
    glm::dvec3 _default{1.0};
};

}  // namespace

glm::dvec3 tabulatedStarColourFromBv(double bMinusV)
{
    static const StarColourTable table;  // immutable once made (thread-safe initialisation)
    return table(bMinusV);
}

}  // namespace nebula
