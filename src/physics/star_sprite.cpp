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

double starSpriteRadiusPx(double flux)
{
    const double r = std::max(visibleRadius(flux * (1.0 - kStarHaloFraction), kStarCoreSigmaPx),
                              visibleRadius(flux * kStarHaloFraction, kStarHaloSigmaPx));
    return std::clamp(r, kStarMinRadiusPx, kStarMaxRadiusPx);
}

}  // namespace nebula
