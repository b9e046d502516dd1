#include "scene/NebulaOptics.h"

#include <cmath>

#include "physics/extinction.h"
#include "physics/photometry.h"

namespace nebula {

namespace {
// The Sun's absolute V magnitude (Willmer 2018, ApJS 236, 47: 4.81; 4.83 is the classic value
// that photometry_stars.h and most catalogues use).
constexpr double kSunAbsoluteV = 4.83;
}  // namespace

ReflectionEmissionOptics reflectionOptics(const NebulaSettings& nebula)
{
    ReflectionEmissionOptics o;
    o.densityScale = nebula.dust.densityScale;
    o.albedo = nebula.dust.albedo;
    o.g = nebula.dust.gPerBand.value_or(glm::dvec3(nebula.dust.g));
    o.R_V = nebula.dust.R_V;
    o.haColor = nebula.emission.haColor;
    o.haStrength = nebula.emission.haStrength;
    o.o3Color = nebula.emission.o3Color;
    o.o3Strength = nebula.emission.o3Strength;
    o.bandExposure = nebula.bandExposure;
    return o;
}

std::vector<NebulaStarSettings> effectiveIlluminatingStars(const NebulaSettings& nebula)
{
    if (!nebula.stars.empty()) return nebula.stars;
    if (!nebula.defaultStar) return {};
    NebulaStarSettings central;
    central.name = nebula.name + " central star";
    central.offsetPc = nebula.defaultStarOffsetEdges * nebula.sizePc;
    central.luminosityLsun = nebula.defaultStarLuminosityLsun;
    return {central};
}

glm::dvec3 starPositionTex(const NebulaSettings& nebula, const NebulaStarSettings& star)
{
    return glm::dvec3(0.5) + star.offsetPc / nebula.sizePc;
}

std::vector<IlluminatingStar> illuminatingStars(const NebulaSettings& nebula)
{
    std::vector<IlluminatingStar> stars;
    for (const NebulaStarSettings& s : effectiveIlluminatingStars(nebula))
        stars.push_back(
            {starPositionTex(nebula, s), starSpectrumRgb(s.temperatureK, s.luminosityLsun)});
    return stars;
}

VolumeExtinction volumeExtinction(const NebulaSettings& nebula)
{
    if (nebula.opticsModel == OpticsModel::EmissionAbsorption)
        return {nebula.optics.densityScale, nebula.optics.extinctionRatio};
    // sigma_opt,b = densityScale * rho * (A_b / A_V) / albedo (reflection_optics.h).
    return {tau_opt(nebula.dust.densityScale, nebula.dust.albedo),
            relativeExtinctionRgb(nebula.dust.R_V)};
}

double absoluteMagnitudeFromLuminosity(double luminosityLsun)
{
    return kSunAbsoluteV - 2.5 * std::log10(luminosityLsun);
}

}  // namespace nebula
