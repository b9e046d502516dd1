#pragma once
// Interstellar extinction per wavelength band (thesis 2.5.1 and 2.5.4; Cardelli, Clayton &
// Mathis 1989, ApJ 345, 245 "CCM"; O'Donnell 1994, ApJ 422, 158).
//
// Conventions (DESIGN "Physics conventions"):
//   sigma_sct = sigmaSctScale * density            scattering coefficient, V band, per cube edge
//   tau_sct   = integral of sigma_sct ds           scattering depth
//   tau_opt   = tau_sct / a                        optical (extinction) depth, a = albedo
//   tau_b     = tau_V * A_b / A_V                  per band b; a and g do not vary with band,
//                                                  so scattering and extinction scale alike.
//
// Bands. Each band is represented by one effective wavelength. We use the Johnson effective
// wavelengths B = 0.44 um and R = 0.70 um, and for V the wavelength at which CCM is normalised,
// x = 1/lambda = 1.82 um^-1 (lambda = 549.45 nm, where a(x) = 1 and b(x) = 0, so A_V/A_V = 1
// exactly for every R_V). With the CCM 1989 optical polynomial and R_V = 3.1 these give
//   A_B/A_V = 1.3245   (target 1.324, +0.04 %)
//   A_R/A_V = 0.7502   (target 0.748, +0.29 %)
// the ratios DESIGN and the thesis (via Magnor et al. 2005) quote; the targets are exactly met
// at 440.14 nm and 701.40 nm. The Bessell/Cousins effective wavelengths (B 445, V 551, R 658 nm)
// give 1.310 and 0.818 instead (R is then Cousins R, not Johnson R) and miss the targets by
// 1 % and 9 %, so they are not used. O'Donnell 1994 at our wavelengths gives 1.3222 (-0.1 %)
// and 0.7538 (+0.8 %, outside 0.5 %), so CCM 1989 is the default law and O'Donnell an option.
//
// Render mapping: the RGB channels of every illumination and image are the bands
//   red channel -> R band (700 nm), green channel -> V band (549.45 nm), blue -> B band (440 nm).

#include <array>
#include <glm/vec3.hpp>
#include <vector>

namespace nebula {

struct Band {
    const char* name;
    double wavelengthNm;  // effective wavelength representing the whole band
};

constexpr Band kBandB{"B", 440.0};
constexpr Band kBandV{"V", 1000.0 / 1.82};  // CCM normalisation point, 549.45 nm
constexpr Band kBandR{"R", 700.0};

// Bands in render order: index 0 = red channel, 1 = green, 2 = blue.
constexpr std::array<Band, 3> kRgbBands{kBandR, kBandV, kBandB};

enum class ExtinctionLaw {
    CCM89,       // Cardelli, Clayton & Mathis 1989, eqs. 2-5 (all four ranges)
    ODonnell94,  // CCM with O'Donnell 1994 eq. 2 replacing the optical/NIR polynomial
};

constexpr double kDefaultR_V = 3.1;  // diffuse interstellar medium (CCM 1989)

// A_lambda / A_V(R_V) = a(x) + b(x) / R_V, x = 1 / lambda in um^-1 (CCM 1989 eq. 1).
// Defined for 0.3 <= x <= 10 um^-1 (lambda 100 nm .. 3.33 um); x is clamped to that range.
double A_lambda_over_A_V(double wavelengthNm, double R_V = kDefaultR_V,
                         ExtinctionLaw law = ExtinctionLaw::CCM89);

// A_b / A_V for each band (thesis 2.5.4: "relative extinction").
std::vector<double> relativeExtinction(const std::vector<Band>& bands, double R_V = kDefaultR_V,
                                       ExtinctionLaw law = ExtinctionLaw::CCM89);

// The same for kRgbBands, in render order (R band, V band, B band).
glm::dvec3 relativeExtinctionRgb(double R_V = kDefaultR_V,
                                 ExtinctionLaw law = ExtinctionLaw::CCM89);

// Albedo is clamped to [kMinAlbedo, 1]: at a = 0 the medium absorbs and never scatters, and
// tau_opt = tau_sct / a is 0 / 0; the clamp keeps tau_opt finite for tau_sct finite.
constexpr double kMinAlbedo = 1e-6;
// The clamp every optics entry point applies (as std::clamp: a NaN stays NaN).
constexpr double clampAlbedo(double albedo)
{
    return albedo < kMinAlbedo ? kMinAlbedo : 1.0 < albedo ? 1.0 : albedo;
}

// Optical depth from scattering depth: tau_opt = tau_sct / a (thesis 2.5.1, below eq. 2.6).
double tau_opt(double tau_sct, double albedo);

// Scattering coefficient proportional to density (thesis 2.5.1): sigma_sct = scale * rho, in
// units of 1 / (cube edge) when scale is the scattering depth of one cube edge at density 1.
inline double sigma_sct(double density, double sigmaSctScale) { return sigmaSctScale * density; }

}  // namespace nebula
