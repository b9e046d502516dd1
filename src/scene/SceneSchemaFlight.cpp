// [flight] and its [[flight.key]] entries: a scripted camera path (scene/Flight.h). Keys that
// name things or place the eye in several ways store what was written (FlightKeyInput);
// SceneFlightLoader.cpp resolves them into positions once every nebula is placed.

#include "scene/SceneSchemaTable.h"

namespace nebula {

template <>
struct SchemaPart<FlightSettings> {
    static constexpr SchemaSection section = SchemaSection::Flight;
    static FlightSettings& of(Scene& scene, NebulaSettings&) { return scene.flight; }
};

template <>
struct SchemaPart<FlightKey> {
    static constexpr SchemaSection section = SchemaSection::FlightKey;
    static FlightKey& of(Scene& scene, NebulaSettings&) { return scene.flight.keys.back(); }
};

template <>
struct SchemaPart<FlightKeyInput> {
    static constexpr SchemaSection section = SchemaSection::FlightKey;
    static FlightKeyInput& of(Scene& scene, NebulaSettings&)
    {
        return scene.flightKeyInputs.back();
    }
};

void addFlightKeys(KeyTable& t)
{
    using T = SchemaType;
    SchemaKey& file =
        t.add(&FlightSettings::cameraFile, "camera_file", T::String, "",
              "instead of [[flight.key]]s: a per-frame camera file (CSV: time_s, eye "
              "x/y/z pc, forward x/y/z, up x/y/z, fov_deg; what `nebula flight export` "
              "writes), played back with linear eye and slerped orientation between rows");
    file.nonEmpty = true;
    withoutDefault(file);

    SchemaKey& time = t.add(&FlightKey::timeSeconds, "time_s", T::Number, "s",
                            "time of the key in seconds of animation (frame / frames_per_second); "
                            "keys in increasing time");
    time.required = true;
    time.defaultValue.reset();
    between(time, 0, 1e6);
    withoutDefault(t.add(&FlightKeyInput::position, "position", T::Vec3, "pc",
                         "the eye; or ra/dec or galactic_l_deg/galactic_b_deg with distance_pc, or "
                         "`near`; left out: where the previous segment ended (the first key: "
                         "[camera] position)"));
    addSkyKeys(
        t, SchemaSection::FlightKey,
        [](Scene& scene, NebulaSettings&) -> SkyPlacement& {
            return scene.flightKeyInputs.back().sky;
        },
        "eye");
    SchemaKey& near =
        t.add(&FlightKeyInput::near, "near", T::String, "",
              "place the eye near this nebula (its scene name or a catalogue id such "
              "as \"M42\") or star (a [[star]] or [[nebula.star]] name, or a name of "
              "the [stars] catalogue), near_distance_pc or near_distance_radii from its "
              "centre, on its near_side; it is then also the default look_at");
    near.nonEmpty = true;
    withoutDefault(near);
    withoutDefault(positive(t.add(&FlightKeyInput::nearDistancePc, "near_distance_pc", T::Number,
                                  "pc", "with `near`: the eye's distance from the object's centre"),
                            1e6));
    withoutDefault(
        positive(t.add(&FlightKeyInput::nearDistanceRadii, "near_distance_radii", T::Number, "",
                       "with `near` (a nebula): the distance in its radii (half its size_pc)"),
                 1e6));
    t.add(&FlightKeyInput::nearSide, "near_side", T::String, "",
          "with `near`: \"sun\", the side facing the Sun (as seen from Earth), or \"away\", the "
          "far side")
        .choices = {"sun", "away"};
    SchemaKey& nearDirection =
        t.add(&FlightKeyInput::nearDirection, "near_direction", T::Vec3, "",
              "with `near`, instead of near_side: the direction from the object "
              "to the eye");
    nearDirection.nonZero = true;
    withoutDefault(nearDirection);
    withoutDefault(t.add(&FlightKeyInput::lookAt, "look_at", T::Vec3, "pc",
                         "the point looked at; or look_at_name; left out: the `near` object, else "
                         "the previous key's (the first key: [camera] look_at)"));
    SchemaKey& lookAtName =
        t.add(&FlightKeyInput::lookAtName, "look_at_name", T::String, "",
              "instead of look_at: look at this nebula or star (names as `near`)");
    lookAtName.nonEmpty = true;
    withoutDefault(lookAtName);
    SchemaKey& up = t.add(&FlightKeyInput::up, "up", T::Vec3, "",
                          "up direction of the image; left out: the previous key's ([camera] up)");
    up.nonZero = true;
    withoutDefault(up);
    between(t.add(&FlightKey::rollDegrees, "roll_deg", T::Number, "deg",
                  "roll about the view direction, after up"),
            -3600, 3600);
    withoutDefault(between(t.add(&FlightKeyInput::fovDegrees, "fov_deg", T::Number, "deg",
                                 "vertical field of view; left out: the previous key's ([camera] "
                                 "fov_deg); between keys geometric in tan(fov / 2)"),
                           0.01, 179));
    withoutDefault(
        between(t.add(&FlightKey::exposureStops, "exposure", T::Number, "stops",
                      "exposure at this key, replacing [render] exposure; linear in stops "
                      "between keys that give it, held before the first and after the last"),
                -60, 60));
    withoutDefault(t.add(&FlightKey::clockMyr, "clock_myr", T::Number, "Myr",
                         "scene-clock time of time-evolving nebulae at this key, replacing the "
                         "[clock]'s; linear between keys that give it"));
    withoutDefault(between(
        t.add(&FlightKey::overlayOpacity, "overlay", T::Number, "",
              "strength of the [overlay] (figures and names) at this key, 0 hidden to 1 as "
              "drawn; linear between keys that give it, held before the first and after the "
              "last (fade the constellations out as the camera leaves the Sun); not written to "
              "the camera file, whose playback draws the overlay at 1"),
        0, 1));
    t.add(&FlightKeyInput::segment, "segment", T::String, "",
          "how the camera travels to the next key: \"spline\" (centripetal Catmull-Rom through "
          "consecutive spline keys, speed continuous across them), \"fly_to\" (van Wijk & Nuij's "
          "optimal zoom-and-pan path: constant apparent speed across orders of magnitude of "
          "distance), \"orbit\" (around orbit_around by orbit_deg about orbit_axis; the next key "
          "starts where it ends)")
        .choices = {"spline", "fly_to", "orbit"};
    t.add(&FlightKeyInput::ease, "ease", T::String, "",
          "the segment to the next key starts from rest (\"in\"), arrives at rest (\"out\"), both "
          "(\"in_out\") or neither (\"none\")")
        .choices = {"none", "in", "out", "in_out"};
    between(t.add(&FlightKey::rho, "rho", T::Number, "",
                  "fly_to: van Wijk & Nuij's trade-off between zooming out and panning (larger: "
                  "zooms out further)"),
            0.1, 10);
    SchemaKey& around = t.add(&FlightKeyInput::orbitAround, "orbit_around", T::String, "",
                              "orbit: the nebula or star circled (names as `near`); left out: the "
                              "key's look_at point");
    around.nonEmpty = true;
    withoutDefault(around);
    between(t.add(&FlightKey::orbitDegrees, "orbit_deg", T::Number, "deg",
                  "orbit: the angle turned, right-handed about orbit_axis"),
            -36000, 36000);
    t.add(&FlightKey::orbitAxis, "orbit_axis", T::Vec3, "",
          "orbit: the axis turned about (need not be unit)")
        .nonZero = true;
}

}  // namespace nebula
