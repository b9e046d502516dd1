#include "render/core/ShaderLibrary.h"

#include <cstdlib>
#include <fstream>
#include <osg/Shader>
#include <sstream>
#include <stdexcept>

#include "data/InputFile.h"
#include "render/core/EmbeddedShaders.h"
#include "render/core/ShaderConstants.h"

namespace nebula {

namespace {

constexpr int kMaxIncludeDepth = 8;

std::string envOrEmpty(const char* name)
{
    const char* value = std::getenv(name);
    return value ? std::string(value) : std::string();
}

// Parses `#include "name"`; returns false for any other line.
bool includeTarget(const std::string& line, std::string& target)
{
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, 8, "#include") != 0) return false;
    const auto open = line.find('"', first + 8);
    const auto close = open == std::string::npos ? open : line.find('"', open + 1);
    if (close == std::string::npos) return false;
    target = line.substr(open + 1, close - open - 1);
    return true;
}

}  // namespace

ShaderLibrary::ShaderLibrary() : _overrideDirectory(envOrEmpty("NEBULA_SHADER_PATH")) {}

ShaderLibrary::ShaderLibrary(std::string overrideDirectory)
    : _overrideDirectory(std::move(overrideDirectory))
{
}

std::string ShaderLibrary::rawSource(const std::string& name) const
{
    if (!_overrideDirectory.empty()) {
        const std::string path = _overrideDirectory + "/" + name;
        // A FIFO in the live-edit folder would block the open; only a regular file overrides.
        if (const std::string special = nonRegularFileProblem(path); !special.empty())
            throw std::runtime_error("[ShaderLibrary] " + path + ": " + special);
        std::ifstream file(path, std::ios::binary);
        if (file) {
            std::ostringstream text;
            text << file.rdbuf();
            return text.str();
        }
    }
    for (const EmbeddedShader& shader : embeddedShaders())
        if (name == shader.name) return shader.source;
    throw std::runtime_error("[ShaderLibrary] no shader named '" + name + "'");
}

std::string ShaderLibrary::expand(const std::string& name, int depth) const
{
    if (depth > kMaxIncludeDepth)
        throw std::runtime_error("[ShaderLibrary] includes nested deeper than " +
                                 std::to_string(kMaxIncludeDepth) + " at '" + name + "'");
    std::istringstream lines(rawSource(name));
    std::ostringstream out;
    std::string line;
    std::string target;
    while (std::getline(lines, line)) {
        if (includeTarget(line, target))
            out << expand(target, depth + 1);
        else
            out << line << '\n';
    }
    return out.str();
}

std::string ShaderLibrary::source(const std::string& name) const { return expand(name, 0); }

osg::ref_ptr<osg::Program> ShaderLibrary::program(const std::string& programName,
                                                  const std::string& vertexName,
                                                  const std::string& fragmentName,
                                                  const std::string& defines) const
{
    // Defines go right after the #version line, which must stay first: the constants every
    // shader shares with the C++ (ShaderConstants.h), then the program's own.
    const std::string preamble = shaderConstantsPreamble() + defines;
    auto withDefines = [&](std::string text) {
        const size_t lineEnd = text.rfind("#version", 0) == 0 ? text.find('\n') : std::string::npos;
        if (lineEnd == std::string::npos) return preamble + text;
        return text.insert(lineEnd + 1, preamble);
    };
    const std::string key = programName + '\n' + vertexName + '\n' + fragmentName + '\n' + defines;
    std::lock_guard<std::mutex> lock(_programsMutex);
    osg::ref_ptr<osg::Program>& program = _programs[key];
    if (program) return program;
    program = new osg::Program;
    program->setName(programName);
    program->addShader(new osg::Shader(osg::Shader::VERTEX, withDefines(source(vertexName))));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, withDefines(source(fragmentName))));
    return program;
}

void ShaderLibrary::requireLinked(const osg::Program& program, osg::State& state)
{
    const osg::Program::PerContextProgram* pcp = program.getPCP(state);
    if (!pcp || !pcp->isLinked())
        throw std::runtime_error("[ShaderLibrary] shader program '" + program.getName() +
                                 "' failed to compile or link (OSG's log above says why)" +
                                 (std::getenv("NEBULA_SHADER_PATH")
                                      ? std::string("; shaders are read from NEBULA_SHADER_PATH=") +
                                            std::getenv("NEBULA_SHADER_PATH")
                                      : std::string()));
}

void ShaderLibrary::releaseGLObjects(osg::State* state) const
{
    std::lock_guard<std::mutex> lock(_programsMutex);
    for (const auto& [key, program] : _programs) program->releaseGLObjects(state);
}

}  // namespace nebula
