// ImpostorPolicy along synthetic camera paths: refreshes happen exactly when the turned angle or
// the distance change crosses its threshold, the per-frame budget holds and goes oldest first,
// and the hysteresis keeps a size that jitters at a threshold from changing anything.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "physics/constants.h"
#include "scene/ImpostorPolicy.h"

namespace nebula {
namespace {

// A nebula of radius 1 at the origin, far enough (and the focal length short enough) to be all
// impostor: 2 * 100 / 100 = 2 px, far below impostor_below_px.
ImpostorView farView(const glm::dvec3& eye)
{
    ImpostorView view;
    view.eye = eye;
    view.centre = glm::dvec3(0.0);
    view.radius = 1.0;
    view.focalPx = 100.0;
    return view;
}

glm::dvec3 orbitEye(double degrees, double distance)
{
    const double a = degrees * kPi / 180.0;
    return distance * glm::dvec3(std::cos(a), std::sin(a), 0.0);
}

// The distance at which the unit sphere of farView projects to sizePx.
double distanceForSize(double sizePx, double focalPx = 100.0)
{
    const double t = sizePx / (2.0 * focalPx);  // tan of the half-angle
    return std::sqrt(1.0 + 1.0 / (t * t));
}

TEST(ImpostorPolicy, ProjectedDiameterIsTheSilhouetteConeAndInfiniteInside)
{
    // r = 3, d = 5: the tangent of the half-angle is 3 / 4.
    EXPECT_NEAR(projectedDiameterPx(5.0, 3.0, 100.0), 150.0, 1e-12);
    EXPECT_TRUE(std::isinf(projectedDiameterPx(2.0, 3.0, 100.0)));
    EXPECT_NEAR(projectedDiameterPx(distanceForSize(37.0), 1.0, 100.0), 37.0, 1e-9);
}

// Full resolution is wanted by nebulae drawn in full and by those within preload_px of the fade
// (in view or not); not by a far one, nor by an out-of-view one below the preload size.
TEST(ImpostorPolicy, FullResolutionIsWantedWhenDrawnInFullOrWithinThePreloadSize)
{
    LodSettings lod;  // impostor_below_px 48, fade_px 32, preload_px 16: preload from 32 px
    ImpostorPolicy policy(lod);
    auto decide = [&](double sizePx, bool visible) {
        std::vector<NebulaLodState> states;
        ImpostorView view = farView(glm::dvec3(distanceForSize(sizePx), 0.0, 0.0));
        view.visible = visible;
        return policy.decideFrame({view}, states, 0).front();
    };
    EXPECT_FALSE(decide(20.0, true).wantsFullResolution);   // all impostor, far from the fade
    EXPECT_TRUE(decide(33.0, true).wantsFullResolution);    // impostor, within the preload size
    EXPECT_TRUE(decide(33.0, false).wantsFullResolution);   // the same out of view
    EXPECT_FALSE(decide(31.0, false).wantsFullResolution);  // just below the preload size
    const LodDecision fading = decide(60.0, true);          // between 48 and 80 px: a cross-fade
    EXPECT_EQ(fading.mode, LodMode::CrossFade);
    EXPECT_TRUE(fading.wantsFullResolution);
    EXPECT_NEAR(fading.sizePx, 60.0, 1e-9);
    lod.preloadPx = 0.0;
    ImpostorPolicy noPreload(lod);
    std::vector<NebulaLodState> states;
    EXPECT_FALSE(
        noPreload.decideFrame({farView(glm::dvec3(distanceForSize(40.0), 0.0, 0.0))}, states, 0)
            .front()
            .wantsFullResolution);
}

TEST(ImpostorPolicy, OrbitRefreshesExactlyWhenTheAngleCrossesTheThreshold)
{
    LodSettings lod;  // refresh_angle_deg = 1
    ImpostorPolicy policy(lod);
    std::vector<NebulaLodState> states;
    // 0.3 deg a frame: 0.9 deg since the last capture is not > 1, 1.2 deg is. Captures at frames
    // 0 (the first), 4, 8, ..., 40.
    std::vector<int64_t> captured;
    for (int frame = 0; frame <= 40; ++frame) {
        const auto decisions =
            policy.decideFrame({farView(orbitEye(0.3 * frame, 100.0))}, states, frame);
        ASSERT_EQ(decisions[0].mode, LodMode::Impostor);
        if (decisions[0].capture) captured.push_back(frame);
    }
    std::vector<int64_t> expected;
    for (int frame = 0; frame <= 40; frame += 4) expected.push_back(frame);
    EXPECT_EQ(captured, expected);
}

TEST(ImpostorPolicy, ThresholdAngleIsAParameter)
{
    LodSettings lod;
    lod.refreshAngleDeg = 2.0;  // 2.1 deg (7 frames of 0.3) is the first crossing
    ImpostorPolicy policy(lod);
    std::vector<NebulaLodState> states;
    int count = 0;
    for (int frame = 0; frame <= 42; ++frame)
        count +=
            policy.decideFrame({farView(orbitEye(0.3 * frame, 100.0))}, states, frame)[0].capture;
    EXPECT_EQ(count, 1 + 42 / 7);
}

TEST(ImpostorPolicy, DollyRefreshesWhenTheDistanceFractionIsCrossed)
{
    LodSettings lod;  // refresh_distance_fraction = 0.05
    ImpostorPolicy policy(lod);
    std::vector<NebulaLodState> states;
    // 1 % farther each frame along one line (no turning): 1.01^4 - 1 = 0.041 < 0.05 < 0.051 =
    // 1.01^5 - 1, so every fifth frame.
    std::vector<int64_t> captured;
    for (int frame = 0; frame <= 30; ++frame) {
        const auto d =
            policy.decideFrame({farView({100.0 * std::pow(1.01, frame), 0.0, 0.0})}, states, frame);
        if (d[0].capture) captured.push_back(frame);
    }
    EXPECT_EQ(captured, (std::vector<int64_t>{0, 5, 10, 15, 20, 25, 30}));
}

TEST(ImpostorPolicy, VersionChangeRefreshesAStillCamera)
{
    ImpostorPolicy policy{LodSettings{}};
    std::vector<NebulaLodState> states;
    ImpostorView view = farView({100.0, 0.0, 0.0});
    EXPECT_TRUE(policy.decideFrame({view}, states, 0)[0].capture);
    EXPECT_FALSE(policy.decideFrame({view}, states, 1)[0].capture);
    view.version = 1;  // e.g. the next time step
    EXPECT_TRUE(policy.decideFrame({view}, states, 2)[0].capture);
    EXPECT_FALSE(policy.decideFrame({view}, states, 3)[0].capture);
}

TEST(ImpostorPolicy, BudgetHoldsAndOldestGoFirst)
{
    LodSettings lod;
    lod.refreshesPerFrame = 3;
    ImpostorPolicy policy(lod);
    const int n = 20;
    std::vector<NebulaLodState> states;
    std::vector<int64_t> lastCapture(n, -1);
    for (int frame = 0; frame < 30; ++frame) {
        // A swing of 5 deg a frame: every impostor is stale every frame.
        const glm::dvec3 eye = orbitEye(5.0 * frame, 100.0);
        std::vector<ImpostorView> views;
        for (int i = 0; i < n; ++i) {
            ImpostorView v = farView(eye);
            v.centre = glm::dvec3(0.0, 0.0, 3.0 * i);
            views.push_back(v);
        }
        const auto decisions = policy.decideFrame(views, states, frame);
        int count = 0;
        int64_t oldestLeft = frame, newestTaken = -1;
        for (int i = 0; i < n; ++i) {
            if (decisions[i].capture) {
                ++count;
                newestTaken = std::max(newestTaken, lastCapture[i]);
                lastCapture[i] = frame;
            } else {
                oldestLeft = std::min(oldestLeft, lastCapture[i]);
            }
        }
        if (frame == 0) {
            // No impostor yet: every nebula gets its first one, outside the budget.
            EXPECT_EQ(count, n);
            continue;
        }
        EXPECT_EQ(count, 3) << "frame " << frame;
        // Nothing left waiting was made before something taken this frame.
        EXPECT_LE(newestTaken, oldestLeft) << "frame " << frame;
    }
    // Round-robin through 20 at 3 a frame: no impostor older than ceil(20 / 3) = 7 frames.
    for (int i = 0; i < n; ++i) EXPECT_GE(lastCapture[i], 29 - 7) << "nebula " << i;
}

TEST(ImpostorPolicy, OutOfViewAndFullNebulaeMakeNoImpostor)
{
    LodSettings lod;
    lod.refreshesPerFrame = 0;
    ImpostorPolicy policy(lod);
    std::vector<NebulaLodState> states;
    ImpostorView hidden = farView({100.0, 0.0, 0.0});
    hidden.visible = false;
    ImpostorView close = farView({2.0, 0.0, 0.0});  // 2 * 100 / sqrt(3) = 115 px: full
    const auto d = policy.decideFrame({hidden, close}, states, 0);
    EXPECT_FALSE(d[0].capture);
    EXPECT_EQ(d[1].mode, LodMode::Full);
    EXPECT_FALSE(d[1].capture);
}

// Sizes from a path of the camera: distance per frame -> weight per frame.
std::vector<double> weightsAlong(const std::vector<double>& sizes, const LodSettings& lod)
{
    ImpostorPolicy policy(lod);
    std::vector<NebulaLodState> states;
    std::vector<double> weights;
    for (size_t f = 0; f < sizes.size(); ++f)
        weights.push_back(policy
                              .decideFrame({farView({distanceForSize(sizes[f]), 0.0, 0.0})}, states,
                                           int64_t(f))[0]
                              .impostorWeight);
    return weights;
}

TEST(ImpostorPolicy, HysteresisStopsAJitteringSizeFromFlickering)
{
    LodSettings lod;  // below 48, fade 32, hysteresis 8
    // Grow to all full (90 px), then jitter across the Full/CrossFade border at 80 px by 6 px
    // (less than the 8 px of hysteresis) for 40 frames: after the first step into the fade the
    // weight and the mode must not move.
    std::vector<double> sizes;
    for (double s = 30.0; s <= 90.0; s += 2.0) sizes.push_back(s);
    const size_t jitterStart = sizes.size();
    for (int k = 0; k < 40; ++k) sizes.push_back(k % 2 ? 83.0 : 77.0);
    const std::vector<double> w = weightsAlong(sizes, lod);
    int modeChanges = 0;
    for (size_t f = jitterStart + 1; f < w.size(); ++f) {
        EXPECT_EQ(w[f], w[jitterStart]) << "frame " << f;
        modeChanges += lodModeOf(w[f]) != lodModeOf(w[f - 1]);
    }
    EXPECT_EQ(modeChanges, 0);

    // Without hysteresis the same path flickers between CrossFade and Full every frame: the
    // mechanism, not the path, is what keeps it still.
    lod.hysteresisPx = 0.0;
    const std::vector<double> flicker = weightsAlong(sizes, lod);
    int flickerChanges = 0;
    for (size_t f = jitterStart + 1; f < flicker.size(); ++f)
        flickerChanges += lodModeOf(flicker[f]) != lodModeOf(flicker[f - 1]);
    EXPECT_EQ(flickerChanges, 39);
}

TEST(ImpostorPolicy, WeightIsContinuousAndSpansTheFadeBothWays)
{
    LodSettings lod;
    std::vector<double> sizes;
    for (double s = 20.0; s <= 120.0; s += 0.5) sizes.push_back(s);  // dolly in
    for (double s = 120.0; s >= 20.0; s -= 0.5) sizes.push_back(s);  // and out
    const std::vector<double> w = weightsAlong(sizes, lod);
    for (size_t f = 1; f < w.size(); ++f)
        // The play operator is 1-Lipschitz in the curves, which are 1 / fade_px per pixel.
        EXPECT_LE(std::fabs(w[f] - w[f - 1]), 0.5 / lod.fadePx + 1e-12) << "frame " << f;
    EXPECT_EQ(w.front(), 1.0);
    EXPECT_EQ(w[sizes.size() / 2], 0.0);
    EXPECT_EQ(w.back(), 1.0);
    // Growing, the fade happens hysteresis_px later: at 48 + 8 + 16 = 72 px the weight is 1/2.
    const size_t growingAt72 = size_t((72.0 - 20.0) / 0.5);
    EXPECT_NEAR(w[growingAt72], 0.5, 1e-12);
    // Shrinking, it follows the unshifted curve: at 64 px, 1/2.
    const size_t shrinkingAt64 = sizes.size() / 2 + size_t((120.0 - 64.0) / 0.5);
    EXPECT_NEAR(w[shrinkingAt64], 0.5, 1e-12);
}

TEST(ImpostorPolicy, CameraInsideIsAlwaysFull)
{
    ImpostorPolicy policy{LodSettings{}};
    std::vector<NebulaLodState> states;
    const auto d = policy.decideFrame({farView({0.5, 0.0, 0.0})}, states, 0);
    EXPECT_EQ(d[0].mode, LodMode::Full);
    EXPECT_EQ(d[0].impostorWeight, 0.0);
}

}  // namespace
}  // namespace nebula
