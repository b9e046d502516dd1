// [clock]: the scene clock of time-evolving nebulae. SceneClock.h says how the keys act together.

#include "scene/SceneSchemaTable.h"
#include "scene/SceneText.h"

namespace nebula {

template <>
struct SchemaPart<ClockSettings> {
    static constexpr SchemaSection section = SchemaSection::Clock;
    static ClockSettings& of(Scene& scene, NebulaSettings&) { return scene.clock; }
};

void addClockKeys(KeyTable& t)
{
    using T = SchemaType;
    // start_myr, begin_myr and end_myr are "from the data" when absent, which no number can
    // stand for.
    withoutDefault(t.add(&ClockSettings::startMyr, "start_myr", T::Number, "Myr",
                         "nebula time at frame 0 (it may lie outside the range: `loop` and "
                         "`bounce` fold it in, `once` clamps it); not given: `begin_myr`"));
    t.add(&ClockSettings::rateMyrPerSecond, "rate_myr_per_s", T::Number, "Myr/s",
          "nebula time that passes per second of animation (frame / `frames_per_second` of "
          "[animation]); 0 holds the nebulae at `start_myr`, < 0 plays backward (with "
          "`mode = \"once\"` give `start_myr`, or it stays at `begin_myr`)");
    t.add(&ClockSettings::mode, "mode", T::String, "",
          "past the end of the range: \"loop\" jumps back to the other end, \"once\" stops "
          "at the end reached, \"bounce\" turns round (begin, end, begin, ...)")
        .choices = clockModeChoices();
    withoutDefault(t.add(&ClockSettings::beginMyr, "begin_myr", T::Number, "Myr",
                         "start of the range played; not given: the earliest time step of the "
                         "nebulae (their files' `/time_myr`, else step k at k Myr)"));
    withoutDefault(t.add(&ClockSettings::endMyr, "end_myr", T::Number, "Myr",
                         "end of the range played; not given: the latest time step of the "
                         "nebulae; where only one of `begin_myr` and `end_myr` is given and the "
                         "data's other end lies on its wrong side, the range shrinks to the time "
                         "given"));
}

void addClockRules(std::vector<SchemaRule>& rules)
{
    rules.push_back({SchemaSection::Clock,
                     {"begin_myr", "end_myr"},
                     "`begin_myr` < `end_myr` when both are given",
                     [](const Scene& scene, const NebulaSettings&) -> std::string {
                         const ClockSettings& c = scene.clock;
                         if (!c.beginMyr || !c.endMyr || *c.beginMyr < *c.endMyr) return {};
                         return "expected begin_myr < end_myr, got " + formatNumber(*c.beginMyr) +
                                " >= " + formatNumber(*c.endMyr);
                     }});
}

}  // namespace nebula
