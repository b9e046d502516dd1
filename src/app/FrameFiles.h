#pragma once
// The files of an image sequence: their names, and whether a frame already on disk is complete
// (what `nebula render --resume` skips). Frames are written to a temporary and renamed
// (ImageWriter.h), so a file under a frame's name was written through; the checks here also
// catch a file cut short or replaced by something else, and one of another image size.

#include <string>

namespace nebula {

// DIR/STEM_0042.EXT (four digits at least; frame numbers past 9999 take more).
std::string framePath(const std::string& dir, const std::string& stem, int frame, const char* ext);
// The same as a printf pattern (DIR/STEM_%04d.EXT), for ffmpeg.
std::string framePattern(const std::string& dir, const std::string& stem, const char* ext);

// Empty when `path` is a whole PNG / EXR of width x height; otherwise why not (for the log).
std::string pngFrameProblem(const std::string& path, int width, int height);
std::string exrFrameProblem(const std::string& path, int width, int height);

}  // namespace nebula
