// The fast half rounding the volume textures of streamed steps use
// (render/volume/NebulaDrawable.h): no GL context (moved from tests/gl/VolumeTextureFormatTest.cpp,
// whose renders need one).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "data/Grid3.h"
#include "render/volume/NebulaDrawable.h"

namespace nebula::test {
namespace {

// The fast rounding streamed steps use must be the reference rounding bit for bit, at every
// edge of its fast path (the normal-half range) and across random values.
TEST(VolumeTextureFormat, FastHalfRoundingIsTheReferenceRounding)
{
    auto same = [](float v) {
        const float fast = roundedToHalf(v);
        const float reference = halfBitsToFloat(floatToHalfBits(v));
        return std::memcmp(&fast, &reference, 4) == 0 ||
               (std::isnan(fast) && std::isnan(reference));
    };
    for (float v :
         {0.0f, -0.0f, 6.1035156e-5f, 6.1035e-5f, 6.10352e-5f, 65504.0f, 65519.0f, 65520.0f, 1e30f,
          -1e30f, 1.0f, 1.00048828125f, 1.000732421875f, std::numeric_limits<float>::infinity(),
          std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min()})
        EXPECT_TRUE(same(v)) << v;
    uint32_t state = 12345u;
    for (int i = 0; i < 2000000; ++i) {
        state = state * 1664525u + 1013904223u;
        float v;
        std::memcpy(&v, &state, 4);
        ASSERT_TRUE(same(v)) << "bits " << std::hex << state;
    }
}

}  // namespace
}  // namespace nebula::test
