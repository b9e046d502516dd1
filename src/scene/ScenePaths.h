#pragma once
// Paths written in a scene file are relative to the file's folder, not to the working directory,
// so a scene renders the same from wherever `nebula` is run.

#include <string>

#include "scene/Scene.h"

namespace nebula {

// `path` unchanged when absolute (or empty), else baseDirectory / path.
std::string resolveScenePath(const Scene& scene, const std::string& path);

enum class PathKind { File, Folder, Any };

// `relative` in the folder `start` (made absolute; "" = the working folder) or in the nearest
// folder above it that has it as `kind`; "" when none has. How scenes, and commands run inside
// the repository, find the fetched catalogues (catalogs/...) without a path written out.
std::string findInFolderOrAbove(const std::string& start, const std::string& relative,
                                PathKind kind);

// The absolute, normalised folder findInFolderOrAbove starts from, for messages.
std::string searchStart(const std::string& start);

}  // namespace nebula
