#include "scene/EmissionDefaults.h"

#include "scene/ScenePaths.h"

namespace nebula {

bool emissionWasDerived(const NebulaFileInfo& info)
{
    return info.provenance.find("nebula prep:") != std::string::npos &&
           info.provenance.find("emission=rho^2") != std::string::npos;
}

bool DerivedEmissionFiles::derived(const Scene& scene, const NebulaSettings& nebula)
{
    if (nebula.dataFile.empty()) return false;
    const std::string path = resolveScenePath(scene, nebula.dataFile);
    auto known = _known.find(path);
    if (known == _known.end()) {
        const NebulaFileReadResult read = readNebulaFileInfo(path);
        known = _known.emplace(path, read.ok() && emissionWasDerived(read.info)).first;
    }
    return known->second;
}

Scene withEmissionDefaults(Scene scene)
{
    DerivedEmissionFiles files;
    for (NebulaSettings& nebula : scene.nebulae) {
        if (nebula.opticsModel != OpticsModel::ReflectionEmission ||
            nebula.emission.haStrengthDefault.empty() || !files.derived(scene, nebula))
            continue;
        nebula.emission.haStrength = 0.0;
        nebula.emission.haStrengthDefault =
            "0: the file's emission channel was derived from the density by nebula prep (rho^2), "
            "not measured";
    }
    return scene;
}

}  // namespace nebula
