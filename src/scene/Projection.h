#pragma once
// The non-planar projections of a frame (issue 17): angular fisheye dome masters and 360x180
// equirectangular panoramas, as pixel <-> direction maps in the camera's eye frame. Pure math
// (no GL): the GLSL in shaders/common/projection.glsl mirrors these functions line by line, and
// tests/unit/scene/ProjectionTest checks them against GeographicLib's AzimuthalEquidistant.
//
// Eye frame (OSG's, as the view matrix makes it): +x the camera's right, +y its true up, -z its
// forward (look_at - position).
//
// Pixels: image coordinates of a width x height image, x to the right and y DOWN from the top
// edge (as the PNG rows are written), pixel (i, j) covering [i, i+1) x [j, j+1).
//
// Fisheye (azimuthal equidistant, "angular fisheye", the planetarium dome master): the dome is
// the circle inscribed in the image (diameter = min(width, height)), centred on the image; the
// angle of a direction from the dome's zenith is proportional to its distance from the centre,
// fov/2 at the circle. Where the dome's zenith points (tilt_deg = t):
//   zenith = cos t * forward + sin t * up
// i.e. with t = 0 the image centre looks along the camera's forward; on a dome tilted by t the
// camera's forward (the show's "sweet spot") lies t degrees below the centre, toward the image's
// bottom edge, which is the FRONT of the dome (where the audience faces). The image's right is
// the camera's right, its top the back of the dome; t = 90 is the untilted "zenith at centre,
// forward on the front horizon" dome master. Outside the circle nothing is drawn (alpha 0).
//
// Equirectangular: longitude 0 (the image's centre column) is the camera's forward, longitude
// grows to the right toward the camera's right, +-180 deg at the left and right edges (the seam,
// behind the camera); latitude +90 deg (top row) is the camera's up: the pole.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>

#include "scene/Scene.h"

namespace nebula {

enum class ProjectionKind { Planar = 0, Fisheye = 1, Equirectangular = 2 };

struct ImmersiveProjection {
    ProjectionKind kind = ProjectionKind::Planar;
    double fisheyeFovDeg = 180.0;  // the angle across the dome's circle
    double tiltDeg = 0.0;          // fisheye: see above
    // Equirectangular only: one eye of an omni-directional stereo (ODS) pair, 0 for none. Each
    // column's rays start on the horizontal circle of this radius about the camera, tangent to
    // it (Peleg, Ben-Ezra & Pritch 2001; Google's "Rendering omni-directional stereo content"):
    // at longitude lon the origin is offset * right(lon), right(lon) = (cos lon, 0, sin lon) in
    // the eye frame, the direction the column's usual one. > 0: the right eye (half the
    // separation), < 0 the left. Points within the circle's radius of the vertical axis cannot
    // be seen (ODS's blind cylinder); at infinity both eyes agree with the mono panorama.
    double odsEyeOffsetPc = 0.0;
};

// From [camera] projection ("perspective" and "orthographic" are Planar).
ProjectionKind projectionKindOf(const std::string& projection);
// [camera] projection, fisheye_fov_deg and tilt_deg.
ImmersiveProjection immersiveProjectionOf(const CameraSettings& camera);

// The unit eye-frame direction through image point `pixel` (x right, y down, in pixels), or
// nullopt outside the fisheye's circle. Planar projections are not handled here (nullopt).
std::optional<glm::dvec3> eyeDirectionOfPixel(const ImmersiveProjection& p, glm::dvec2 pixel,
                                              int width, int height);
// The image point (x right, y down, pixels) where eye-frame direction `dir` (any length > 0)
// lands; nullopt outside the fisheye's field of view.
std::optional<glm::dvec2> pixelOfEyeDirection(const ImmersiveProjection& p, const glm::dvec3& dir,
                                              int width, int height);

// Where the ray through `pixel` starts, in the eye frame (pc): the origin, except for an ODS eye.
glm::dvec3 eyeRayOriginOfPixel(const ImmersiveProjection& p, glm::dvec2 pixel, int width);
// The image point where eye-frame point `point` (pc from the camera) lands: pixelOfEyeDirection
// of its direction, or for an ODS eye the column whose tangent ray passes through it (nullopt
// inside the blind cylinder).
std::optional<glm::dvec2> pixelOfEyePoint(const ImmersiveProjection& p, const glm::dvec3& point,
                                          int width, int height);

// Pixels per radian at direction `dir`: the projection's local scale (radial, tangential). A
// small disc of angular diameter a at dir is an ellipse of a * radial by a * tangential pixels.
// Fisheye: radial = R / (fov/2) everywhere (equidistant), tangential = radial * theta / sin theta
// (theta the angle from the zenith). Equirectangular: W / 2 pi along latitude circles divided by
// cos(latitude), H / pi along meridians.
glm::dvec2 pixelsPerRadian(const ImmersiveProjection& p, const glm::dvec3& dir, int width,
                           int height);

// A rectangle of window coordinates (pixels from the viewport's bottom-left corner, y UP, as
// gl_FragCoord and glScissor count them).
struct WindowRect {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};
// The window rectangle holding every pixel whose ray meets the sphere at eye-frame `centre` of
// `radius` (exact bounds of the cone it subtends, padded by 2 px; the whole viewport when the eye
// is inside it); nullopt when no pixel does (outside the fisheye's field). What a ray caster
// must shade under a non-planar projection; an ODS eye's rays, which start up to |offset| from
// the camera, are bounded by the sphere grown by that much.
std::optional<WindowRect> windowBoundsOfSphere(const ImmersiveProjection& p,
                                               const glm::dvec3& centre, double radius, int width,
                                               int height);

// The solid angle (sr) of one pixel at image point `pixel`, to first order (the inverse of the
// product of pixelsPerRadian): what a pixel's radiance is weighted by to sum a flux.
double pixelSolidAngle(const ImmersiveProjection& p, glm::dvec2 pixel, int width, int height);

}  // namespace nebula
