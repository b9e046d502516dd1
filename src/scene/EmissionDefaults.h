#pragma once
// Defaults that change light and depend on what a nebula's data file holds: a data file whose
// emission channel `nebula prep` derived from the density (rho^2, its default when the input
// has none) glows in H-alpha only where the scene asks for it (halpha_strength), because
// nothing measured says that gas is ionised. The scene loader makes the same choice for
// catalogue nebulae of type reflection or dark. `nebula info SCENE` says which applied.

#include <map>
#include <string>

#include "data/NebulaFile.h"
#include "scene/Scene.h"

namespace nebula {

// Whether the file's emission channel was derived by nebula prep rather than read from data
// (its provenance records "emission=rho^2").
bool emissionWasDerived(const NebulaFileInfo& info);

// Per file of a scene, whether its emission was derived; each file's header read once.
class DerivedEmissionFiles {
public:
    bool derived(const Scene& scene, const NebulaSettings& nebula);

private:
    std::map<std::string, bool> _known;
};

// The scene with halpha_strength 0 for nebulae that did not set it and whose data file's
// emission was derived. Files that cannot be read are left to the scene build to report.
Scene withEmissionDefaults(Scene scene);

}  // namespace nebula
