#pragma once
// Stellarium's deep-sky photographs (Debian's stellarium-data, nebulae/default/, fetched into
// catalogs/stellarium/nebulae/ by tools/fetch-stellarium-data): which image shows which part of
// the sky, pixel by pixel, and which image shows which nebula of catalogs/nebulae.csv. The input
// layer of issue 19 (nebulae reconstructed from photographs); no pixels are read here (see
// data/PngImage.h for that).
//
// textures.json (read with data/LenientJson.h: it is not strict JSON) is an object whose
// "subTiles" array has one object per photograph:
//   "imageUrl": "m42.png"                          the PNG, beside textures.json
//   "imageCredits": {"short": "...", "infoUrl": "..."}   "short" is also spelled "Short"
//   "worldCoords": [[[ra, dec] x4]]                 J2000 degrees (RA may be < 0 or > 360)
//   "textureCoords": [[[u, v] x4]]                  the texture position of each corner
//   "minResolution", "maxBrightness" (Vmag/arcmin²), and "birthJD" (ignored)
// worldCoords is a list of quads (Stellarium's "convex polygons"); every entry of 0.22 has one.
// Only the FIRST quad (with the first textureCoords quad) is kept: an entry with more is
// accepted, the rest counted in Photograph::extraQuads, so a later reader can tell.
//
// Pixels and texture coordinates. Stellarium uploads an image's rows last first
// (StelTexture::convertToGLFormat walks the QImage from row height-1 down to 0), so texture
// v = 0 is the LAST row of the PNG (its bottom edge as an image viewer shows it) and v = 1 the
// first; u = 0 is the left edge. Pixel coordinates here are continuous, x right and y down in
// PNG row order, (0, 0) the top-left corner of the first row, pixel (i, j)'s centre at
// (i + 0.5, j + 0.5):  u = x / width, v = 1 - y / height. The Orion test
// (NebulaPhotographsTest, RealTrapeziumIsTheBrightestSpotOfM42) checks this on m42.png.

#include <algorithm>
#include <array>
#include <cstddef>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "data/CatalogText.h"
#include "data/LenientJson.h"
#include "data/NebulaCatalog.h"
#include "physics/coordinates.h"

namespace nebula {

// Corners further apart than this are not a photograph's field (the largest in 0.22 is the LMC
// mosaic's ~10°); near 90° the tangent-plane projection itself breaks down.
constexpr double kMaxPhotographExtentDeg = 60.0;

struct PhotographCredit {
    std::string text;     // "short" (or "Short"): the credit to show
    std::string infoUrl;  // "" when the entry has none
};

struct Photograph {
    std::string imageFile;  // imageUrl as given, relative to textures.json's folder
    PhotographCredit credit;
    std::array<Equatorial, 4> corners;        // RA wrapped into [0, 360), textureCoords order
    std::array<glm::dvec2, 4> textureCoords;  // (u, v) of each corner; v = 0 is the last row
    double minResolution = 0.0;               // as given (Stellarium: degrees per pixel shown)
    double maxBrightness = 0.0;               // Vmag/arcmin²; hasMaxBrightness says if given
    bool hasMaxBrightness = false;
    std::size_t index = 0;       // position in subTiles, from 0
    std::size_t line = 0;        // textures.json line of its object
    std::size_t extraQuads = 0;  // worldCoords quads after the first, not used
};

struct NebulaPhotographs {
    std::string folder;  // where textures.json and the images are
    std::string source;  // textures.json's path
    std::vector<Photograph> photographs;
    CatalogLoadStats stats;  // one row per subTiles entry; bad entries rejected with the reason

    std::string imagePath(const Photograph& p) const { return folder + "/" + p.imageFile; }
    const Photograph* find(std::string_view imageFile) const;  // by file name, exact
};

struct NebulaPhotographsLoad {
    bool ok = false;
    std::string error;  // names the file, line and column
    NebulaPhotographs set;
};

// Reads textures.json. A file that cannot be read or parsed, or has no "subTiles" array, is an
// error; a bad entry (no imageUrl, a corner missing or not a number, a quad that is not a small
// convex quadrilateral on the sky, bad textureCoords) is skipped and reported in stats as
// "textures.json:LINE: subTiles[INDEX] (IMAGE): why".
NebulaPhotographsLoad loadNebulaPhotographs(const std::string& texturesJson,
                                            const JsonLimits& limits = {});
// The same from a parsed document (for tests and other sources); `source` names it in messages.
NebulaPhotographsLoad nebulaPhotographsFromJson(const JsonValue& document,
                                                const std::string& source);

// Empty when the four corners make a photograph's field: finite, Dec in [-90, 90], RA finite
// (wrapped by the caller), no two corners closer than 0.01″, convex and not self-intersecting in
// the tangent plane about their centre, at most kMaxPhotographExtentDeg apart. Otherwise why.
std::string photographQuadProblem(const std::array<Equatorial, 4>& corners);
// The same for texture coordinates: finite, a convex non-degenerate quadrilateral.
std::string textureQuadProblem(const std::array<glm::dvec2, 4>& uv);

// Sky <-> pixel for one photograph: the gnomonic (tangent-plane) projection about the quad's
// centre (the normalised sum of its corners' unit vectors), then the projective map
// (homography) that takes the four projected corners exactly to their four texture
// coordinates. Exact at the corners; straight lines on the tangent plane stay straight in the
// image, as they do in a photograph taken with an undistorted lens.
class PhotographMapping {
public:
    // widthPx, heightPx: the PNG's size. False (and `error`) for an invalid quad or size.
    bool build(const Photograph& photograph, int widthPx, int heightPx, std::string& error);

    // Pixel position of a sky direction, continuous (see the header comment). NaN for a
    // direction 90° or more from the centre (behind the tangent plane). Not clamped: points
    // outside the photograph give positions outside [0, width] x [0, height].
    glm::dvec2 skyToPixel(double raDeg, double decDeg) const;
    Equatorial pixelToSky(const glm::dvec2& pixel) const;
    glm::dvec2 skyToTexture(double raDeg, double decDeg) const;  // (u, v)
    Equatorial textureToSky(const glm::dvec2& uv) const;

    // Tangent-plane coordinates about centre(): xi toward east (increasing RA), eta north,
    // in radians (tan of the angle from the centre). NaN behind the plane.
    glm::dvec2 skyToPlane(double raDeg, double decDeg) const;

    bool containsSky(double raDeg, double decDeg) const;  // inside the quad (on its border: yes)
    Equatorial centre() const { return _centre; }
    // The quad's angular width and height: between the midpoints of opposite edges (corners
    // 0-1 against 2-3, and 1-2 against 3-0), degrees; extentDeg() is the smaller.
    double edgeSpanDeg(int pair) const { return _spanDeg[pair & 1]; }
    double extentDeg() const { return std::min(_spanDeg[0], _spanDeg[1]); }
    int widthPx() const { return _width; }
    int heightPx() const { return _height; }

private:
    glm::dvec3 _c{0, 0, 1}, _east{1, 0, 0}, _north{0, 1, 0};
    Equatorial _centre;
    std::array<double, 9> _planeToUv{}, _uvToPlane{};  // row-major 3x3
    std::array<glm::dvec2, 4> _plane{};                // the corners on the tangent plane
    double _spanDeg[2] = {0, 0};
    int _width = 0, _height = 0;
};

// A designation reduced for comparing image names with catalogue ids: "m42.png" and "M42" give
// "m42"; "n7000.png", "NGC 7000" give "ngc7000"; "ic2118-1.png" "ic2118"; "barnard33", "B33"
// and "Barnard 33" "b33"; "sh2-155.png", "Sh2-155" "sh2-155"; "m1dumont.png" "m1" (a
// photographer's suffix after the number is dropped, as are "-vasey", "-dss", "-2" ...). Image
// names without a designation ("pleiades.png") give their lower-cased stem. Empty for an empty
// name.
std::string photographDesignation(std::string_view imageFile);
// For a catalogue id: "" unless the whole id is a designation ("Orion Nebula" gives "").
std::string catalogDesignation(std::string_view id);

enum class PhotographMatchKind { None, ByName, BySky };
const char* photographMatchKindName(PhotographMatchKind kind);  // "none", "by name", "by sky"

struct NebulaPhotographMatch {
    PhotographMatchKind kind = PhotographMatchKind::None;
    std::vector<std::size_t> photographs;  // indices into NebulaPhotographs::photographs
};

// The photographs of one nebula: those whose image name is one of its ids (in file order);
// otherwise those whose quad contains the nebula's centre and whose extentDeg() is at least its
// major size, smallest first. `mappings[i]` is photographs[i]'s; an invalid one (width 0) is
// never matched by sky.
NebulaPhotographMatch photographsOf(const CatalogNebula& nebula, const NebulaPhotographs& set,
                                    const std::vector<PhotographMapping>& mappings);

// Mappings for every photograph when the image sizes are not known: texture space is taken as
// a 1x1-pixel image, so containment and extents are right and pixel positions are (u, 1 - v).
std::vector<PhotographMapping> textureMappings(const NebulaPhotographs& set);

}  // namespace nebula
