#pragma once
// The physics of an HII region around a young massive star in a uniform cloud, as small free
// functions named with the textbook's symbols, in physical units (cm, s, pc, Myr, km/s). The
// time-evolving generator (HiiRegionGenerator.h) applies them ray by ray to a turbulent cloud.
//
//   (H1) Stromgren radius: ionisations balance case-B recombinations in a uniform sphere,
//        Q = (4 pi / 3) R_S^3 n0^2 alpha_B  =>  R_S = (3 Q / (4 pi n0^2 alpha_B))^(1/3)
//        (Stromgren 1939; Osterbrock & Ferland 2006, sec. 2.3). alpha_B = 2.6e-13 cm^3 s^-1,
//        case B at T = 10^4 K (Osterbrock & Ferland 2006, table 2.1: 2.59e-13).
//   (H2) Spitzer expansion of the D-type front driven by the ionised gas's pressure,
//        R(t) = R_S (1 + 7 c_s t / (4 R_S))^(4/7)
//        (Spitzer 1978, Physical Processes in the Interstellar Medium, sec. 12.2; the
//        reference solution of the StarBench D-type test, Bisbas et al. 2015, MNRAS 453, 1324).
//   (H3) Its speed, dR/dt = c_s (R_S / R)^(3/4): (H2) differentiated.
//   (H4) Density of the ionised gas: the same Q balances recombinations in the larger sphere,
//        Q = (4 pi / 3) R^3 n_i^2 alpha_B  =>  n_i = n0 (R_S / R)^(3/2).
//   (H5) Swept-up mass: what (H4) leaves out of the cloud's mass inside R,
//        M_shell = (4 pi / 3) n0 R^3 (1 - (R_S / R)^(3/2))   (in particles, times m_H mu).
//   (H6) Shell thickness from pressure balance across the front: the shell's gas at the
//        ionised gas's pressure, n_sh c_n^2 = n_i c_s^2 (c_s, c_n isothermal sound speeds of
//        the ionised and of the shocked neutral gas), and M_shell = 4 pi R^2 Delta n_sh:
//        Delta = R (1 - (R_S/R)^(3/2)) c_n^2 / (3 (R_S/R)^(3/2) c_s^2).
//   (H7) Log-normal density of isothermal supersonic turbulence: s = ln(n / n0) is normal with
//        variance sigma_s^2 = ln(1 + b^2 M^2), M the sonic Mach number, b ~ 1/3 (solenoidal)
//        .. 1 (compressive) driving (Padoan, Nordlund & Jones 1997; Federrath, Klessen &
//        Schmidt 2008), mean -sigma_s^2 / 2 so that <n> = n0.
//
// Powers and logarithms go through DeterministicMath.h, so the generator's bits do not depend
// on the C library.

#include "physics/constants.h"

namespace nebula {
namespace hii {

constexpr double kAlphaB = 2.6e-13;                  // cm^3 s^-1, case B, 10^4 K
constexpr double kParsecCm = 3.0856775814913673e18;  // IAU 2015
constexpr double kMyrS = 3.15576e13;                 // one million Julian years
constexpr double kKmS = 1.0e5;                       // cm s^-1
using nebula::kPi;

// (H1) R_S in pc for Q ionising photons per second and hydrogen density n0 (cm^-3).
double stromgrenRadiusPc(double Q, double n0, double alphaB = kAlphaB);

// (H2) The front's radius in pc at tMyr after the star switched on (t < 0 reads as 0).
double spitzerRadiusPc(double stromgrenPc, double soundSpeedKms, double tMyr);

// (H3) The front's speed in km/s at radius R (pc).
double spitzerSpeedKms(double stromgrenPc, double radiusPc, double soundSpeedKms);

// (H4) n_i / n0 at front radius R: (R_S / R)^(3/2), 1 at R <= R_S.
double ionizedDensityRatio(double stromgrenPc, double radiusPc);

// (H5) Swept-up particles as a fraction of the cloud's particles inside R: 1 - (R_S / R)^(3/2).
double sweptMassFraction(double stromgrenPc, double radiusPc);

// (H6) Shell thickness as a fraction of R, for sound speeds c_n (shell) and c_s (ionised gas).
double shellThicknessFraction(double stromgrenPc, double radiusPc, double shellSoundSpeedKms,
                              double soundSpeedKms);

// (H7) sigma_s of ln(n / n0) for Mach number M and driving parameter b.
double lognormalSigma(double mach, double b);

// Seconds a sound wave at c_s (km/s) takes across R_S (pc): the time unit of (H2).
double soundCrossingTimeMyr(double stromgrenPc, double soundSpeedKms);

}  // namespace hii
}  // namespace nebula
