#pragma once
// Constants the C++ and the GLSL must agree on, defined once here (or in the physics header that
// owns them) and handed to every shader as #define lines right after its #version line
// (ShaderLibrary::program). The GLSL never writes these values itself;
// tests/unit/render/ShaderConstantsTest.cpp fails if a shader does or if a value here drifts.

#include <string>

#include "physics/compositing.h"
#include "physics/histogram.h"
#include "physics/reflection_optics.h"
#include "physics/star_sprite.h"
#include "physics/tone_mapping.h"

namespace nebula {

// The finest [render] steps the scene schema allows (segments per cube edge).
constexpr int kMaxStepsPerEdge = 4096;
// Upper bound on one ray's segments in the casters: the cube diagonal at the finest step,
// sqrt(3) * 4096 = 7094.6, rounded up.
constexpr int kMaxRaySegments = 7100;
static_assert(kMaxRaySegments >= 1.7320508075688772 * kMaxStepsPerEdge,
              "a ray along the cube diagonal must fit in kMaxRaySegments");

// At most this many nebulae attenuate the stars (one sampler each in star_sprite.vert.glsl,
// which declares exactly four: GLSL 3.30 indexes sampler arrays with constants only).
constexpr int kMaxStarNebulae = 4;

// The codes of the u_toneMap and u_normalization uniforms (PostProcess).
constexpr int toneMapCode(ToneMap op)
{
    return op == ToneMap::Linear ? 0 : op == ToneMap::Reinhard ? 1 : 2;
}
constexpr int normalizationCode(HistogramNormalization mode)
{
    return mode == HistogramNormalization::Luminance ? 1
           : mode == HistogramNormalization::PerBand ? 2
                                                     : 0;
}

// The #define lines (NEBULA_MAX_SEGMENTS, NEBULA_MAX_ILLUMINATING_STARS, ...), one per line.
std::string shaderConstantsPreamble();

}  // namespace nebula
