// [lod]: impostors for small nebulae. ImpostorPolicy.h says how the keys act together.

#include "scene/SceneSchemaTable.h"

namespace nebula {

template <>
struct SchemaPart<LodSettings> {
    static constexpr SchemaSection section = SchemaSection::Lod;
    static LodSettings& of(Scene& scene, NebulaSettings&) { return scene.lod; }
};

void addLodKeys(KeyTable& t)
{
    using T = SchemaType;
    t.add(&LodSettings::enabled, "enabled", T::Bool, "",
          "false ray-casts every nebula in full, as without [lod]");
    positive(t.add(&LodSettings::impostorBelowPx, "impostor_below_px", T::Number, "px",
                   "a nebula whose projected diameter (of the sphere holding its non-zero "
                   "voxels) shrinks below this is drawn as an impostor only"),
             16384);
    between(t.add(&LodSettings::fadePx, "fade_px", T::Number, "px",
                  "above `impostor_below_px` the impostor cross-fades into the full ray cast "
                  "over this range of sizes (0: a hard switch)"),
            0, 16384);
    between(t.add(&LodSettings::hysteresisPx, "hysteresis_px", T::Number, "px",
                  "a growing nebula follows the same fade this many pixels later, so a size "
                  "jittering by less changes nothing"),
            0, 16384);
    between(t.add(&LodSettings::impostorSize, "impostor_size", T::Int, "px",
                  "texels per edge of an impostor's images (radiance and transmittance)"),
            8, 1024)
        .powerOfTwo = true;
    between(t.add(&LodSettings::impostorLevel, "impostor_level", T::Int, "voxels",
                  "the impostor ray-casts the nebula's finest level of at most this many voxels "
                  "per edge (16 when the volume has none that small)"),
            16, 512)
        .powerOfTwo = true;
    positive(t.add(&LodSettings::refreshAngleDeg, "refresh_angle_deg", T::Number, "deg",
                   "an impostor is re-made when the direction from the camera to the nebula "
                   "has turned by more than this since it was made"),
             180);
    positive(
        t.add(&LodSettings::refreshDistanceFraction, "refresh_distance_fraction", T::Number, "",
              "an impostor is re-made when the camera's distance to the nebula changed by "
              "more than this fraction since it was made"),
        10);
    between(t.add(&LodSettings::refreshesPerFrame, "refreshes_per_frame", T::Int, "",
                  "at most this many impostors are re-made per frame, those made longest ago "
                  "first (a nebula without an impostor always gets one)"),
            0, 1000000);
    between(
        t.add(&LodSettings::fullResolutionBudgetMib, "full_resolution_budget_mib", T::Number, "MiB",
              "GPU memory for the full-resolution textures of all nebulae together; a "
              "nebula far away holds only its impostor level, and what no longer fits is "
              "dropped, least recently needed first (0: every nebula ray-casts its impostor "
              "level)"),
        0, 1048576);
    between(t.add(&LodSettings::preloadPx, "preload_px", T::Number, "px",
                  "a nebula's full-resolution data is prepared in the background once its "
                  "projected size comes within this many pixels of `impostor_below_px`, so that "
                  "it is resident before the fade begins"),
            0, 16384);
}

}  // namespace nebula
