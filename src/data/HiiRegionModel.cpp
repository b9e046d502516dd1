#include "data/HiiRegionModel.h"

#include <cmath>

#include "data/DeterministicMath.h"

namespace nebula {
namespace hii {

double stromgrenRadiusPc(double Q, double n0, double alphaB)
{
    // (H1)
    const double r3 = 3.0 * Q / (4.0 * kPi * n0 * n0 * alphaB);
    return powDeterministic(r3, 1.0 / 3.0) / kParsecCm;
}

double spitzerRadiusPc(double stromgrenPc, double soundSpeedKms, double tMyr)
{
    // (H2), in cgs so the units cannot mix.
    const double t = (tMyr > 0.0 ? tMyr : 0.0) * kMyrS;
    const double rs = stromgrenPc * kParsecCm, cs = soundSpeedKms * kKmS;
    return stromgrenPc * powDeterministic(1.0 + 7.0 * cs * t / (4.0 * rs), 4.0 / 7.0);
}

double spitzerSpeedKms(double stromgrenPc, double radiusPc, double soundSpeedKms)
{
    // (H3)
    if (radiusPc <= stromgrenPc) return soundSpeedKms;
    return soundSpeedKms * powDeterministic(stromgrenPc / radiusPc, 0.75);
}

double ionizedDensityRatio(double stromgrenPc, double radiusPc)
{
    // (H4)
    if (radiusPc <= stromgrenPc) return 1.0;
    const double x = stromgrenPc / radiusPc;
    return x * std::sqrt(x);  // x^(3/2); sqrt is correctly rounded, no libm pow needed
}

double sweptMassFraction(double stromgrenPc, double radiusPc)
{
    // (H5)
    return 1.0 - ionizedDensityRatio(stromgrenPc, radiusPc);
}

double shellThicknessFraction(double stromgrenPc, double radiusPc, double shellSoundSpeedKms,
                              double soundSpeedKms)
{
    // (H6)
    const double s = ionizedDensityRatio(stromgrenPc, radiusPc);
    const double ratio = shellSoundSpeedKms / soundSpeedKms;
    return (1.0 - s) * ratio * ratio / (3.0 * s);
}

double lognormalSigma(double mach, double b)
{
    // (H7)
    return std::sqrt(logDeterministic(1.0 + b * b * mach * mach));
}

double soundCrossingTimeMyr(double stromgrenPc, double soundSpeedKms)
{
    return stromgrenPc * kParsecCm / (soundSpeedKms * kKmS) / kMyrS;
}

}  // namespace hii
}  // namespace nebula
