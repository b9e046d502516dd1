#pragma once
// Frame output. Files are written to a temporary beside the target and renamed into place, so
// a crash or a full disk never leaves a half-written image under the final name.
// PNG: sRGB 8-bit through OSG's png plugin. EXR: linear 32-bit float RGBA through OpenEXR.
//
// Colour space of the EXR: the renderer's R, G, B are radiances in three narrow bands (700,
// 549.45 and 440 nm; physics/extinction.h) that the post pass and the PNG show as the linear
// Rec.709 primaries, and star colours are computed in linear Rec.709 (photometry_stars.h). So
// every EXR says `chromaticities` = Rec.709 / D65: a compositor then shows what our PNG shows.
// Declaring the bands' own spectral-locus primaries instead would be truer of the volume's
// numbers but false of the stars, and would make every tool show other colours than ours; the
// band mapping is named in the `nebulaBands` attribute.

#include <functional>
#include <glm/mat4x4.hpp>
#include <optional>
#include <string>

#include "render/core/FrameImages.h"

namespace nebula {

// What an EXR frame of a sequence says about itself beyond its pixels: OpenEXR's standard
// attributes where there are (worldToCamera, worldToNDC, framesPerSecond; app/ExrCamera.h), and
// nebulaFrame, nebulaTimeSeconds, nebulaClockMyr, nebulaScene, nebulaCommand.
struct ExrFrameInfo {
    glm::dmat4 worldToCamera{1.0};
    // Only for projections a matrix describes (perspective, orthographic); a fisheye or
    // panorama frame says its projection in nebulaProjection instead of a false matrix.
    std::optional<glm::dmat4> worldToNdc;
    std::string projection;  // [camera] projection, as nebulaProjection
    std::string stereo;      // the stereo rig, as nebulaStereo ("" = none)
    int frame = 0;
    double timeSeconds = 0.0;
    double framesPerSecond = 30.0;
    std::optional<double> clockMyr;       // the scene clock of time-evolving nebulae
    std::optional<double> exposureStops;  // what the PNG of the frame was exposed with (stops)
    std::string scene;                    // the scene file
    std::string command;                  // the command line that made it
};

// Throw InputError (target folder missing or unwritable) or std::runtime_error (encoder).
// The PNG is RGB, or RGBA (alpha: coverage of everything drawn) when withAlpha.
void writePng(const std::string& path, const LdrImage& image, bool withAlpha = true);
void writeExr(const std::string& path, const HdrImage& image, const ExrFrameInfo* info = nullptr);

// For tests and tools: read back what the writers wrote (top row first).
LdrImage readPng(const std::string& path);
HdrImage readExr(const std::string& path);

// Fails with InputError when files cannot be created in `directory` (creating it if needed).
void ensureWritableDirectory(const std::string& directory);

}  // namespace nebula
