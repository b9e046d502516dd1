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
#include "render/SceneGraphBuilder.h"

namespace nebula {

// One sweep per star through `level`'s density (illumination.h), per-band extinction from R_V.
// threads <= 0: every core (illumination.h).
std::vector<StarTransmittanceField> sweepStars(const VolumeLevel& level,
                                               const std::vector<IlluminatingStar>& stars,
                                               const ReflectionEmissionOptics& optics,
                                               int threads = 0);

// The table of each band (R, V, B) from `source`; bands with the same g share one.
BandTables fetchBandTables(const ReflectionEmissionOptics& optics,
                           const ScatteringTableSource& source, const std::string& file);

// The band table of `tables` for the extinction law of R_V.
BandScatteringTable bandTableOf(const BandTables& tables, double R_V);

}  // namespace nebula
