// The scene loader (TOML text to a validated Scene): errors are values, never a crash.
#include "FuzzTarget.h"
#include "scene/SceneLoader.h"

NEBULA_FUZZ_TARGET(scene_toml)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    // A base directory that does not exist: relative paths in the scene resolve to nothing.
    const nebula::SceneLoadResult result =
        nebula::loadSceneString(text, "fuzz.toml", "/nonexistent-fuzz");
    if (result.ok()) (void)nebula::describeScene(result.scene);
    return 0;
}
