#pragma once
// Frame output. Files are written to a temporary beside the target and renamed into place, so
// a crash or a full disk never leaves a half-written image under the final name.
// PNG: sRGB 8-bit through OSG's png plugin. EXR: linear 32-bit float RGBA through OpenEXR.

#include <functional>
#include <string>

#include "render/core/FrameImages.h"

namespace nebula {

// Throw InputError (target folder missing or unwritable) or std::runtime_error (encoder).
void writePng(const std::string& path, const LdrImage& image);
void writeExr(const std::string& path, const HdrImage& image);

// For tests and tools: read back what the writers wrote (top row first).
LdrImage readPng(const std::string& path);
HdrImage readExr(const std::string& path);

// Runs write(temporary) for a temporary beside `path`, then renames it over `path`; on any
// failure the temporary is removed and nothing appears under `path`.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// Fails with InputError when files cannot be created in `directory` (creating it if needed).
void ensureWritableDirectory(const std::string& directory);

}  // namespace nebula
