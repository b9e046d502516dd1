#pragma once
// Internal to the scene library: how the schema table of SceneSchema.h is built. Each section's
// keys and rules are declared in their own file (SceneSchemaRender.cpp, SceneSchemaNebula.cpp,
// ...); SceneSchema.cpp is the registry that lists the sections and calls those files in order.
//
// A key bound to a struct member is declared with KeyTable::add(&Part::member, ...), which reads
// its default from a default-constructed Part and stores into the Part of the scene being read.
// Where that Part lives is said once per struct, by a SchemaPart<Part> specialisation in the
// section's file:
//
//   template <>
//   struct SchemaPart<LodSettings> {
//       static constexpr SchemaSection section = SchemaSection::Lod;
//       static LodSettings& of(Scene& scene, NebulaSettings&) { return scene.lod; }
//   };

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scene/SceneSchema.h"

namespace nebula {

template <class Part>
struct SchemaPart;

// ---- member <-> SchemaValue (SceneSchemaValues.cpp) ---------------------------------------

SchemaValue toSchemaValue(int v);
SchemaValue toSchemaValue(uint32_t v);
SchemaValue toSchemaValue(double v);
SchemaValue toSchemaValue(bool v);
SchemaValue toSchemaValue(const std::string& v);
SchemaValue toSchemaValue(const glm::dvec3& v);
SchemaValue toSchemaValue(const std::optional<glm::dvec3>& v);
// Only for keys without a default (noDefault): the value is never shown.
SchemaValue toSchemaValue(const std::optional<double>& v);
SchemaValue toSchemaValue(ToneMap v);
SchemaValue toSchemaValue(OpticsModel v);
SchemaValue toSchemaValue(ClockMode v);
SchemaValue toSchemaValue(HistogramNormalization v);

// The loader has checked type, range and choices, so these cannot fail or lose data.
void fromSchemaValue(const SchemaValue& v, int& out);
void fromSchemaValue(const SchemaValue& v, uint32_t& out);
void fromSchemaValue(const SchemaValue& v, double& out);
void fromSchemaValue(const SchemaValue& v, bool& out);
void fromSchemaValue(const SchemaValue& v, std::string& out);
void fromSchemaValue(const SchemaValue& v, glm::dvec3& out);
void fromSchemaValue(const SchemaValue& v, std::optional<double>& out);
void fromSchemaValue(const SchemaValue& v, std::optional<glm::dvec3>& out);
void fromSchemaValue(const SchemaValue& v, OpticsModel& out);
void fromSchemaValue(const SchemaValue& v, ClockMode& out);
void fromSchemaValue(const SchemaValue& v, ToneMap& out);
void fromSchemaValue(const SchemaValue& v, HistogramNormalization& out);

// ---- building the table ---------------------------------------------------------------------

class KeyTable {
public:
    template <class Part, class Member>
    SchemaKey& add(Member Part::*member, std::string name, SchemaType type, std::string unit,
                   std::string description)
    {
        SchemaKey key;
        key.section = SchemaPart<Part>::section;
        key.name = std::move(name);
        key.type = type;
        key.unit = std::move(unit);
        key.description = std::move(description);
        key.defaultValue =
            toSchemaValue(SchemaPart<Part>::of(_defaultScene, _defaultNebula).*member);
        key.store = [member](Scene& scene, NebulaSettings& nebula, const SchemaValue& value) {
            fromSchemaValue(value, SchemaPart<Part>::of(scene, nebula).*member);
        };
        _keys.push_back(std::move(key));
        return _keys.back();
    }

    // A key with no struct member of its own (`format`, the sky placement keys).
    SchemaKey& addUnbound(SchemaKey key)
    {
        _keys.push_back(std::move(key));
        return _keys.back();
    }

    std::vector<SchemaKey> take() { return std::move(_keys); }

private:
    // One default [[star]] and [[flight.key]], so that their keys' defaults can be read like
    // any other's.
    static Scene defaultScene()
    {
        Scene scene;
        scene.starList.emplace_back();
        scene.flight.keys.emplace_back();
        scene.flightKeyInputs.emplace_back();
        return scene;
    }

    // One default [[nebula.star]] likewise.
    static NebulaSettings defaultNebula()
    {
        NebulaSettings nebula;
        nebula.stars.emplace_back();
        return nebula;
    }

    Scene _defaultScene = defaultScene();
    NebulaSettings _defaultNebula = defaultNebula();
    std::vector<SchemaKey> _keys;
};

inline SchemaKey& between(SchemaKey& key, double lo, double hi)
{
    key.min = SchemaBound{lo, false};
    key.max = SchemaBound{hi, false};
    return key;
}

inline SchemaKey& positive(SchemaKey& key, double hi)
{
    key.min = SchemaBound{0.0, true};
    key.max = SchemaBound{hi, false};
    return key;
}

// Optional keys whose absence means something no value can stand for ("from the data", "not
// placed this way"): the reference says "not given".
inline SchemaKey& withoutDefault(SchemaKey& key)
{
    key.noDefault = true;
    key.defaultValue.reset();
    return key;
}

// The sky-placement keys ra, dec, galactic_l_deg, galactic_b_deg and distance_pc of a table
// whose SkyPlacement `skyOf` returns (SceneSchemaSky.cpp). `what` names the thing placed in the
// descriptions. The loader turns them into a position with SceneValidator::resolveSky.
using SkyPlacementOf = std::function<SkyPlacement&(Scene&, NebulaSettings&)>;
void addSkyKeys(KeyTable& t, SchemaSection section, SkyPlacementOf skyOf, const std::string& what);

// ---- the sections, in their own files; SceneSchema.cpp calls them ---------------------------

void addRenderKeys(KeyTable& t);      // SceneSchemaRender.cpp: [render]
void addCameraKeys(KeyTable& t);      // SceneSchemaCamera.cpp: [camera]
void addAnimationKeys(KeyTable& t);   // SceneSchemaCamera.cpp: [animation]
void addClockKeys(KeyTable& t);       // SceneSchemaClock.cpp: [clock]
void addNebulaKeys(KeyTable& t);      // SceneSchemaNebula.cpp: [[nebula]], its generator, optics
void addReflectionKeys(KeyTable& t);  // SceneSchemaReflection.cpp: dust, emission, [[nebula.star]]
void addStarKeys(KeyTable& t);        // SceneSchemaStars.cpp: [stars], [[star]]
void addMilkyWayKeys(KeyTable& t);    // SceneSchemaStars.cpp: [milky_way]
void addOverlayKeys(KeyTable& t);     // SceneSchemaStars.cpp: [overlay]
void addCatalogKeys(KeyTable& t);     // SceneSchemaStars.cpp: [catalogs]
void addLodKeys(KeyTable& t);         // SceneSchemaLod.cpp: [lod]
void addHiiRegionKeys(KeyTable& t);   // SceneSchemaHiiRegion.cpp: [nebula.hii_region]
void addPhotographKeys(KeyTable& t);  // SceneSchemaPhotograph.cpp: [nebula.photograph]
void addFlightKeys(KeyTable& t);      // SceneSchemaFlight.cpp: [flight], [[flight.key]]

void addCameraRules(std::vector<SchemaRule>& rules);
void addRenderRules(std::vector<SchemaRule>& rules);
void addClockRules(std::vector<SchemaRule>& rules);
void addHiiRegionRules(std::vector<SchemaRule>& rules);
void addNebulaRules(std::vector<SchemaRule>& rules);
void addStarRules(std::vector<SchemaRule>& rules);
void addMilkyWayRules(std::vector<SchemaRule>& rules);

}  // namespace nebula
