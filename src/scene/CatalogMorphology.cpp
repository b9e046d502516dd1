#include "scene/CatalogMorphology.h"

#include <algorithm>

#include "data/CatalogText.h"

namespace nebula {

CatalogMorphology catalogMorphology(NebulaType type)
{
    CatalogMorphology m;  // emission: the generator's defaults, the star at the centre
    GeneratorParams& g = m.generator;
    switch (type) {
        case NebulaType::Emission:
            break;
        case NebulaType::Reflection:
            // No wind-blown cavity: a "shell" as thick as the cloud and no denser than it, so the
            // dust fills the cube out to ~0.3 edges with no hole; no ionised gas; softer
            // turbulence, as reflection nebulae are smooth veils more than knots. The star sits
            // 0.45 cube edges off-centre, at the cloud's edge, so that one side is lit and the
            // light falls off across the cloud.
            g.cavityRadius = 0.0;
            g.shellRadius = 0.2;
            g.shellThickness = 0.25;
            g.shellDensity = 1.0;
            g.turbulence = 0.5;
            g.baseFrequency = 2.0;
            g.emissionStrength = 0.0;
            m.starOffsetEdges = glm::dvec3(0.4, 0.15, 0.15);
            break;
        case NebulaType::Dark:
            // A globule: a compact cloud (the generator's envelope ends ~0.12 edges beyond the
            // shell radius), few broad noise cycles and little ridging, so it is one dense,
            // smooth body; three times the optical depth of the default dust so that it shows as
            // a silhouette; nothing inside lights it.
            g.cavityRadius = 0.0;
            g.shellRadius = 0.1;
            g.shellThickness = 0.1;
            g.shellDensity = 1.0;
            g.turbulence = 0.3;
            g.baseFrequency = 1.5;
            g.octaves = 5;
            g.emissionStrength = 0.0;
            m.litByStar = false;
            m.dustDensityScale = 12.0;
            break;
        case NebulaType::Planetary:
            // A thin shell (a tenth of its radius) six times denser than the cloud around it,
            // round (little turbulence), and strong [OIII]: the hot central star ionises oxygen
            // twice, which is why planetaries look teal inside. The generator's [OIII] zone is
            // e exp(-(r / 0.18)^2) about the centre (data/IonizedEmission.h), 0.12 of e at the
            // shell's 0.26: a strength of 6 makes the inner shell teal and its outside red, as
            // in the Ring and the Helix.
            g.cavityRadius = 0.2;
            g.shellRadius = 0.26;
            g.shellThickness = 0.03;
            g.shellDensity = 6.0;
            g.turbulence = 0.25;
            g.baseFrequency = 3.0;
            g.emissionStrength = 2.0;
            m.o3Strength = 6.0;
            m.dustDensityScale = 0.2;  // planetaries hold little dust: their light is the lines'
            break;
        case NebulaType::SupernovaRemnant:
            // The blast wave's thin shell far out, and the most ridged turbulence the generator
            // makes, at high frequency: the shell breaks into filaments, glowing in H-alpha. No
            // star is left inside to light dust. (Shocked [OIII] is left out: the generator's
            // [OIII] zone lies about the centre, not in a shell at 0.4 edges.)
            g.cavityRadius = 0.34;
            g.shellRadius = 0.4;
            g.shellThickness = 0.03;
            g.shellDensity = 3.0;
            g.turbulence = 1.0;
            g.baseFrequency = 4.0;
            g.emissionStrength = 1.5;
            m.litByStar = false;
            break;
    }
    return m;
}

double defaultStarLuminosity(double sizePc)
{
    const double scaled = 1.0e4 * (sizePc / 30.0) * (sizePc / 30.0);
    return std::clamp(scaled, 1.0, 1.0e6);
}

uint32_t catalogSeed(const std::string& catalogName)
{
    uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bits (as data/TextHash.h)
    for (unsigned char c : identifierKey(catalogName)) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return static_cast<uint32_t>(h ^ (h >> 32));
}

}  // namespace nebula
