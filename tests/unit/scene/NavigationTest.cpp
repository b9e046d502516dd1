// scene/Navigation (the viewer's camera): the fly speed law across scales (400 pc and 0.01 pc both
// take seconds, a slow frame never overshoots), go-to along a FlightPath FlyTo (ZoomPanPath)
// landing with the target centred at goToDistance, orbit keeping its distance, mouse look,
// name look-up and completion.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>

#include "scene/Navigation.h"
#include "scene/ZoomPanPath.h"

namespace nebula {
namespace {

NavigationTarget star(const glm::dvec3& at, const std::string& name = "star")
{
    NavigationTarget t;
    t.name = name;
    t.centre = at;
    t.nebula = false;
    return t;
}

NavigationTarget nebula(const std::string& name, const std::string& id, const glm::dvec3& at,
                        double radius)
{
    NavigationTarget t;
    t.name = name;
    t.catalog = id;
    t.centre = at;
    t.radiusPc = radius;
    return t;
}

CameraPose looking(const glm::dvec3& eye, const glm::dvec3& at)
{
    return CameraPose{eye, at, glm::dvec3(0, 0, 1)};
}

// Seconds of flying straight at a star from `distance` until 1% of it is left, at 30 fps.
double secondsToClose(double distance)
{
    const glm::dvec3 s(0.0, 412.0, 0.0);  // far from the origin, as Orion is
    const glm::dvec3 eye = s - glm::dvec3(0.0, distance, 0.0);
    Navigator nav(looking(eye, s), 50.0, {star(s)});
    NavigationInput in;
    in.forward = 1.0;
    double t = 0.0;
    while (glm::length(nav.eye() - s) > 0.01 * distance && t < 100.0) {
        nav.update(1.0 / 30.0, in);
        t += 1.0 / 30.0;
    }
    return t;
}

TEST(Navigation, SpeedIsProportionalToTheDistanceToTheNearestSurface)
{
    EXPECT_DOUBLE_EQ(flySpeed(400.0) / flySpeed(0.01), 40000.0);
    EXPECT_DOUBLE_EQ(flySpeed(1.0), 1.0 / Navigator::kSecondsToSurface);
    EXPECT_DOUBLE_EQ(flySpeed(0.0), Navigator::kMinDistancePc / Navigator::kSecondsToSurface);
    EXPECT_DOUBLE_EQ(flySpeed(1e9), Navigator::kMaxDistancePc / Navigator::kSecondsToSurface);
}

TEST(Navigation, CrossingFourHundredParsecsAndAHundredthOfOneTakeTheSameFewSeconds)
{
    // Exponential approach, d(t) = d0 exp(-t / tau): ln(100) tau = 4.6 s whatever d0 is (the
    // 30 fps steps make it 4.6 s to within a frame or two).
    const double far = secondsToClose(400.0), near = secondsToClose(0.01);
    EXPECT_NEAR(far, std::log(100.0) * Navigator::kSecondsToSurface, 0.2);
    EXPECT_NEAR(near, far, 1.0 / 15.0);
}

TEST(Navigation, ASlowFrameNeverThrowsTheCameraThroughASurface)
{
    const glm::dvec3 s(10.0, 0.0, 0.0);
    Navigator nav(looking(glm::dvec3(0.0), s), 50.0, {star(s)});
    NavigationInput in;
    in.forward = 1.0;
    // Each five-second frame goes at most half of the way left (down to kMinDistancePc, where a
    // star may be passed: it is not a wall).
    double left = s.x;
    for (int i = 0; i < 20; ++i) {
        nav.update(5.0, in);
        ASSERT_LT(nav.eye().x, s.x);
        ASSERT_NEAR(s.x - nav.eye().x, 0.5 * left, 1e-9 * left);
        left = s.x - nav.eye().x;
    }
}

TEST(Navigation, NearestSurfaceOfNebulaeAndStars)
{
    const std::vector<NavigationTarget> targets = {nebula("a", "", glm::dvec3(0.0), 10.0),
                                                   star(glm::dvec3(100.0, 0.0, 0.0))};
    EXPECT_DOUBLE_EQ(nearestSurfaceDistance(glm::dvec3(0.0, 30.0, 0.0), targets), 20.0);
    // Inside the nebula: a tenth of its radius.
    EXPECT_DOUBLE_EQ(nearestSurfaceDistance(glm::dvec3(0.0, 3.0, 0.0), targets), 1.0);
    EXPECT_DOUBLE_EQ(nearestSurfaceDistance(glm::dvec3(99.5, 0.0, 0.0), targets), 0.5);
    EXPECT_DOUBLE_EQ(nearestSurfaceDistance(glm::dvec3(100.0, 0.0, 0.0), targets),
                     Navigator::kMinDistancePc);
    EXPECT_DOUBLE_EQ(nearestSurfaceDistance(glm::dvec3(0.0), {}), Navigator::kMaxDistancePc);
}

TEST(Navigation, MouseLookTurnsByTheAngleAsked)
{
    Navigator nav(looking(glm::dvec3(0.0), glm::dvec3(0, 1, 0)), 50.0, {});
    NavigationInput in;
    in.yawDegrees = 10.0;  // to the right: +x when looking along +y with z up
    nav.update(0.0, in);
    EXPECT_NEAR(nav.forward().x, std::sin(glm::radians(10.0)), 1e-12);
    EXPECT_NEAR(nav.forward().y, std::cos(glm::radians(10.0)), 1e-12);
    in = {};
    in.pitchDegrees = 20.0;
    nav.update(0.0, in);
    EXPECT_NEAR(nav.forward().z, std::sin(glm::radians(20.0)), 1e-12);
    EXPECT_NEAR(glm::dot(nav.forward(), nav.up()), 0.0, 1e-12);
}

// Runs the go-to in progress to its end at 30 fps; returns the largest distance to the target.
double flyGoTo(Navigator& nav, const glm::dvec3& target)
{
    double farthest = 0.0;
    for (int i = 0; i < 10000 && nav.mode() == NavigationMode::GoTo; ++i) {
        nav.update(1.0 / 30.0, {});
        farthest = std::max(farthest, glm::length(nav.eye() - target));
    }
    return farthest;
}

TEST(Navigation, GoToLandsWithTheTargetCentredAtItsViewingDistance)
{
    const glm::dvec3 m42(-56.0, 390.0, -20.0), tiny(0.0, 412.0, 0.3);
    const std::vector<NavigationTarget> targets = {nebula("Orion Nebula", "M42", m42, 12.0),
                                                   nebula("proplyd", "", tiny, 0.005)};
    const glm::dvec3 sun(0.0);
    Navigator nav(looking(sun, glm::dvec3(1, 0, 0)), 50.0, targets);
    nav.goTo(0);
    ASSERT_EQ(nav.mode(), NavigationMode::GoTo);
    ASSERT_NE(nav.goToFlight(), nullptr);
    // The flight starts where the camera is.
    EXPECT_NEAR(glm::length(nav.goToFlight()->at(0.0).eye - sun), 0.0, 1e-12);
    const double seconds = nav.goToDuration();
    EXPECT_GE(seconds, 1.0);
    EXPECT_LE(seconds, 8.0);
    flyGoTo(nav, m42);
    EXPECT_EQ(nav.mode(), NavigationMode::Orbit);
    EXPECT_EQ(nav.selected(), 0);
    const double w1 = goToDistance(12.0, 50.0);
    EXPECT_NEAR(glm::length(nav.eye() - m42), w1, 1e-9 * w1);
    EXPECT_GT(glm::dot(nav.forward(), glm::normalize(m42 - nav.eye())), 1.0 - 1e-12);
    // Approached from where the camera was: the Sun is behind it.
    EXPECT_GT(glm::dot(nav.forward(), glm::normalize(m42 - sun)), 1.0 - 1e-9);

    // Then across four orders of magnitude, to a 0.005 pc object 25 pc away.
    nav.goTo(1, false);
    flyGoTo(nav, tiny);
    EXPECT_EQ(nav.mode(), NavigationMode::Fly);
    const double w2 = goToDistance(0.005, 50.0);
    EXPECT_NEAR(glm::length(nav.eye() - tiny), w2, 1e-6 * w2);
    EXPECT_GT(glm::dot(nav.forward(), glm::normalize(tiny - nav.eye())), 1.0 - 1e-9);
}

TEST(Navigation, GoToFollowsTheZoomPanPathOutAndBackIn)
{
    // Two objects of the same size side by side, far apart against their size: van Wijk & Nuij
    // zoom out to pan, so the camera goes far beyond both ends' distance, and the trip's length
    // is ZoomPanPath's.
    const glm::dvec3 a(0.0), b(100.0, 0.0, 0.0);
    const std::vector<NavigationTarget> targets = {nebula("a", "", a, 1.0),
                                                   nebula("b", "", b, 1.0)};
    const double w = goToDistance(1.0, 50.0);
    Navigator nav(looking(a - glm::dvec3(0, w, 0), a), 50.0, targets);
    nav.goTo(1);
    const double farthest = flyGoTo(nav, b);
    EXPECT_GT(farthest, 10.0 * w);
    EXPECT_NEAR(glm::length(nav.eye() - b), w, 1e-9 * w);
    // A pure zoom of the same ratio is shorter in the metric than zoom + pan, so it is quicker.
    const double panLength = ZoomPanPath(w, w, 100.0).length();
    EXPECT_DOUBLE_EQ(goToSeconds(panLength), std::min(8.0, std::max(1.0, 0.8 * panLength)));
}

TEST(Navigation, OrbitKeepsTheDistanceAndZoomsGeometrically)
{
    const glm::dvec3 c(5.0, 400.0, 1.0);
    Navigator nav(looking(c - glm::dvec3(0.0, 2.0, 0.0), c), 50.0, {nebula("n", "", c, 0.5)});
    nav.orbit(0);
    NavigationInput in;
    in.yawDegrees = 30.0;
    in.pitchDegrees = -15.0;
    for (int i = 0; i < 20; ++i) nav.update(1.0 / 30.0, in);
    EXPECT_NEAR(glm::length(nav.eye() - c), 2.0, 1e-12);
    EXPECT_GT(glm::dot(nav.forward(), glm::normalize(c - nav.eye())), 1.0 - 1e-12);
    in = {};
    in.forward = 1.0;  // zoom in for one second
    for (int i = 0; i < 30; ++i) nav.update(1.0 / 30.0, in);
    EXPECT_NEAR(glm::length(nav.eye() - c), 2.0 * std::exp(-Navigator::kOrbitZoomPerSecond), 1e-12);
}

TEST(Navigation, NamesAndIdsAreFoundAndCompleted)
{
    const std::vector<NavigationTarget> t = {nebula("Orion Nebula", "M42", glm::dvec3(0), 1),
                                             nebula("De Mairan's Nebula", "M43", glm::dvec3(0), 1),
                                             nebula("Horsehead", "B33", glm::dvec3(0), 1),
                                             star(glm::dvec3(1), "theta1 Ori C")};
    EXPECT_EQ(findTarget(t, "m43"), 1);
    EXPECT_EQ(findTarget(t, "horse"), 2);
    EXPECT_EQ(findTarget(t, "THETA1"), 3);
    EXPECT_EQ(findTarget(t, "nothing"), -1);
    EXPECT_EQ(findTarget(t, ""), -1);
    EXPECT_EQ(completeTargetName(t, "m4"), "M4");
    EXPECT_EQ(completeTargetName(t, "hor"), "Horsehead");
    EXPECT_EQ(completeTargetName(t, "zz"), "zz");
    Navigator nav(looking(glm::dvec3(0, -5, 0), glm::dvec3(0)), 50.0, t);
    EXPECT_EQ(nav.nextNebula(), 0);
    nav.orbit(2);
    EXPECT_EQ(nav.nextNebula(), 0);  // past the star, cyclically
}

TEST(Navigation, ClickingPicksTheFirstObjectUnderThePointer)
{
    const CameraPose pose = looking(glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    const std::vector<NavigationTarget> t = {nebula("far", "", glm::dvec3(0, 100, 0), 20.0),
                                             nebula("near", "", glm::dvec3(0, 30, 0), 2.0),
                                             star(glm::dvec3(30, 100, 0), "star"),
                                             nebula("around", "", glm::dvec3(0, 0, 0.5), 5.0)};
    EXPECT_EQ(pickTarget(t, pose, 50.0, 1.5, 0.0, 0.0), 1);  // near is in front of far
    // A point where only far is: 5 degrees up (inside far's 11.5 degree radius, outside
    // near's 3.8).
    const double up5 = std::tan(glm::radians(5.0)) / std::tan(glm::radians(25.0));
    EXPECT_EQ(pickTarget(t, pose, 50.0, 1.5, 0.0, up5), 0);
    // The star, where projectToView puts it, and not half a degree beside it.
    const glm::dvec2 at = *projectToView(t[2].centre, pose, 50.0, 1.5);
    EXPECT_NEAR(at.x, (30.0 / 100.0) / (std::tan(glm::radians(25.0)) * 1.5), 1e-12);
    EXPECT_EQ(pickTarget(t, pose, 50.0, 1.5, at.x, at.y), 2);
    EXPECT_EQ(pickTarget(t, pose, 50.0, 1.5, at.x, at.y + 0.01, 0.5), 2);  // 0.27 deg off
    EXPECT_EQ(pickTarget(t, pose, 50.0, 1.5, at.x, at.y + 0.1, 0.5),
              -1);                                                       // 2.7 deg off, beside far
    EXPECT_EQ(pickTarget(t, pose, 50.0, 1.5, -0.99, -0.99), -1);         // nothing down there
    EXPECT_FALSE(projectToView(glm::dvec3(0, -1, 0), pose, 50.0, 1.5));  // behind
}

TEST(Navigation, TargetsOfASceneIncludeItsCatalogueStarsAndTheSun)
{
    const std::string csv = std::string(NEBULA_TEST_OUTPUT_DIR) + "/navigation_stars.csv";
    std::ofstream(csv) << "name,ra,dec,parallax_mas,vmag,bv\n"
                          "Near,0,0,100,5.0,0.6\n"    // 10 pc along +x
                          "Faint,90,0,100,9.0,0.6\n"  // below mag_limit
                          "Far,0,0,,3.0,0.6\n";       // no parallax: at infinity
    Scene scene;
    scene.stars.present = true;
    scene.stars.catalog = csv;
    scene.stars.magLimit = 7.0;
    NebulaSettings n;
    n.name = "cloud";
    n.position = glm::dvec3(0, 50, 0);
    n.sizePc = 2.0;
    n.rotationDegrees = glm::dvec3(0, 0, 90);
    NebulaStarSettings inner;
    inner.name = "exciting";
    inner.offsetPc = glm::dvec3(0.5, 0, 0);  // turned by 90 deg about z: along +y
    n.stars.push_back(inner);
    scene.nebulae.push_back(n);
    const std::vector<NavigationTarget> t = navigationTargets(scene);
    ASSERT_EQ(t.size(), 4u);  // cloud, exciting, Near, Sun
    EXPECT_TRUE(t[0].nebula);
    EXPECT_DOUBLE_EQ(t[0].radiusPc, std::sqrt(3.0));
    EXPECT_NEAR(glm::length(t[1].centre - glm::dvec3(0, 50.5, 0)), 0.0, 1e-12);
    EXPECT_EQ(t[2].name, "Near");
    EXPECT_NEAR(glm::length(t[2].centre - glm::dvec3(10, 0, 0)), 0.0, 1e-9);
    EXPECT_EQ(t[3].name, "Sun");
    // 2 pc from the catalogue star, it is what sets the speed.
    EXPECT_NEAR(nearestSurfaceDistance(glm::dvec3(12, 0, 0), t), 2.0, 1e-9);
}

}  // namespace
}  // namespace nebula
