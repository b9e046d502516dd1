#include "physics/extinction.h"

#include <algorithm>
#include <cmath>

namespace nebula {

namespace {

// Horner evaluation of c[0] + c[1] y + ... + c[n-1] y^(n-1).
template <size_t N>
double poly(const double (&c)[N], double y)
{
    double r = 0.0;
    for (size_t i = N; i-- > 0;) r = r * y + c[i];
    return r;
}

struct AB {
    double a, b;
};

AB ccmOpticalNir(double x, ExtinctionLaw law)
{
    const double y = x - 1.82;
    if (law == ExtinctionLaw::ODonnell94) {
        // O'Donnell 1994 eq. 2 (optical, 1.1 <= x <= 3.3).
        static constexpr double a[] = {1.0,    0.104,  -0.609, 0.701, 1.137,
                                       -1.718, -0.827, 1.647,  -0.505};
        static constexpr double b[] = {0.0,    1.952, 2.908,   -3.989, -7.985,
                                       11.102, 5.491, -10.805, 3.347};
        return {poly(a, y), poly(b, y)};
    }
    // CCM 1989 eq. 3.
    static constexpr double a[] = {1.0,     0.17699, -0.50447, -0.02427,
                                   0.72085, 0.01979, -0.77530, 0.32999};
    static constexpr double b[] = {0.0,      1.41338,  2.28305, 1.07233,
                                   -5.38434, -0.62251, 5.30260, -2.09002};
    return {poly(a, y), poly(b, y)};
}

}  // namespace

double A_lambda_over_A_V(double wavelengthNm, double R_V, ExtinctionLaw law)
{
    const double x = std::clamp(1000.0 / wavelengthNm, 0.3, 10.0);  // um^-1
    AB ab{};
    if (x < 1.1) {
        // CCM 1989 eq. 2 (infrared).
        const double p = std::pow(x, 1.61);
        ab = {0.574 * p, -0.527 * p};
    } else if (x <= 3.3) {
        ab = ccmOpticalNir(x, law);
    } else if (x < 8.0) {
        // CCM 1989 eq. 4 (ultraviolet), with the far-UV curvature terms above x = 5.9.
        double fa = 0.0, fb = 0.0;
        if (x >= 5.9) {
            const double d = x - 5.9;
            fa = -0.04473 * d * d - 0.009779 * d * d * d;
            fb = 0.2130 * d * d + 0.1207 * d * d * d;
        }
        ab.a = 1.752 - 0.316 * x - 0.104 / ((x - 4.67) * (x - 4.67) + 0.341) + fa;
        ab.b = -3.090 + 1.825 * x + 1.206 / ((x - 4.62) * (x - 4.62) + 0.263) + fb;
    } else {
        // CCM 1989 eq. 5 (far ultraviolet).
        const double d = x - 8.0;
        ab.a = -1.073 - 0.628 * d + 0.137 * d * d - 0.070 * d * d * d;
        ab.b = 13.670 + 4.257 * d - 0.420 * d * d + 0.374 * d * d * d;
    }
    return ab.a + ab.b / R_V;  // CCM 1989 eq. 1
}

std::vector<double> relativeExtinction(const std::vector<Band>& bands, double R_V,
                                       ExtinctionLaw law)
{
    std::vector<double> r;
    r.reserve(bands.size());
    for (const Band& band : bands) r.push_back(A_lambda_over_A_V(band.wavelengthNm, R_V, law));
    return r;
}

glm::dvec3 relativeExtinctionRgb(double R_V, ExtinctionLaw law)
{
    glm::dvec3 r;
    for (int c = 0; c < 3; ++c) r[c] = A_lambda_over_A_V(kRgbBands[c].wavelengthNm, R_V, law);
    return r;
}

double tau_opt(double tau_sct, double albedo) { return tau_sct / clampAlbedo(albedo); }

}  // namespace nebula
