#include "physics/photometry.h"

#include <cmath>

namespace nebula {

double B_lambda(double wavelengthM, double temperatureK)
{
    if (!(temperatureK > 0.0) || !(wavelengthM > 0.0)) return 0.0;
    const double x = kPlanckH * kSpeedOfLight / (wavelengthM * kBoltzmannK * temperatureK);
    // exp overflows past x ~ 709; B_lambda is below 1e-290 of its peak there anyway.
    if (x > 700.0) return 0.0;
    const double l5 = std::pow(wavelengthM, 5);
    return 2.0 * kPlanckH * kSpeedOfLight * kSpeedOfLight / (l5 * std::expm1(x));
}

namespace {

// B_lambda(lambda) / B_lambda(reference) at temperature T.
double planckRatio(double wavelengthNm, double referenceNm, double temperatureK)
{
    if (!(temperatureK > 0.0)) return 0.0;
    const double hcOverK = kPlanckH * kSpeedOfLight / kBoltzmannK;  // m K
    const double x = hcOverK / (wavelengthNm * 1e-9 * temperatureK);
    const double xRef = hcOverK / (referenceNm * 1e-9 * temperatureK);
    const double lambdaRatio5 = std::pow(referenceNm / wavelengthNm, 5);
    // expm1(xRef) / expm1(x) = exp(xRef - x) (1 - exp(-xRef)) / (1 - exp(-x)): no overflow.
    if (x > 50.0 || xRef > 50.0)
        return lambdaRatio5 * std::exp(xRef - x) * (-std::expm1(-xRef)) / (-std::expm1(-x));
    return lambdaRatio5 * std::expm1(xRef) / std::expm1(x);
}

}  // namespace

std::vector<double> starColour(const std::vector<Band>& bands, double temperatureK)
{
    std::vector<double> c;
    c.reserve(bands.size());
    for (const Band& b : bands)
        c.push_back(planckRatio(b.wavelengthNm, kBandV.wavelengthNm, temperatureK));
    return c;
}

glm::dvec3 starColourRgb(double temperatureK)
{
    glm::dvec3 c;
    for (int i = 0; i < 3; ++i)
        c[i] = planckRatio(kRgbBands[i].wavelengthNm, kBandV.wavelengthNm, temperatureK);
    return c;
}

std::vector<double> starSpectrum(const std::vector<Band>& bands, double temperatureK,
                                 double luminosity)
{
    std::vector<double> s = starColour(bands, temperatureK);
    for (double& v : s) v *= luminosity;
    return s;
}

glm::dvec3 starSpectrumRgb(double temperatureK, double luminosity)
{
    return luminosity * starColourRgb(temperatureK);
}

}  // namespace nebula
