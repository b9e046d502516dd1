// The sky-placement keys, shared by every table that can place something on the sky ([camera],
// [[nebula]]): one declaration, so that their types, bounds and wording never drift apart.

#include "scene/SceneSchemaTable.h"

namespace nebula {

void addSkyKeys(KeyTable& t, SchemaSection section, SkyPlacementOf skyOf, const std::string& what)
{
    auto add = [&](std::string name, SchemaType type, std::string unit, std::string description,
                   std::optional<double> SkyPlacement::*member) -> SchemaKey& {
        SchemaKey key;
        key.section = section;
        key.name = std::move(name);
        key.type = type;
        key.unit = std::move(unit);
        key.description = std::move(description);
        key.noDefault = true;
        key.store = [skyOf, member](Scene& scene, NebulaSettings& nebula, const SchemaValue& v) {
            fromSchemaValue(v, skyOf(scene, nebula).*member);
        };
        return t.addUnbound(std::move(key));
    };
    SchemaKey& ra = add("ra", SchemaType::Angle, "deg",
                        "right ascension (ICRS J2000) of the " + what +
                            ": text such as \"05h35m17.3s\" or \"05:35:17.3\" (hours), or a "
                            "number in degrees; with `dec` and `distance_pc`, instead of "
                            "`position`",
                        &SkyPlacement::raDeg);
    ra.angleKind = AngleKind::RightAscension;
    between(ra, 0, 360);
    SchemaKey& dec = add("dec", SchemaType::Angle, "deg",
                         "declination (ICRS J2000) of the " + what +
                             ": text such as \"-05d23m28s\" or \"-5:23:28\", or a number in "
                             "degrees; goes with `ra`",
                         &SkyPlacement::decDeg);
    dec.angleKind = AngleKind::Declination;
    between(dec, -90, 90);
    between(add("galactic_l_deg", SchemaType::Number, "deg",
                "galactic longitude (IAU) of the " + what +
                    "; with `galactic_b_deg` and `distance_pc`, instead of `position`",
                &SkyPlacement::lDeg),
            0, 360);
    between(add("galactic_b_deg", SchemaType::Number, "deg",
                "galactic latitude (IAU) of the " + what + "; goes with `galactic_l_deg`",
                &SkyPlacement::bDeg),
            -90, 90);
    positive(add("distance_pc", SchemaType::Number, "pc",
                 "distance of the " + what +
                     " from the Sun; required with `ra`/`dec` or the galactic pair" +
                     (section == SchemaSection::Nebula
                          ? "; with `catalog`, replaces the catalogue's distance"
                          : ""),
                 &SkyPlacement::distancePc),
             1e6);
}

}  // namespace nebula
