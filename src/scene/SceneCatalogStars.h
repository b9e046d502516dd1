#pragma once
// The loader's last step for stars: [[nebula.star]] catalog and the members of catalogue
// nebulae resolved against the [stars] catalogue into positions (NebulaStarSettings::offsetPc),
// default temperatures and luminosities, and Scene::catalogStars (SceneCatalogStars.cpp).

#include "scene/SceneValidator.h"

namespace nebula {

void resolveCatalogStars(SceneValidator& validator, const toml::table& root);

}  // namespace nebula
