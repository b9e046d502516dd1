#pragma once
// Deterministic procedural nebula: turbulent fBm dust, a wind-blown central cavity, a denser
// swept-up shell, and ionised gas emitting inside and along the inner edge of the shell.
// Same parameters and seed give bit-identical volumes on every machine.

#include <cstdint>

#include "data/NebulaVolume.h"

namespace nebula {

struct GeneratorParams {
    uint32_t seed = 1;
    int resolution = 128;        // finest level, a power of two in [16, 512]
    int octaves = 6;             // fBm octaves
    double baseFrequency = 2.5;  // noise cycles across the cube at the first octave
    double turbulence = 0.7;     // 0 smooth .. 1 strongly warped/ridged
    double cavityRadius = 0.16;  // fraction of the cube edge: the bubble blown by the star
    double shellRadius = 0.27;   // fraction of the cube edge: centre of the swept-up shell
    double shellThickness = 0.07;
    double shellDensity = 1.6;      // shell density relative to the ambient cloud
    double emissionStrength = 1.0;  // scale of the ionised-gas channel
};

// Returns levels from params.resolution down to 16^3.
NebulaVolume generateNebula(const GeneratorParams& params);

}  // namespace nebula
