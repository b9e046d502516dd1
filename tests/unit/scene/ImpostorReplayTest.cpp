// ImpostorReplay (issue 16): the [lod] state of frame N as a function of the flight alone.

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "scene/ImpostorPolicy.h"

namespace nebula {
namespace {

constexpr double kPi = 3.14159265358979323846;

// An orbit of radius 100 about the origin at 1.5 deg a frame, looking at the origin, with up z.
LodCamera orbitCamera(int64_t frame)
{
    const double a = 1.5 * double(frame) * kPi / 180.0;
    LodCamera c;
    c.eye = 100.0 * glm::dvec3(std::sin(a), -std::cos(a), 0.0);
    c.forward = glm::normalize(-c.eye);
    c.up = glm::dvec3(0.0, 0.0, 1.0);
    c.fovYDeg = 50.0;
    c.aspect = 1.5;
    c.viewportHeightPx = 96.0;
    return c;
}

// Nebulae at several distances from the orbit's axis: their sizes change along the orbit, some
// cross the fade, some leave the view.
std::vector<LodSphere> nebulae()
{
    return {{{0.0, 0.0, 0.0}, 3.0},    {{40.0, 0.0, 5.0}, 4.0},  {{-30.0, 20.0, -5.0}, 2.0},
            {{10.0, -60.0, 0.0}, 3.0}, {{0.0, 70.0, 10.0}, 5.0}, {{-50.0, -40.0, 0.0}, 1.5}};
}

LodSettings lod()
{
    LodSettings s;
    s.present = true;
    s.impostorBelowPx = 12.0;
    s.fadePx = 8.0;
    s.hysteresisPx = 3.0;
    s.refreshAngleDeg = 1.0;
    s.refreshesPerFrame = 1;  // a budget that binds: records depend on the frames before
    return s;
}

void expectSameStates(const std::vector<NebulaLodState>& a, const std::vector<NebulaLodState>& b)
{
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].weight, b[i].weight) << i;
        EXPECT_EQ(a[i].impostor.made, b[i].impostor.made) << i;
        EXPECT_EQ(a[i].impostor.frame, b[i].impostor.frame) << i;
        EXPECT_EQ(a[i].impostor.eye, b[i].impostor.eye) << i;
        EXPECT_EQ(a[i].impostor.up, b[i].impostor.up) << i;
        EXPECT_EQ(a[i].impostor.direction, b[i].impostor.direction) << i;
        EXPECT_EQ(a[i].impostor.distance, b[i].impostor.distance) << i;
    }
}

TEST(ImpostorReplay, IsThePolicyCarriedThroughTheWholeFlight)
{
    // One process deciding every frame from 0, as ImpostorManager does in its cull.
    const ImpostorPolicy policy(lod());
    std::vector<NebulaLodState> carried;
    int crossFades = 0, budgetBound = 0;
    for (int64_t f = 0; f <= 40; ++f) {
        const std::vector<ImpostorView> views = viewsFrom(orbitCamera(f), nebulae());
        const std::vector<LodDecision> d = policy.decideFrame(views, carried, f);
        int stale = 0;
        for (size_t i = 0; i < d.size(); ++i) {
            crossFades += d[i].mode == LodMode::CrossFade;
            stale += views[i].visible && d[i].mode != LodMode::Full &&
                     carried[i].impostor.frame != f &&
                     impostorIsStale(carried[i].impostor, views[i], lod());
        }
        budgetBound += stale > 0;
        ImpostorReplay replay(lod(), nebulae());
        const std::vector<LodDecision>& r = replay.decide(f, orbitCamera);
        ASSERT_EQ(r.size(), d.size());
        for (size_t i = 0; i < d.size(); ++i) {
            EXPECT_EQ(r[i].impostorWeight, d[i].impostorWeight) << "frame " << f << " nebula " << i;
            EXPECT_EQ(r[i].capture, d[i].capture) << "frame " << f << " nebula " << i;
            EXPECT_EQ(r[i].mode, d[i].mode);
        }
        expectSameStates(replay.states(), carried);
        EXPECT_EQ(replay.framesDecided(), f + 1);
    }
    // The flight exercises what the replay must reproduce.
    EXPECT_GT(crossFades, 0);
    EXPECT_GT(budgetBound, 0);  // stale impostors left for later frames by the budget
}

TEST(ImpostorReplay, FrameDoesNotDependOnTheFramesAskedBefore)
{
    ImpostorReplay fresh(lod(), nebulae());
    fresh.decide(25, orbitCamera);
    const std::vector<NebulaLodState> expected = fresh.states();

    ImpostorReplay forwards(lod(), nebulae());
    forwards.decide(3, orbitCamera);
    forwards.decide(10, orbitCamera);
    forwards.decide(25, orbitCamera);
    expectSameStates(forwards.states(), expected);

    ImpostorReplay backwards(lod(), nebulae());
    backwards.decide(40, orbitCamera);
    backwards.decide(25, orbitCamera);  // back in the flight: from frame 0 again
    expectSameStates(backwards.states(), expected);

    // The same frame twice decides nothing again.
    const int64_t before = backwards.framesDecided();
    backwards.decide(25, orbitCamera);
    EXPECT_EQ(backwards.framesDecided(), before);
}

TEST(ImpostorReplay, ConsecutiveFramesCostOneDecisionEach)
{
    ImpostorReplay replay(lod(), nebulae());
    replay.decide(100, orbitCamera);
    EXPECT_EQ(replay.framesDecided(), 101);
    for (int64_t f = 101; f <= 110; ++f) replay.decide(f, orbitCamera);
    EXPECT_EQ(replay.framesDecided(), 111);
}

TEST(ImpostorReplay, RecordsTheEyeAndUpOfTheFrameTheImpostorWasMadeIn)
{
    ImpostorReplay replay(lod(), nebulae());
    replay.decide(30, orbitCamera);
    int made = 0;
    for (const NebulaLodState& state : replay.states()) {
        if (!state.impostor.made) continue;
        ++made;
        const LodCamera then = orbitCamera(state.impostor.frame);
        EXPECT_EQ(state.impostor.eye, then.eye);
        EXPECT_EQ(state.impostor.up, then.up);
        EXPECT_LE(state.impostor.frame, 30);
    }
    EXPECT_GT(made, 0);
}

TEST(ImpostorReplay, ViewsCarryFocalLengthAndNoVersion)
{
    const LodCamera camera = orbitCamera(0);
    const std::vector<ImpostorView> views = viewsFrom(camera, nebulae());
    ASSERT_EQ(views.size(), nebulae().size());
    // What ImpostorManager reads from a perspective projection: cot(fov / 2) x height / 2.
    EXPECT_NEAR(views[0].focalPx, 48.0 / std::tan(25.0 * kPi / 180.0), 1e-9);
    for (const ImpostorView& v : views) EXPECT_EQ(v.version, 0u);

    LodCamera ortho = camera;
    ortho.orthoHeight = 20.0;
    EXPECT_NEAR(viewsFrom(ortho, nebulae())[0].focalPx, 96.0 / 20.0, 1e-12);  // 2 / height x h / 2
}

TEST(ImpostorReplay, SphereInViewAgainstTheFrustumPlanes)
{
    LodCamera c;  // at the origin looking along +y, up z, 90 deg tall, 2:1
    c.forward = {0.0, 1.0, 0.0};
    c.up = {0.0, 0.0, 1.0};
    c.fovYDeg = 90.0;
    c.aspect = 2.0;
    EXPECT_TRUE(sphereInView(c, {{0.0, 10.0, 0.0}, 1.0}));
    EXPECT_FALSE(sphereInView(c, {{0.0, -10.0, 0.0}, 1.0}));  // behind
    EXPECT_TRUE(sphereInView(c, {{0.0, -0.5, 0.0}, 1.0}));    // around the eye
    // The top plane is z = y (45 deg): a sphere of radius 1 centred 1.4 away from it (outside)
    // is out, 0.6 away is in.
    const double s = std::sqrt(0.5);
    EXPECT_FALSE(
        sphereInView(c, {glm::dvec3(0.0, 10.0, 10.0) + 1.4 * glm::dvec3(0.0, -s, s), 1.0}));
    EXPECT_TRUE(sphereInView(c, {glm::dvec3(0.0, 10.0, 10.0) + 0.6 * glm::dvec3(0.0, -s, s), 1.0}));
    // Sideways the half-angle is atan(2 tan 45 deg) = 63.4 deg: x = 19 at y = 10 is inside.
    EXPECT_TRUE(sphereInView(c, {{19.0, 10.0, 0.0}, 0.1}));
    EXPECT_FALSE(sphereInView(c, {{21.0, 10.0, 0.0}, 0.1}));

    LodCamera ortho = c;
    ortho.orthoHeight = 4.0;  // 8 wide
    EXPECT_TRUE(sphereInView(ortho, {{4.5, 100.0, 0.0}, 1.0}));
    EXPECT_FALSE(sphereInView(ortho, {{5.5, 100.0, 0.0}, 1.0}));
    EXPECT_FALSE(sphereInView(ortho, {{0.0, 100.0, 3.5}, 1.0}));
}

}  // namespace
}  // namespace nebula
