#pragma once
// What a catalogue nebula looks like when the scene leaves its volume to the catalogue: a
// generator seed from its id, so that M8 and M16 are not one cloud drawn twice, and a shape
// from its type (catalogs/nebulae.csv's `type` column), built from the generator's own
// parameters (data/NebulaGenerator.h):
//
//   emission           an ionised cavity blown by the star at its centre, a bright swept-up rim
//                      (the generator's defaults: they were tuned on HII regions)
//   reflection         dust without a cavity or ionised gas, lit by a star beside the cloud
//                      rather than inside it, as Merope lights the Pleiades' dust
//   dark               a dense, smooth globule without a star or ionised gas, seen in absorption
//                      against what lies behind it
//   planetary          a thin, dense, nearly round shell around a hot central star, teal
//                      ([OIII]) inside and red (H-alpha) outside, with little dust
//   supernova_remnant  a thin shell far out with the strongest ridged turbulence the generator
//                      makes (its filaments), glowing in H-alpha, with no star inside
//
// The dust, [OIII] and star values apply where the scene gives none of its own; the generator
// shape only when the scene's [nebula.generator] gives no shape key at all (a scene that tunes
// some keys was tuned against the generator's defaults for the others: SceneNebulaLoader.cpp).

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>

#include "data/NebulaCatalog.h"
#include "data/NebulaGenerator.h"

namespace nebula {

struct CatalogMorphology {
    GeneratorParams generator;  // every field but seed and resolution
    // The default star (a nebula with no [[nebula.star]]): whether there is one, and where,
    // from the cube centre in cube edges along the nebula's own axes.
    bool litByStar = true;
    glm::dvec3 starOffsetEdges{0.0};
    double dustDensityScale = 4.0;  // [nebula.dust] density_scale
    double o3Strength = 0.0;        // [nebula.emission] oiii_strength
};

CatalogMorphology catalogMorphology(NebulaType type);

// The V-band luminosity of the invented default star of a catalogue nebula sizePc across. The
// star light on the dust goes as L / size^2 while the lines' brightness does not depend on the
// size, so one fixed star would leave a 0.3 pc planetary 10^4 times brighter in scattered light
// than a 30 pc HII region: instead every cloud gets the light a 10^4 L_sun star gives a 30 pc
// cube (where dust light and H-alpha balance at exposure 0, as M8 and M16 show),
// 10^4 (size / 30 pc)^2 L_sun, within [1, 10^6] L_sun.
double defaultStarLuminosity(double sizePc);

// The generator seed of a catalogue nebula: FNV-1a of its name as the catalogue looks names up
// (no case, no spaces), folded to 32 bits. The same on every machine, different per nebula.
uint32_t catalogSeed(const std::string& catalogName);

}  // namespace nebula
