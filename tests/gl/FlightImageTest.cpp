// A scripted flight (tests/scenes/flight.toml: spline, fly_to across a 5x change of scale, orbit,
// keyed exposure and fov) rendered frame by frame through SceneRenderer as `nebula render` does,
// each frame compared with its reference tests/reference/flight_<frame>.png. The references pin
// the camera path end to end: a wrong key resolution, ease, zoom-pan or orbit moves the nebulae
// by many pixels. Regenerate (and say why in the commit) with
//   NEBULA_UPDATE_REFERENCES=1 ctest --test-dir build -L gl -R FlightImage

#include <gtest/gtest.h>

#include "GlTestSupport.h"
#include "render/core/SceneRenderer.h"

namespace nebula::test {
namespace {

// Tolerances: SceneReferenceTolerance (GlTestSupport.h), those of SceneImageTest and for the same
// reasons.
TEST(FlightImage, EveryFrameMatchesItsReference)
{
    ASSERT_TRUE(haveGlContext());
    const Scene scene = loadTestScene("scenes/flight.toml");
    ASSERT_EQ(scene.animation.frames, 8);
    SceneRenderer renderer(scene);
    bool rewritten = false;
    for (int frame = 0; frame < scene.animation.frames; ++frame)
        rewritten |= expectMatchesSceneReference("flight_" + std::to_string(frame),
                                                 renderer.render(frame).ldr);
    // Comparing just-written references with themselves would prove nothing.
    if (rewritten) GTEST_SKIP() << "references rewritten (NEBULA_UPDATE_REFERENCES): flight_*";
}

}  // namespace
}  // namespace nebula::test
