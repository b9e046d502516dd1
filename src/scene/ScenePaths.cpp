#include "scene/ScenePaths.h"

#include <filesystem>

namespace nebula {

std::string resolveScenePath(const Scene& scene, const std::string& path)
{
    namespace fs = std::filesystem;
    if (path.empty() || fs::path(path).is_absolute() || scene.baseDirectory.empty()) return path;
    return (fs::path(scene.baseDirectory) / path).lexically_normal().string();
}

std::string searchStart(const std::string& start)
{
    std::error_code ec;
    return std::filesystem::absolute(start.empty() ? "." : start, ec).lexically_normal().string();
}

std::string findInFolderOrAbove(const std::string& start, const std::string& relative,
                                PathKind kind)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    for (fs::path dir = searchStart(start); !dir.empty(); dir = dir.parent_path()) {
        const fs::path candidate = dir / relative;
        const bool found = kind == PathKind::File     ? fs::is_regular_file(candidate, ec)
                           : kind == PathKind::Folder ? fs::is_directory(candidate, ec)
                                                      : fs::exists(candidate, ec);
        if (found) return candidate.string();
        if (dir == dir.parent_path()) break;
    }
    return "";
}

}  // namespace nebula
