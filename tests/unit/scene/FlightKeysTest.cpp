// [flight] and [[flight.key]] (SceneSchemaFlight.cpp, SceneFlightLoader.cpp): keys resolve into
// the positions they describe (given, on the sky, near a named nebula at a distance in radii on
// the side facing the Sun, where an orbit ends), what a key leaves out comes from the key before,
// the frame count follows the flight, and bad flights are errors at their file:line:col naming
// the key.

#include <gtest/gtest.h>

#include <fstream>
#include <glm/geometric.hpp>
#include <string>

#include "SceneTestUtil.h"
#include "physics/coordinates.h"
#include "scene/FlightPath.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

using test::allErrors;

const std::string kBase =
    "[camera]\nposition = [0.0, -50.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\n"
    "[[nebula]]\nname = \"cloud\"\nposition = [100.0, 200.0, -50.0]\nsize_pc = 8.0\n"
    "[[star]]\nname = \"beacon\"\nposition = [10.0, 0.0, 0.0]\nabs_mag = 0.0\n";

SceneLoadResult load(const std::string& tables)
{
    return loadSceneString(kBase + tables, "flight.toml");
}

std::string firstError(const SceneLoadResult& r)
{
    return r.errors.empty() ? std::string("(no errors)") : r.errors[0].format();
}

// Exact doubles: the loader computes these with the same operations.
constexpr double kPc = 1e-12;

TEST(FlightKeys, KeysResolveAndInheritFromTheKeyBefore)
{
    const SceneLoadResult r = load(
        "[animation]\nframes_per_second = 10\n[flight]\n"
        "[[flight.key]]\ntime_s = 0\nlook_at_name = \"cloud\"\nfov_deg = 30\n"
        "[[flight.key]]\ntime_s = 1.5\nnear = \"cloud\"\nnear_distance_radii = 3\nsegment = "
        "\"fly_to\"\n"
        "[[flight.key]]\ntime_s = 2\nnear = \"beacon\"\nnear_distance_pc = 0.05\nnear_side = "
        "\"away\"\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const std::vector<FlightKey>& keys = r.scene.flight.keys;
    ASSERT_EQ(keys.size(), 3u);
    // key 0: the [camera] eye, looking at the nebula by name.
    EXPECT_EQ(keys[0].eye, glm::dvec3(0.0, -50.0, 0.0));
    EXPECT_EQ(keys[0].lookAt, glm::dvec3(100.0, 200.0, -50.0));
    EXPECT_EQ(keys[0].fovDegrees, 30.0);
    // key 1: 3 radii (12 pc) from the cloud's centre towards the Sun, looking at it; fov kept.
    const glm::dvec3 centre(100.0, 200.0, -50.0);
    EXPECT_NEAR(glm::length(keys[1].eye - centre), 12.0, kPc);
    EXPECT_NEAR(glm::length(keys[1].eye), glm::length(centre) - 12.0, kPc);
    EXPECT_EQ(keys[1].lookAt, centre);
    EXPECT_EQ(keys[1].fovDegrees, 30.0);
    EXPECT_EQ(keys[1].segment, FlightSegmentKind::FlyTo);
    // key 2: 0.05 pc beyond the star, on the side away from the Sun.
    EXPECT_NEAR(keys[2].eye.x, 10.05, kPc);
    EXPECT_EQ(keys[2].lookAt, glm::dvec3(10.0, 0.0, 0.0));
    // 2 s at 10 frames/s: frames 0..20.
    EXPECT_EQ(r.scene.animation.frames, 21);
}

TEST(FlightKeys, SkyPlacementAndOrbitEnd)
{
    const SceneLoadResult r = load(
        "[flight]\n"
        "[[flight.key]]\ntime_s = 0\nra = \"05h35m17.3s\"\ndec = \"-05d23m28s\"\ndistance_pc = "
        "300\n"
        "look_at = [0.0, 0.0, 0.0]\nsegment = \"orbit\"\norbit_deg = 90\norbit_axis = [0.0, 0.0, "
        "2.0]\n"
        "[[flight.key]]\ntime_s = 3\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    const std::vector<FlightKey>& keys = r.scene.flight.keys;
    const glm::dvec3 onSky = positionPcFromRaDec(83.82208333333333, -5.391111111111111, 300.0);
    EXPECT_NEAR(glm::length(keys[0].eye - onSky), 0.0, 1e-9);
    EXPECT_EQ(keys[0].orbitCentre, glm::dvec3(0.0));
    EXPECT_NEAR(glm::length(keys[0].orbitAxis - glm::dvec3(0.0, 0.0, 1.0)), 0.0, 1e-15);
    // The next key starts where the orbit ends, looking at its centre, at the same distance.
    EXPECT_EQ(keys[1].eye, orbitEndEye(keys[0]));
    EXPECT_EQ(keys[1].lookAt, glm::dvec3(0.0));
    EXPECT_NEAR(glm::length(keys[1].eye), 300.0, 1e-9);
    EXPECT_EQ(r.scene.animation.frames, 91);  // 3 s at the default 30 frames/s
}

TEST(FlightKeys, CameraFilePlaysBackItsRows)
{
    const std::string path = std::string(NEBULA_TEST_OUTPUT_DIR) + "/flight_keys_camera.csv";
    {
        std::ofstream out(path);
        out << "time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_"
               "deg\n"
               "0,0,-10,0,0,1,0,0,0,1,40\n0.5,0,-9,0,0,1,0,0,0,1,40\n";
    }
    const SceneLoadResult r = load("[flight]\ncamera_file = \"" + path + "\"\n");
    ASSERT_TRUE(r.ok()) << allErrors(r);
    ASSERT_EQ(r.scene.flight.samples.size(), 2u);
    EXPECT_EQ(r.scene.animation.frames, 16);  // 0.5 s at 30 frames/s: frames 0..15
}

struct BadFlight {
    const char* name;
    std::string tables;
    std::string expected;  // the whole first error
};

TEST(FlightKeys, BadFlightsAreErrorsAtTheirPlace)
{
    // kBase is 11 lines: the [flight] table starts on line 12.
    const std::string two =
        "[[flight.key]]\ntime_s = 0\n[[flight.key]]\ntime_s = 1\nposition = [0.0, -40.0, 0.0]\n";
    const BadFlight cases[] = {
        {"time order",
         "[flight]\n[[flight.key]]\ntime_s = 2\n[[flight.key]]\ntime_s = 1\nposition = [0.0, "
         "-40.0, 0.0]\n",
         "flight.toml:16:10: flight.key[1].time_s: expected a time after the previous key's 2.0 s, "
         "got 1.0 s "
         "(keys in increasing time)"},
        {"unknown name",
         "[flight]\n[[flight.key]]\ntime_s = 0\n[[flight.key]]\ntime_s = 1\nnear = "
         "\"clowd\"\nnear_distance_pc = 3\n",
         "flight.toml:17:8: flight.key[1].near: expected a nebula or star of the scene or a "
         "catalogue id, got "
         "\"clowd\"; did you mean \"cloud\"?"},
        {"zero length", "[flight]\n[[flight.key]]\ntime_s = 0\n[[flight.key]]\ntime_s = 1\n",
         "flight.toml:15:1: flight.key[1]: expected the camera to move, turn or zoom between "
         "key[0] and this key, "
         "got the same eye, look_at, up, roll and fov (a zero-length segment)"},
        {"fov", "[flight]\n" + two + "fov_deg = 200\n",
         "flight.toml:18:11: flight.key[1].fov_deg: expected a number from 0.01 to 179, got 200"},
        {"near without distance",
         "[flight]\n[[flight.key]]\ntime_s = 0\n[[flight.key]]\ntime_s = 1\nnear = \"cloud\"\n",
         "flight.toml:17:8: flight.key[1].near: expected near_distance_pc or near_distance_radii "
         "with near, got neither"},
        {"two placements", "[flight]\n" + two + "near = \"cloud\"\nnear_distance_pc = 2\n",
         "flight.toml:18:8: flight.key[1].near: expected one way of placing the eye, got "
         "'position' and 'near'; give "
         "one of 'position', 'ra'/'dec', 'galactic_l_deg'/'galactic_b_deg' or 'near'"},
        {"one key", "[flight]\n[[flight.key]]\ntime_s = 0\n",
         "flight.toml:12:1: flight: expected at least 2 [[flight.key]]s (or a camera_file), got 1"},
        {"frames beyond the end", "[animation]\nframes = 40\n[flight]\n" + two,
         "flight.toml:13:10: animation.frames: expected at most 31 frames (the flight ends at 1.0 "
         "s, frame 30 at 30.0 "
         "frames/s), got 40"},
        {"through a star",
         "[flight]\n[[flight.key]]\ntime_s = 0\n[[flight.key]]\ntime_s = 1\nposition = [10.0, 0.0, "
         "0.0]\n"
         "look_at = [20.0, 0.0, 0.0]\n",
         "flight.toml:12:1: flight: expected the flight to pass beside star 'beacon', got the eye "
         "on it at t = 1.0 s "
         "(between key[0] and key[1]); move the keys or give near_distance_pc"},
        {"star radius",
         "[flight]\n[[flight.key]]\ntime_s = 0\n[[flight.key]]\ntime_s = 1\nnear = "
         "\"beacon\"\nnear_distance_radii = 2\n",
         "flight.toml:18:23: flight.key[1].near_distance_radii: expected near_distance_pc for star "
         "'beacon' (a star has no "
         "radius)"},
        {"orbit keys without orbit", "[flight]\n" + two + "orbit_deg = 30\n",
         "flight.toml:18:13: flight.key[1].orbit_deg: expected orbit_deg only with segment = "
         "\"orbit\", got segment = "
         "\"spline\""},
        {"position after orbit",
         "[flight]\n[[flight.key]]\ntime_s = 0\nsegment = \"orbit\"\norbit_deg = 30\n" +
             std::string("[[flight.key]]\ntime_s = 1\nposition = [1.0, 2.0, 3.0]\n"),
         "flight.toml:19:12: flight.key[1].position: expected no eye placement on the key after an "
         "orbit segment (it "
         "starts where the orbit ends), got 'position'"},
        {"orbit and animation orbit", "[animation]\norbit_deg = 90\n[flight]\n" + two,
         "flight.toml:13:13: animation.orbit_deg: expected no orbit_deg with a [flight] (both "
         "would move the camera); "
         "use a flight key with segment = \"orbit\""},
        {"missing time",
         "[flight]\n[[flight.key]]\nposition = [1.0, 2.0, 3.0]\n[[flight.key]]\ntime_s = 1\n",
         "flight.toml:13:1: flight.key[0]: missing required key 'time_s' in [[flight.key]]"},
    };
    for (const BadFlight& c : cases) {
        const SceneLoadResult r = load(c.tables);
        EXPECT_FALSE(r.ok()) << c.name;
        EXPECT_EQ(firstError(r), c.expected) << c.name << "\nall: " << allErrors(r);
    }
}

}  // namespace
}  // namespace nebula
