#include "app/EmissionDefaults.h"

#include <map>

#include "scene/ScenePaths.h"

namespace nebula {

bool emissionWasDerived(const NebulaFileInfo& info)
{
    return info.provenance.find("nebula prep:") != std::string::npos &&
           info.provenance.find("emission=rho^2") != std::string::npos;
}

Scene withEmissionDefaults(Scene scene)
{
    std::map<std::string, bool> derived;  // each file read once
    for (NebulaSettings& nebula : scene.nebulae) {
        if (nebula.opticsModel != OpticsModel::ReflectionEmission || nebula.dataFile.empty() ||
            nebula.emission.haStrengthDefault.empty())
            continue;
        const std::string path = resolveScenePath(scene, nebula.dataFile);
        auto known = derived.find(path);
        if (known == derived.end()) {
            const NebulaFileReadResult read = readNebulaFileInfo(path);
            known = derived.emplace(path, read.ok() && emissionWasDerived(read.info)).first;
        }
        if (!known->second) continue;
        nebula.emission.haStrength = 0.0;
        nebula.emission.haStrengthDefault =
            "0: the file's emission channel was derived from the density by nebula prep (rho^2), "
            "not measured";
    }
    return scene;
}

}  // namespace nebula
