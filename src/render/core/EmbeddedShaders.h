#pragma once
// The GLSL files of shaders/, baked into the binary at build time (cmake/EmbedShaders.cmake).

#include <vector>

namespace nebula {

struct EmbeddedShader {
    const char* name;  // path relative to shaders/, e.g. "common/compositing.glsl"
    const char* source;
};

const std::vector<EmbeddedShader>& embeddedShaders();

}  // namespace nebula
