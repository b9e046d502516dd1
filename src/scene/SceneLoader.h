#pragma once
// Reads a TOML scene file into a validated Scene. Every problem is reported with its place:
//   scenes/x.toml:12:5: nebula[2].size_pc: expected a number > 0, got -3
// Relative paths in the file resolve against the file's folder.

#include <string>
#include <vector>

#include "scene/Scene.h"

namespace nebula {

struct SceneError {
    std::string file;
    int line = 0;         // 1-based; 0 when the problem has no single place (e.g. file missing)
    int column = 0;       // 1-based; 0 when unknown
    std::string keyPath;  // e.g. "nebula[2].size_pc"; empty for file-level problems
    std::string message;  // what was expected (and what was found)
    std::string format() const;  // "file:line:col: key.path: message"
};

struct SceneLoadResult {
    Scene scene;
    std::vector<SceneError> errors;  // empty on success; all problems found, in file order
    bool ok() const { return errors.empty(); }
};

SceneLoadResult loadSceneFile(const std::string& path);
// For tests and for text that does not come from a file; `sourceName` is used in messages.
SceneLoadResult loadSceneString(const std::string& text, const std::string& sourceName,
                                const std::string& baseDirectory = ".");

// A human-readable summary (what `nebula info SCENE` prints).
std::string describeScene(const Scene& scene);

}  // namespace nebula
