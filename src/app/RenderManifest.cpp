#include "app/RenderManifest.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/ExitCodes.h"
#include "data/InputFile.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace {

constexpr const char* kHeader =
    "# nebula render: what made the frames of this sequence (--resume compares it)";
constexpr std::uintmax_t kMaxBytes = 64 * 1024;  // a few lines; anything larger is not ours

}  // namespace

std::string RenderManifest::pathFor(const std::string& dir, const std::string& stem)
{
    return (std::filesystem::path(dir) / ("." + stem + ".render")).string();
}

std::string RenderManifest::differencesFrom(const RenderManifest& other) const
{
    std::string out;
    auto note = [&](const std::string& key, const std::string& there, const std::string& now) {
        out += (out.empty() ? "" : "; ") + key + ": " + (there.empty() ? "(none)" : there) +
               " there, " + (now.empty() ? "(none)" : now) + " now";
    };
    for (const auto& [key, value] : _fields) {
        const auto it = other._fields.find(key);
        const std::string there = it == other._fields.end() ? "" : it->second;
        if (there != value) note(key, there, value);
    }
    for (const auto& [key, value] : other._fields)
        if (!_fields.count(key)) note(key, value, "");
    return out;
}

bool RenderManifest::read(const std::string& path)
{
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec))) return false;
    if (const std::string problem = regularFileProblem(path); !problem.empty())
        throw InputError(problem);
    if (std::filesystem::file_size(path, ec) > kMaxBytes)
        throw InputError(path +
                         ": larger than a render manifest can be; remove it to render afresh");
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line) || line != kHeader)
        throw InputError(path +
                         ": not a nebula render manifest (first line); remove it to render afresh");
    _fields.clear();
    int number = 1;
    while (std::getline(in, line)) {
        ++number;
        const size_t eq = line.find(" = ");
        if (eq == std::string::npos)
            throw InputError(path + ":" + std::to_string(number) +
                             ": expected 'key = value'; remove the file to render afresh");
        _fields[line.substr(0, eq)] = line.substr(eq + 3);
    }
    return true;
}

void RenderManifest::write(const std::string& path) const
{
    writeAtomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp);
        out << kHeader << "\n";
        for (const auto& [key, value] : _fields) out << key << " = " << value << "\n";
        out.close();
        if (!out) throw InputError("cannot write " + path);
    });
}

}  // namespace nebula
