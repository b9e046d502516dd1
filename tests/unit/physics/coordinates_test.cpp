// RA/Dec parsing, the ICRS <-> galactic rotation, and positions from RA/Dec and parallax.

#include "physics/coordinates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <string>

using namespace nebula;

namespace {

// Angular separation in degrees (robust for the wrap at 0/360 deg and near the poles).
double separationDeg(double lon1, double lat1, double lon2, double lat2)
{
    const glm::dvec3 a = unitVectorFromLonLat(lon1, lat1), b = unitVectorFromLonLat(lon2, lat2);
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / M_PI;
}

void expectRa(const std::string& text, double degrees)
{
    const AngleParse r = parseRightAscension(text);
    ASSERT_TRUE(r.ok) << text << ": " << r.error;
    // Every accepted spelling is exact arithmetic on short decimals: only rounding remains.
    EXPECT_NEAR(r.value, degrees, 1e-9) << text;
    EXPECT_TRUE(r.error.empty()) << text;
}

void expectDec(const std::string& text, double degrees)
{
    const AngleParse r = parseDeclination(text);
    ASSERT_TRUE(r.ok) << text << ": " << r.error;
    EXPECT_NEAR(r.value, degrees, 1e-9) << text;
}

// A rejected angle names the text it was given and says what is wrong with it.
void expectRaError(const std::string& text, const std::string& fragment)
{
    const AngleParse r = parseRightAscension(text);
    EXPECT_FALSE(r.ok) << text << " parsed as " << r.value;
    EXPECT_NE(r.error.find("right ascension \"" + text + "\""), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(fragment), std::string::npos) << "'" << text << "': " << r.error;
}

void expectDecError(const std::string& text, const std::string& fragment)
{
    const AngleParse r = parseDeclination(text);
    EXPECT_FALSE(r.ok) << text << " parsed as " << r.value;
    EXPECT_NE(r.error.find("declination \"" + text + "\""), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(fragment), std::string::npos) << "'" << text << "': " << r.error;
}

}  // namespace

TEST(Coordinates, ParsesRightAscensionSpellings)
{
    const double m42 = (5.0 + 35.0 / 60.0 + 17.3 / 3600.0) * 15.0;
    expectRa("05h35m17.3s", m42);
    expectRa("5h35m17.3s", m42);
    expectRa("05h 35m 17.3s", m42);
    expectRa("05h35m17.3", m42);  // unit of the last field implied
    expectRa("05:35:17.3", m42);
    expectRa("05 35 17.3", m42);
    expectRa("  05:35:17.3  ", m42);
    expectRa("+05:35:17.3", m42);
    expectRa("5h35m", 83.75);
    expectRa("05:35", 83.75);
    expectRa("5h", 75.0);
    expectRa("5.5h", 82.5);
    expectRa("83.8221", 83.8221);  // a bare number is degrees
    expectRa("83.8221d", 83.8221);
    expectRa("83.8221\xC2\xB0", 83.8221);
    expectRa("83d49m", 83.0 + 49.0 / 60.0);
    expectRa("0", 0.0);
    expectRa("0h0m0s", 0.0);
    expectRa("23h59m59.99s", (24.0 - 0.01 / 3600.0) * 15.0);
    expectRa("359.999", 359.999);
}

TEST(Coordinates, ParsesDeclinationSpellings)
{
    const double m42 = -(5.0 + 23.0 / 60.0 + 28.0 / 3600.0);
    expectDec("-05d23m28s", m42);
    expectDec(
        "-05\xC2\xB0"
        "23'28\"",
        m42);
    expectDec(
        "-05\xC2\xB0"
        "23\xE2\x80\xB2"
        "28\xE2\x80\xB3",
        m42);  // prime, double prime
    expectDec(
        "-05\xC2\xB0"
        "23'28''",
        m42);  // two apostrophes
    expectDec("-5:23:28", m42);
    expectDec("-5 23 28", m42);
    expectDec("- 5d 23m 28s", m42);
    expectDec("+22d00m52.2s", 22.0 + 52.2 / 3600.0);
    expectDec("22d00m52.2s", 22.0 + 52.2 / 3600.0);
    expectDec("-5.3911", -5.3911);
    expectDec("-5.3911d", -5.3911);
    // The sign belongs to the whole angle, so a southern angle under one degree stays south.
    expectDec("-00d30m00s", -0.5);
    expectDec("-0:30", -0.5);
    expectDec("90", 90.0);
    expectDec("-90d", -90.0);
    expectDec("0", 0.0);
}

TEST(Coordinates, RejectsBadRightAscensionWithReasons)
{
    expectRaError("25h", "hours must be 0-23, got 25");
    expectRaError("24h", "hours must be 0-23");
    expectRaError("24:00:00", "hours must be 0-23");
    expectRaError("05h61m", "minutes must be below 60, got 61");
    expectRaError("05h30m60s", "seconds must be below 60");
    expectRaError("abc", "unexpected 'a' at position 1");
    expectRaError("", "empty");
    expectRaError("   ", "empty");
    expectRaError("35m17s", "minutes without hours");
    expectRaError("17s", "seconds without hours");
    expectRaError("5h17s", "seconds without minutes");
    expectRaError("5h5h", "out of order");
    expectRaError("5m3h", "minutes without hours");
    expectRaError("5.5h30m", "only the last field may have a decimal fraction");
    expectRaError("-5h", "cannot be negative");
    expectRaError("-83.8", "cannot be negative");
    expectRaError("360", "below 360 degrees");
    expectRaError("1:2:3:4", "too many fields");
    expectRaError("05:35h", "mixes ':'");
    expectRaError("05:", "missing after ':'");
    expectRaError("1e2", "unexpected 'e'");
    expectRaError("nan", "unexpected 'n'");
    expectRaError("5h35m17.3s extra", "unexpected 'e'");
    expectRaError("5..5", "unexpected '.'");
    expectRaError("05h35m17.3s5", "too many fields");
    const AngleParse tooLong = parseRightAscension(std::string(1000, '1'));
    EXPECT_FALSE(tooLong.ok);
    EXPECT_NE(tooLong.error.find("too long"), std::string::npos) << tooLong.error;
    EXPECT_LT(tooLong.error.size(), 200u);  // the message does not repeat 1000 bytes
}

TEST(Coordinates, RejectsBadDeclinationWithReasons)
{
    expectDecError("-95d", "must be within -90..+90 degrees, got -95");
    expectDecError("90d00m01s", "within -90..+90");
    expectDecError("+91", "within -90..+90");
    expectDecError("-05d61m", "arcminutes must be below 60, got 61");
    expectDecError("-05d23m60s", "arcseconds must be below 60");
    expectDecError("23'28\"", "arcminutes without degrees");
    expectDecError("5d28s", "arcseconds without arcminutes");
    expectDecError("5h", "cannot be given in hours");
    expectDecError("abc", "unexpected 'a'");
    expectDecError("", "empty");
    expectDecError("--5", "unexpected '-' at position 2");
    expectDecError("-5\xC2\xA7", "byte 0xC2");  // section sign: not an angle mark
}

TEST(Coordinates, RotationMatchesHipparcosMatrixAndIsOrthonormal)
{
    // Hipparcos vol. 1 (ESA 1997) eq. 1.5.11, A_G' rows, printed to 10 decimals.
    const double published[3][3] = {{-0.0548755604, -0.8734370902, -0.4838350155},
                                    {+0.4941094279, -0.4448296300, +0.7469822445},
                                    {-0.8676661490, -0.1980763734, +0.4559837762}};
    const glm::dmat3& m = icrsToGalacticRotation();
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
            // Printed rounding is 5e-11; the matrix is defined by the same three angles, so
            // anything larger would be a wrong construction (a swapped axis is off by ~1).
            EXPECT_NEAR(m[col][row], published[row][col], 1e-10) << row << "," << col;
        }
    }
    const glm::dmat3 identity = m * glm::transpose(m);
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
            // Built from normalised and crossed vectors: orthonormal to a few ulps.
            EXPECT_NEAR(identity[col][row], row == col ? 1.0 : 0.0, 1e-15);
        }
    }
    EXPECT_NEAR(glm::determinant(m), 1.0, 1e-15);  // a rotation, not a reflection
}

TEST(Coordinates, GalacticCentreAndPoles)
{
    // (266.405, -28.936) is the galactic centre direction to the 0.001 deg the values are
    // written with (Hipparcos vol. 1 sec. 1.5.3), so 0.01 deg is ten times that rounding.
    const Galactic gc = equatorialToGalactic({266.405, -28.936});
    EXPECT_LT(separationDeg(gc.lDeg, gc.bDeg, 0.0, 0.0), 0.01) << gc.lDeg << " " << gc.bDeg;
    EXPECT_NEAR(gc.bDeg, 0.0, 0.01);

    // The defining pole maps to b = 90 up to the rounding of a unit vector (~1e-8 deg).
    const Galactic ngp = equatorialToGalactic({kNgpRaDeg, kNgpDecDeg});
    EXPECT_NEAR(ngp.bDeg, 90.0, 1e-6);
    const Galactic ncp = equatorialToGalactic({0.0, 90.0});
    EXPECT_NEAR(ncp.lDeg, kNcpGalacticLonDeg, 1e-9);
    EXPECT_NEAR(ncp.bDeg, kNgpDecDeg, 1e-9);  // the NCP is as far from the plane as the NGP is

    const Equatorial back = galacticToEquatorial({0.0, 0.0});
    EXPECT_NEAR(back.raDeg, 266.40499, 1e-4);  // Hipparcos eq. 1.5.9: alpha = 266.40499 deg
    EXPECT_NEAR(back.decDeg, -28.93617, 1e-4);
}

TEST(Coordinates, KnownObjectsHaveTheirGalacticCoordinates)
{
    struct Case {
        const char* name;
        double ra, dec, l, b, tolerance;
    };
    // SIMBAD's galactic coordinates; tolerances cover the rounding of the RA/Dec given here.
    const Case cases[] = {
        {"M42", 83.8221, -5.3911, 209.01, -19.38, 0.02},  // l, b given to 0.01 deg
        {"Sgr A*", 266.41683, -29.00781, 359.9443, -0.0462, 0.001},
        {"Vega", 279.23473, 38.78369, 67.4482, 19.2373, 0.001},
        {"Crab M1", 83.63308, 22.01450, 184.5575, -5.7843, 0.001},
    };
    for (const Case& c : cases) {
        const Galactic g = equatorialToGalactic({c.ra, c.dec});
        EXPECT_LT(separationDeg(g.lDeg, g.bDeg, c.l, c.b), c.tolerance)
            << c.name << ": l " << g.lDeg << " b " << g.bDeg;
        EXPECT_GE(g.lDeg, 0.0);
        EXPECT_LT(g.lDeg, 360.0);
    }
}

TEST(Coordinates, RoundTripsIcrsGalacticIcrs)
{
    double worst = 0.0;
    for (double dec = -89.5; dec <= 89.5; dec += 7.3) {
        for (double ra = 0.0; ra < 360.0; ra += 11.7) {
            const Equatorial back = galacticToEquatorial(equatorialToGalactic({ra, dec}));
            const glm::dvec3 a = unitVectorFromRaDec(ra, dec);
            const glm::dvec3 b = unitVectorFromRaDec(back.raDeg, back.decDeg);
            worst = std::max(worst, glm::length(a - b));
        }
    }
    // Two rotations and two atan2s in double: errors of a few 1e-16; 1e-12 is the budget.
    EXPECT_LT(worst, 1e-12);
    const glm::dvec3 v(1.0, -2.0, 3.0);
    EXPECT_LT(glm::length(galacticToIcrs(icrsToGalactic(v)) - v), 1e-12);
    EXPECT_NEAR(glm::length(icrsToGalactic(v)), glm::length(v), 1e-12);  // lengths kept
}

TEST(Coordinates, UnitVectorsFollowTheIcrsAxes)
{
    // x toward RA = 0, y toward RA = 90 deg, z toward the NCP; cos/sin of exact degrees.
    EXPECT_LT(glm::length(unitVectorFromRaDec(0.0, 0.0) - glm::dvec3(1, 0, 0)), 1e-15);
    EXPECT_LT(glm::length(unitVectorFromRaDec(90.0, 0.0) - glm::dvec3(0, 1, 0)), 1e-15);
    EXPECT_LT(glm::length(unitVectorFromRaDec(123.0, 90.0) - glm::dvec3(0, 0, 1)), 1e-15);
    const Equatorial eq = raDecFromVector(glm::dvec3(0.0, -1.0, -1.0));
    EXPECT_NEAR(eq.raDeg, 270.0, 1e-12);
    EXPECT_NEAR(eq.decDeg, -45.0, 1e-12);
    const Equatorial zero = raDecFromVector(glm::dvec3(0.0));
    EXPECT_EQ(zero.raDeg, 0.0);
    EXPECT_EQ(zero.decDeg, 0.0);
    // RA never comes back as 360 for directions a hair below RA = 0.
    EXPECT_LT(raDecFromVector(glm::dvec3(1.0, -1e-17, 0.0)).raDeg, 360.0);
}

TEST(Coordinates, PositionsFromDistanceAndParallax)
{
    EXPECT_DOUBLE_EQ(distancePcFromParallaxMas(379.21), 1000.0 / 379.21);
    EXPECT_DOUBLE_EQ(distancePcFromParallaxMas(1.0), 1000.0);
    EXPECT_TRUE(std::isnan(distancePcFromParallaxMas(0.0)));
    EXPECT_TRUE(std::isnan(distancePcFromParallaxMas(-2.5)));
    EXPECT_TRUE(std::isnan(distancePcFromParallaxMas(NAN)));
    EXPECT_TRUE(std::isnan(distancePcFromParallaxMas(INFINITY)));

    // M42 at 414 pc: x = d cos(dec) cos(ra), etc., evaluated independently of the library.
    const double ra = 83.8221 * M_PI / 180.0, dec = -5.3911 * M_PI / 180.0;
    const glm::dvec3 expected(414.0 * std::cos(dec) * std::cos(ra),
                              414.0 * std::cos(dec) * std::sin(ra), 414.0 * std::sin(dec));
    const glm::dvec3 p = positionPcFromRaDec(83.8221, -5.3911, 414.0);
    EXPECT_LT(glm::length(p - expected), 1e-12);
    EXPECT_NEAR(glm::length(p), 414.0, 1e-12);
    EXPECT_GT(p.y, 400.0);  // Orion is almost exactly toward RA = 90 deg, a little south
    EXPECT_LT(p.z, -38.0);
}
