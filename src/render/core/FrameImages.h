#pragma once
// A rendered frame read back from the GPU, top row first (GL's rows are flipped on readback).

#include <cstdint>
#include <vector>

#include "physics/reference_integrator.h"  // HdrImage

namespace nebula {

struct LdrImage {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;  // sRGB-encoded, top row first
};

struct FrameImages {
    HdrImage hdr;  // linear radiance; alpha = 1 - mean transmittance of everything drawn
    LdrImage ldr;  // exposed, tone-mapped, sRGB
};

}  // namespace nebula
