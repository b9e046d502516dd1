#pragma once
// Shared by the scene tests: where the fixtures are, and errors printed for failure messages.

#include <string>

#include "scene/SceneLoader.h"

namespace nebula::test {

inline std::string sceneFixture(const std::string& relative)
{
    return std::string(NEBULA_TESTS_DIR) + "/data/scenes/" + relative;
}

inline std::string allErrors(const SceneLoadResult& result)
{
    std::string text;
    for (const SceneError& e : result.errors) text += "  " + e.format() + "\n";
    return text.empty() ? "  (no errors)\n" : text;
}

}  // namespace nebula::test
