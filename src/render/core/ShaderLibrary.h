#pragma once
// GLSL sources by name. Each shader is baked into the binary; setting NEBULA_SHADER_PATH to a
// folder makes files there win, so shaders stay live-editable without a rebuild.
// `#include "common/x.glsl"` lines are resolved here (GLSL 3.30 has no include).

#include <map>
#include <mutex>
#include <osg/Program>
#include <osg/ref_ptr>
#include <string>

namespace nebula {

class ShaderLibrary {
public:
    // Override folder from NEBULA_SHADER_PATH (empty: embedded shaders only).
    ShaderLibrary();
    explicit ShaderLibrary(std::string overrideDirectory);

    // Full source with includes expanded; throws std::runtime_error naming the missing file
    // or an include cycle.
    std::string source(const std::string& name) const;

    // Every shader gets shaderConstantsPreamble() (ShaderConstants.h) after its #version line,
    // then `defines` ("#define X 1\n" lines): a
    // compile-time variant (llvmpipe executes uniform branches it cannot prove dead). The same
    // arguments give the same Program object, so that a thousand nebulae of one kind compile and
    // link it once (uniforms live in each drawable's StateSet, not in the program).
    osg::ref_ptr<osg::Program> program(const std::string& programName,
                                       const std::string& vertexName,
                                       const std::string& fragmentName,
                                       const std::string& defines = "") const;

    // Throws std::runtime_error naming the program when it did not compile or link in the
    // state's context (OSG only logs it and draws nothing). Call after the first frame.
    static void requireLinked(const osg::Program& program, osg::State& state);

    // Releases every program made so far in the state's context, also those the scene graph no
    // longer uses (a drawable switched to another variant): the viewer releases only what its
    // graph holds, and a program deleted later is scheduled for a context nobody flushes again.
    void releaseGLObjects(osg::State* state) const;

private:
    std::string rawSource(const std::string& name) const;
    std::string expand(const std::string& name, int depth) const;

    std::string _overrideDirectory;
    mutable std::mutex _programsMutex;
    mutable std::map<std::string, osg::ref_ptr<osg::Program>> _programs;  // by all four arguments
};

}  // namespace nebula
