// scene/DynamicQuality (the viewer's dynamic resolution): holds the target frame time while
// moving under a pixels x steps cost model, never below its floor, full quality once still.

#include <gtest/gtest.h>

#include <cmath>

#include "scene/DynamicQuality.h"

namespace nebula {
namespace {

// A frame's time: a fixed part plus work proportional to pixels x steps (llvmpipe-like).
double frameMs(const FrameQuality& q, double fullMs, double fixedMs = 5.0)
{
    return fixedMs + fullMs * q.resolutionScale * q.resolutionScale * q.steps / 128.0;
}

TEST(DynamicQuality, HoldsTheTargetWhileMoving)
{
    DynamicQuality dq(80.0, 128);
    double t = 0.0;
    FrameQuality q = dq.quality();
    EXPECT_TRUE(q.full);
    double ms = 0.0;
    for (int i = 0; i < 40; ++i) {
        ms = frameMs(q, 1300.0);  // 1.3 s a full frame, as the default scene at 1280x720 here
        q = dq.update(ms, true, t += ms / 1e3);
    }
    EXPECT_FALSE(q.full);
    // Within the quantisation of the scale (one step of 0.05 changes the cost by ~ 2 x 0.05 / s).
    EXPECT_NEAR(frameMs(q, 1300.0), 80.0, 25.0);
    EXPECT_NEAR(q.steps, 128.0 * std::cbrt(dq.costFraction()), 1.0);
}

TEST(DynamicQuality, NeverBelowItsFloorAndFullOnceStill)
{
    DynamicQuality dq(10.0, 128, 1.0 / 64.0, 0.3);
    FrameQuality q = dq.quality();
    double t = 0.0;
    for (int i = 0; i < 50; ++i) q = dq.update(1000.0, true, t += 0.1);
    EXPECT_DOUBLE_EQ(q.resolutionScale, 0.25);
    EXPECT_EQ(q.steps, 32);
    // Still, but not yet for 0.3 s: still lowered.
    q = dq.update(1000.0, false, t += 0.1);
    EXPECT_FALSE(q.full);
    q = dq.update(1000.0, false, t += 0.25);
    EXPECT_TRUE(q.full);
    EXPECT_DOUBLE_EQ(q.resolutionScale, 1.0);
    EXPECT_EQ(q.steps, 128);
}

TEST(DynamicQuality, AFastSceneStaysAtFullQuality)
{
    DynamicQuality dq(80.0, 96);
    double t = 0.0;
    for (int i = 0; i < 20; ++i) EXPECT_TRUE(dq.update(12.0, true, t += 0.012).full);
    EXPECT_EQ(dq.quality().steps, 96);
}

}  // namespace
}  // namespace nebula
