#pragma once
// What the physics of a nebula's light needs from its scene settings: the reflection/emission
// optics, its illuminating stars in texture space, and the extinction the star sprites behind
// it see. One place, used by the scene graph, the CPU reference and `nebula info`.

#include <glm/vec3.hpp>
#include <vector>

#include "physics/reflection_optics.h"
#include "scene/Scene.h"

namespace nebula {

ReflectionEmissionOptics reflectionOptics(const NebulaSettings& nebula);

// The [[nebula.star]] entries, or for a nebula with none the default star: at the cube centre
// (where the generator blows its cavity), or where the catalogue type puts it, or none (a dark
// nebula, a supernova remnant: scene/CatalogMorphology.h). Texture-space position, luminosity.
std::vector<NebulaStarSettings> effectiveIlluminatingStars(const NebulaSettings& nebula);
std::vector<IlluminatingStar> illuminatingStars(const NebulaSettings& nebula);

// Texture-space position of a star given in the nebula's frame.
glm::dvec3 starPositionTex(const NebulaSettings& nebula, const NebulaStarSettings& star);

// Extinction of the volume as the emission-absorption convention states it (sigma_b =
// densityScale * rho * ratio_b per cube edge), whichever model the nebula uses: what the star
// sprites behind it are dimmed by.
struct VolumeExtinction {
    double densityScale = 0.0;
    glm::dvec3 ratio{1.0};
};
VolumeExtinction volumeExtinction(const NebulaSettings& nebula);

// Absolute V magnitude of a star of V-band luminosity L (solar units): M = 4.83 - 2.5 log10 L.
double absoluteMagnitudeFromLuminosity(double luminosityLsun);

}  // namespace nebula
