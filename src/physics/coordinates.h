#pragma once
// Sky coordinates: RA/Dec text, ICRS (J2000) <-> galactic, and positions in parsecs.
//
// Frames (DESIGN.md, Physics conventions): world positions are ICRS Cartesian centred on the
// Sun, in parsecs: x toward RA = 0, Dec = 0; z toward the north celestial pole; y = z cross x
// (toward RA = 90 deg, Dec = 0). Galactic Cartesian: x toward the galactic centre (l = 0, b = 0),
// z toward the north galactic pole, y toward l = 90 deg.
//
// Text is parsed without exceptions: every parser returns ok / value / error, and the error
// names the text and what is wrong with it, so a scene or catalogue loader can prefix its
// "file:line:" and pass it on.

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>

namespace nebula {

struct AngleParse {
    bool ok = false;
    double value = 0.0;  // degrees
    std::string error;   // empty when ok
};

// Right ascension, returned in degrees [0, 360). Accepts
//   "05h35m17.3s", "5h35m", "5h", "5.5h", "05h35m17.3" (unit of the last field implied),
//   "05:35:17.3", "05:35", "05 35 17.3"  (sexagesimal hours),
//   "83.8221", "83.8221d", "83.8221°"    (degrees; a bare number is degrees, never hours),
//   "83d49m19.6s"                        (sexagesimal degrees).
// Only the last field may have a fraction; minutes and seconds must be < 60.
AngleParse parseRightAscension(std::string_view text);

// Declination, returned in degrees [-90, 90]. Accepts
//   "-05d23m28s", "-05°23'28\"", "-05°23′28″", "+22d00m52.2s", "-5:23:28", "-5 23 28",
//   "-5.3911", "-5.3911d". The sign applies to the whole angle ("-00d30m" is -0.5).
AngleParse parseDeclination(std::string_view text);

struct Equatorial {
    double raDeg = 0.0;   // [0, 360)
    double decDeg = 0.0;  // [-90, 90]
};

struct Galactic {
    double lDeg = 0.0;  // [0, 360)
    double bDeg = 0.0;  // [-90, 90]
};

// The IAU galactic frame as defined for ICRS in the Hipparcos catalogue (ESA 1997, vol. 1,
// sec. 1.5.3): north galactic pole at RA 192.85948 deg, Dec 27.12825 deg; galactic longitude of
// the north celestial pole 122.93192 deg.
constexpr double kNgpRaDeg = 192.85948;
constexpr double kNgpDecDeg = 27.12825;
constexpr double kNcpGalacticLonDeg = 122.93192;

// Rotation taking ICRS Cartesian vectors to galactic Cartesian vectors (Hipparcos' A_G'):
// its rows are the galactic x, y, z axes written in ICRS. The inverse is its transpose.
const glm::dmat3& icrsToGalacticRotation();

glm::dvec3 icrsToGalactic(const glm::dvec3& icrs);
glm::dvec3 galacticToIcrs(const glm::dvec3& galactic);

Galactic equatorialToGalactic(const Equatorial& eq);
Equatorial galacticToEquatorial(const Galactic& gal);

// Unit vector toward (lon, lat) in a frame whose x axis is lon = lat = 0 and z axis lat = 90.
glm::dvec3 unitVectorFromLonLat(double lonDeg, double latDeg);

// ICRS unit vector toward RA/Dec.
glm::dvec3 unitVectorFromRaDec(double raDeg, double decDeg);

// The sky's directions at RA/Dec, ICRS, orthonormal: toward it, east (increasing RA) and north
// (toward the celestial pole). At a pole (within 1e-6 rad) east is taken as +y (RA 90 deg).
struct SkyBasis {
    glm::dvec3 toward, east, north;
};
SkyBasis skyBasis(double raDeg, double decDeg);

// RA/Dec of an ICRS direction (need not be unit length; the zero vector gives RA = Dec = 0).
Equatorial raDecFromVector(const glm::dvec3& icrs);

// ICRS Cartesian position in parsecs of an object at RA/Dec and a distance in parsecs.
glm::dvec3 positionPcFromRaDec(double raDeg, double decDeg, double distancePc);

// Distance in parsecs from a trigonometric parallax in milliarcseconds: d = 1000 / p.
// NaN when the parallax is zero, negative or not finite: a parallax that small or noisy
// carries no distance, and inverting it would invent one.
double distancePcFromParallaxMas(double parallaxMas);

}  // namespace nebula
