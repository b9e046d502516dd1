#pragma once
// What every reflection/emission drawable (full, impostor, multiple-scattering pass, and the
// interactive updater) derives from a nebula's optics in the same way: the stars' light swept
// through one level, the Monte-Carlo tables per band, and the band table made from them.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "data/NebulaVolume.h"
#include "physics/reflection_optics.h"
#include "physics/star_transmittance.h"
#include "render/core/SceneGraphBuilder.h"

namespace nebula {

// One sweep per star through `level`'s density (illumination.h), per-band extinction from R_V;
// a star whose column the level stores (storedColumnFor) is not swept: the stored column gives
// the same field to the bit. threads <= 0: every core (illumination.h).
std::vector<StarTransmittanceField> sweepStars(const VolumeLevel& level,
                                               const std::vector<IlluminatingStar>& stars,
                                               const ReflectionEmissionOptics& optics,
                                               int threads = 0);

// The column `level` stores for a star at `positionTex` made by the sweep this build runs, or
// null. Positions must agree to a billionth of the cube edge: prep and the renderer compute them
// the same way from the same scene (exactly equal), and any real move of a star is larger.
const StoredStarColumn* storedColumnFor(const VolumeLevel& level, const glm::dvec3& positionTex);
// The rule itself, for a star a file stores at `storedPosition`, made by `storedMethod`.
bool storedStarServes(const glm::dvec3& storedPosition, const std::string& storedMethod,
                      const glm::dvec3& positionTex);

// The table of each band (R, V, B) from `source`; bands with the same g share one.
BandTables fetchBandTables(const ReflectionEmissionOptics& optics,
                           const ScatteringTableSource& source, const std::string& file);

// The band table of `tables` for the extinction law of R_V.
BandScatteringTable bandTableOf(const BandTables& tables, const ReflectionEmissionOptics& optics);

}  // namespace nebula
