#include "physics/star_sprite.h"

#include <algorithm>
#include <cmath>

#include "physics/photometry_stars.h"

namespace nebula {

namespace {

// Radius where a gaussian of total `energy` and width sigma falls to kStarVisibleRadiance;
// 0 if its peak is already below it.
double visibleRadius(double energy, double sigma)
{
    const double peak = energy / (2.0 * M_PI * sigma * sigma);
    if (!(peak > kStarVisibleRadiance)) return 0.0;
    return sigma * std::sqrt(2.0 * std::log(peak / kStarVisibleRadiance));
}

}  // namespace

double starSpriteFlux(double apparentMagnitude, double brightnessStops)
{
    return fluxRatioFromMagnitude(apparentMagnitude) * std::exp2(brightnessStops) * kStarFluxScale;
}

double starHaloSigmaPx(double flux, bool bloom)
{
    if (!bloom || !(flux > kStarBloomReferenceFlux)) return kStarHaloSigmaPx;
    return std::min(kStarHaloSigmaPx * std::pow(flux / kStarBloomReferenceFlux, 0.25),
                    kStarBloomMaxSigmaPx);
}

double starHaloFraction(double flux, bool bloom)
{
    if (!bloom || !(flux > kStarBloomReferenceFlux)) return kStarHaloFraction;
    return std::min(kStarHaloFraction +
                        kStarBloomFractionPerDecade * std::log10(flux / kStarBloomReferenceFlux),
                    kStarBloomMaxFraction);
}

double starSpriteRadiusPx(double flux, bool bloom)
{
    const double halo = starHaloFraction(flux, bloom);
    const double r = std::max(visibleRadius(flux * (1.0 - halo), kStarCoreSigmaPx),
                              visibleRadius(flux * halo, starHaloSigmaPx(flux, bloom)));
    return std::clamp(r, kStarMinRadiusPx, bloom ? kStarBloomMaxRadiusPx : kStarMaxRadiusPx);
}

double starMagLimitAtField(double magLimit, double referenceFovDeg, double fovDeg)
{
    if (referenceFovDeg <= 0.0 || fovDeg <= 0.0) return magLimit;
    return magLimit + 5.0 * std::log10(referenceFovDeg / fovDeg);
}

}  // namespace nebula
