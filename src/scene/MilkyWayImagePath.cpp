#include "scene/MilkyWayImagePath.h"

#include <filesystem>

#include "scene/ScenePaths.h"
#include "scene/SceneText.h"

namespace nebula {

MilkyWayImageLookup findMilkyWayImage(const Scene& scene)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string& written = scene.milkyWay.image;
    if (!written.empty()) {
        const std::string path = resolveScenePath(scene, written);
        if (fs::is_regular_file(path, ec)) return {path, ""};
        return {"", "expected an existing image file, got " + quoteForMessage(written) +
                        " (looked for " + quoteForMessage(path, 200) + ")"};
    }
    const std::string found =
        findInFolderOrAbove(scene.baseDirectory, kDefaultMilkyWayImage, PathKind::File);
    if (!found.empty()) return {found, ""};
    return {"", std::string("no Milky Way image found: expected ") + kDefaultMilkyWayImage +
                    " in " + quoteForMessage(searchStart(scene.baseDirectory), 120) +
                    " or a folder above it (run tools/fetch-milky-way, or name one in "
                    "[milky_way] image)"};
}

}  // namespace nebula
