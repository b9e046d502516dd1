#pragma once
// An image sequence into a video file with Debian's ffmpeg (installed by tools/install-deps),
// run as a child process with its own argument list (no shell). The video is written to a
// temporary and renamed (data/TemporaryFiles.h): an interrupted or failed encode leaves no file
// under the final name.
//
// Colour: the frames are sRGB PNGs; they are converted to Y'CbCr with the BT.709 matrix in TV
// range and tagged BT.709 (ffmpeg's default matrix for RGB input is BT.601, which players would
// then decode with BT.709 for HD sizes: greens and reds visibly shifted). Odd sizes are padded
// by one black column/row, which 4:2:0 chroma needs.

#include <string>

namespace nebula {

struct VideoRequest {
    std::string outputPath;    // .mp4 (h264, hevc) or .mov (prores)
    std::string framePattern;  // printf pattern of the frames, DIR/STEM_%04d.png (FrameFiles.h)
    int firstFrame = 0;
    int frameCount = 0;
    double framesPerSecond = 30.0;
    std::string codec =
        "h264";  // h264 (libx264, yuv420p), hevc (libx265), prores (prores_ks 4:2:2 10 bit)
};

// Codecs encodeVideo knows, and "" or why `codec` / the output's extension is not one of them.
std::string videoRequestProblem(const VideoRequest& request);

// Throws InputError when ffmpeg is missing or fails (with the end of what it printed).
void encodeVideo(const VideoRequest& request);

}  // namespace nebula
