// The registry of SectionLoaders (SceneValidator.h): what each section needs from the loader
// beyond its schema keys. A section with its own loader file adds its loaders here; the order
// is the order in which their `resolve` runs after every table is read.

#include "scene/SceneValidator.h"

namespace nebula {

namespace {

// The optional tables whose mere presence changes what is drawn, and [[star]], whose keys store
// into the element appended for them.
std::vector<SectionLoader> presentAndAppendLoaders()
{
    auto marks = [](SchemaSection section, std::function<void(Scene&)> mark) {
        SectionLoader loader(section);
        loader.beginTable = [mark](Scene& scene, NebulaSettings&) { mark(scene); };
        return loader;
    };
    return {
        marks(SchemaSection::Stars, [](Scene& scene) { scene.stars.present = true; }),
        marks(SchemaSection::MilkyWay, [](Scene& scene) { scene.milkyWay.present = true; }),
        marks(SchemaSection::Lod, [](Scene& scene) { scene.lod.present = true; }),
        marks(SchemaSection::Clock, [](Scene& scene) { scene.clock.present = true; }),
        // Kept even when invalid, so that star[i] in messages is scene.starList[i].
        marks(SchemaSection::Star, [](Scene& scene) { scene.starList.emplace_back(); }),
    };
}

}  // namespace

const std::vector<SectionLoader>& sceneSectionLoaders()
{
    static const std::vector<SectionLoader> loaders = [] {
        std::vector<SectionLoader> all;
        // Nebulae before the camera: resolving them first keeps the errors of a scene whose
        // catalogue is missing at the first nebula that needs it. The flight last: its keys name
        // nebulae, stars and the camera's defaults.
        for (auto sectionLoaders : {nebulaSectionLoaders, cameraSectionLoaders,
                                    presentAndAppendLoaders, flightSectionLoaders})
            for (SectionLoader& loader : sectionLoaders()) all.push_back(std::move(loader));
        return all;
    }();
    return loaders;
}

}  // namespace nebula
