// [camera] (where it is and where it looks, also on the sky or at a catalogue nebula) and
// [animation] (the frames of an orbit around look_at).

#include <cmath>
#include <glm/geometric.hpp>

#include "scene/SceneSchemaTable.h"
#include "scene/SceneText.h"

namespace nebula {

template <>
struct SchemaPart<CameraSettings> {
    static constexpr SchemaSection section = SchemaSection::Camera;
    static CameraSettings& of(Scene& scene, NebulaSettings&) { return scene.camera; }
};

template <>
struct SchemaPart<AnimationSettings> {
    static constexpr SchemaSection section = SchemaSection::Animation;
    static AnimationSettings& of(Scene& scene, NebulaSettings&) { return scene.animation; }
};

void addCameraKeys(KeyTable& t)
{
    using T = SchemaType;
    t.add(&CameraSettings::position, "position", T::Vec3, "pc",
          "camera position (ICRS Cartesian from the Sun: x toward RA 0 Dec 0, z toward the "
          "north celestial pole); or give `ra`/`dec` or `galactic_l_deg`/`galactic_b_deg` "
          "with `distance_pc` instead");
    addSkyKeys(
        t, SchemaSection::Camera,
        [](Scene& scene, NebulaSettings&) -> SkyPlacement& { return scene.camera.sky; }, "camera");
    t.add(&CameraSettings::lookAt, "look_at", T::Vec3, "pc", "the point the camera looks at");
    SchemaKey& lookAtCatalog =
        t.add(&CameraSettings::lookAtCatalog, "look_at_catalog", T::String, "",
              "instead of `look_at`: look at this nebula of the nebula catalogue ([catalogs]), "
              "by any of its ids (\"M42\", \"NGC 2024\", \"Horsehead Nebula\")");
    lookAtCatalog.nonEmpty = true;
    withoutDefault(lookAtCatalog);
    t.add(&CameraSettings::up, "up", T::Vec3, "",
          "up direction of the image (need not be unit length)")
        .nonZero = true;
    between(t.add(&CameraSettings::fovDegrees, "fov_deg", T::Number, "deg",
                  "vertical field of view (the Horsehead is 0.13 deg across from Earth)"),
            0.01, 179);
    t.add(&CameraSettings::projection, "projection", T::String, "",
          "\"perspective\"; \"orthographic\": parallel rays along the view direction, a "
          "view ortho_height_pc tall; \"fisheye\": an angular fisheye dome master (azimuthal "
          "equidistant, the dome the circle inscribed in the image, black with alpha 0 outside; "
          "its centre looks along the camera's forward tilted up by tilt_deg, the image's bottom "
          "is the dome's front, its right the camera's right); \"equirectangular\": a 360 x 180 "
          "panorama (use a 2:1 size), the camera's up the pole, its forward the centre column, "
          "longitude growing to the right")
        .choices = {"perspective", "orthographic", "fisheye", "equirectangular"};
    between(t.add(&CameraSettings::fisheyeFovDeg, "fisheye_fov_deg", T::Number, "deg",
                  "projection = \"fisheye\": the angle across the dome's circle (180: a "
                  "hemisphere)"),
            180, 230);
    between(t.add(&CameraSettings::tiltDeg, "tilt_deg", T::Number, "deg",
                  "projection = \"fisheye\": the dome's zenith (the image centre) is the camera's "
                  "forward turned this far toward its up, so the forward lies tilt_deg below the "
                  "centre, toward the front (a dome tilted by tilt_deg; 90: the untilted dome "
                  "master with the forward on the front horizon)"),
            0, 90);
    t.add(&CameraSettings::stereo, "stereo", T::String, "",
          "a stereo pair: of the perspective view, parallel eyes along the camera's right with "
          "off-axis frusta meeting at the zero-parallax plane; of the equirectangular "
          "panorama, omni-directional stereo (each column's rays tangent to the eyes' circle; "
          "convergence_pc unused). \"side_by_side\" (left | right, twice the width), "
          "\"top_bottom\" (left over right, twice the height: the usual 360-degree VR "
          "layout), \"separate\" (files NAME-left_NNNN and NAME-right_NNNN); \"off\"")
        .choices = {"off", "side_by_side", "top_bottom", "separate"};
    withoutDefault(
        positive(t.add(&CameraSettings::eyeSeparationPc, "eye_separation_pc", T::Number, "pc",
                       "stereo: a fixed distance between the eyes; not given: "
                       "eye_separation_fraction of the distance to the nearest "
                       "nebula's bounding sphere or star, frame by frame"),
                 1e6));
    between(t.add(&CameraSettings::eyeSeparationFraction, "eye_separation_fraction", T::Number, "",
                  "stereo: the distance between the eyes as a fraction of the distance from the "
                  "camera to the nearest nebula's bounding sphere or star (the stereographers' "
                  "1/30 rule), so depth reads the same at 400 pc and at 0.01 pc"),
            1e-4, 1.0);
    withoutDefault(positive(t.add(&CameraSettings::convergencePc, "convergence_pc", T::Number, "pc",
                                  "stereo: distance from the camera to the zero-parallax (screen) "
                                  "plane; not given: the distance to the nearest nebula's "
                                  "bounding sphere or star, frame by frame, so the nearest object "
                                  "sits on the screen and the rest behind it"),
                            1e7));
    SchemaKey& orthoHeight =
        positive(t.add(&CameraSettings::orthoHeightPc, "ortho_height_pc", T::Number, "pc",
                       "height of the orthographic view (required with projection = "
                       "\"orthographic\", refused without)"),
                 1e6);
    withoutDefault(orthoHeight);
}

void addAnimationKeys(KeyTable& t)
{
    using T = SchemaType;
    between(t.add(&AnimationSettings::frames, "frames", T::Int, "", "number of frames rendered"), 1,
            100000);
    t.add(&AnimationSettings::orbitDegrees, "orbit_deg", T::Number, "deg",
          "the camera orbits look_at about up by this angle over all frames");
    positive(t.add(&AnimationSettings::framesPerSecond, "frames_per_second", T::Number, "1/s",
                   "frame f is at f / frames_per_second seconds of animation, the time [clock] "
                   "runs on"),
             1000);
}

void addCameraRules(std::vector<SchemaRule>& rules)
{
    rules.push_back({SchemaSection::Camera,
                     {"stereo", "projection"},
                     "`stereo` needs projection = \"perspective\" or \"equirectangular\" (ODS)",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const CameraSettings& c = scene.camera;
                         if (c.stereo == "off" || c.projection == "perspective" ||
                             c.projection == "equirectangular")
                             return {};
                         // An orthographic view has no eyes to separate; a stereo dome master
                         // is not built.
                         return "expected projection = \"perspective\" or \"equirectangular\" with "
                                "stereo = \"" +
                                c.stereo + "\", got \"" + c.projection + "\"";
                     }});
    rules.push_back({SchemaSection::Camera,
                     {"look_at", "position"},
                     "`look_at` differs from `position`",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const CameraSettings& c = scene.camera;
                         if (c.lookAt != c.position) return {};
                         return "expected look_at to differ from position, got both " +
                                formatVec3(c.position);
                     }});
    rules.push_back({SchemaSection::Camera,
                     {"up", "look_at", "position"},
                     "`up` is not parallel to the view direction `look_at - position`",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const CameraSettings& c = scene.camera;
                         const glm::dvec3 view = c.lookAt - c.position;
                         const double lengths = glm::length(view) * glm::length(c.up);
                         // Zero view or up is reported by its own check; not finite (positions
                         // near 1e308) cannot be judged and is left to the renderer.
                         if (!(lengths > 0.0) || !std::isfinite(lengths)) return {};
                         const double sine = glm::length(glm::cross(view, c.up)) / lengths;
                         if (sine > 1e-6) return {};
                         return "expected up not parallel to the view direction, got up " +
                                formatVec3(c.up) +
                                " along look_at - position = " + formatVec3(view);
                     }});
}

}  // namespace nebula
