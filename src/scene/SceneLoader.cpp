// The entry points of SceneLoader.h: the file read with its size capped, parsed by toml++, and
// handed to SceneValidator (SceneValidator.h), which does the checking.

#include "scene/SceneLoader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <stdexcept>

#include "data/InputFile.h"
#include "scene/SceneValidator.h"
#include "scene/TomlNestingGuard.h"

namespace nebula {

namespace {

// A scene file is a few kilobytes; anything this big is a wrong path, and parsing it would cost
// far more memory than its size.
constexpr std::uintmax_t kMaxSceneFileBytes = 16u << 20;

SceneLoadResult fileLevelError(const std::string& path, std::string message)
{
    SceneLoadResult result;
    result.scene.sourcePath = path;
    result.errors.push_back({path, 0, 0, "", std::move(message)});
    return result;
}

// `bytes` is 0 when the input has no known size (a pipe, /dev/zero) and reading was cut off.
std::string tooLargeMessage(std::uintmax_t bytes)
{
    const std::string size = bytes ? std::to_string(bytes) + " bytes" : std::string("endless");
    return "scene file is too large (" + size + "; the limit is " +
           std::to_string(kMaxSceneFileBytes >> 20) + " MiB): is this really a scene file?";
}

}  // namespace

std::string SceneError::format() const
{
    std::string out = file;
    if (line > 0) {
        out += ":" + std::to_string(line);
        if (column > 0) out += ":" + std::to_string(column);
    }
    out += ": ";
    if (!keyPath.empty()) out += keyPath + ": ";
    return out + message;
}

SceneLoadResult loadSceneString(const std::string& text, const std::string& sourceName,
                                const std::string& baseDirectory)
{
    SceneLoadResult result;
    result.scene.sourcePath = sourceName;
    result.scene.baseDirectory = baseDirectory;
    auto fail = [&](int line, int column, std::string message) {
        result.errors.push_back({sourceName, line, column, "", std::move(message)});
        return result;
    };

    if (text.size() > kMaxSceneFileBytes) return fail(0, 0, tooLargeMessage(text.size()));
    if (const size_t line = findOverNestedLine(text))
        return fail(static_cast<int>(line), 0,
                    "keys nested too deeply (more than " + std::to_string(kMaxKeyDotsPerLine) +
                        " dotted parts on one line); refusing to parse");

    try {
        toml::table root = toml::parse(std::string_view(text), std::string_view(sourceName));
        if (root.empty()) return fail(0, 0, "empty scene file: expected at least a [camera] table");
        SceneValidator validator(result);
        validator.validate(root);
        validator.finish();
    } catch (const toml::parse_error& e) {
        const Place at = placeOf(e.source());
        std::string message = "invalid TOML: " + std::string(e.description());
        // toml++ names only the first bad byte; say what the likelier mistake is.
        if (text.find('\0') != std::string::npos)
            message += " (the file contains NUL bytes: is it a text file?)";
        return fail(at.line, at.column, message);
    } catch (const std::bad_alloc&) {
        return fail(0, 0, "out of memory while reading the scene file");
    } catch (const std::exception& e) {
        // Only a bug in the loader gets here; a message still beats a crash in `nebula view`.
        return fail(0, 0, std::string("internal error while reading the scene file: ") + e.what());
    }
    return result;
}

SceneLoadResult loadSceneFile(const std::string& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec))
        return fileLevelError(path,
                              "cannot open scene file: " + std::string(std::strerror(EISDIR)));
    // stat before fopen: opening a FIFO blocks until a writer comes, perhaps never.
    if (const std::string special = nonRegularFileProblem(path); !special.empty())
        return fileLevelError(path, "cannot open scene file: " + special);

    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                         &std::fclose);
    if (!file)
        return fileLevelError(path, "cannot open scene file: " + std::string(std::strerror(errno)));

    // Refuse before reading where the size is known; the capped read below also stops endless
    // inputs such as /dev/zero or a pipe.
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxSceneFileBytes) return fileLevelError(path, tooLargeMessage(size));

    std::string text;
    char buffer[1 << 16];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, file.get())) {
        text.append(buffer, n);
        if (text.size() > kMaxSceneFileBytes)
            return fileLevelError(path, tooLargeMessage(ec ? 0 : text.size()));
    }
    if (std::ferror(file.get()))
        return fileLevelError(path, "cannot read scene file: " + std::string(std::strerror(errno)));

    std::string baseDirectory = fs::path(path).parent_path().string();
    if (baseDirectory.empty()) baseDirectory = ".";
    return loadSceneString(text, path, baseDirectory);
}

}  // namespace nebula
