// Struct members to and from SchemaValue, and the names of the enums a scene file spells as
// strings: what KeyTable::add needs to read defaults from structs and store values into them.

#include "scene/SceneSchemaTable.h"

namespace nebula {

namespace {

// Every tone curve, in enum order; physics owns the names (parseToneMap/toneMapName).
constexpr ToneMap kToneMaps[] = {ToneMap::Linear, ToneMap::Reinhard, ToneMap::Aces};
constexpr OpticsModel kOpticsModels[] = {OpticsModel::ReflectionEmission,
                                         OpticsModel::EmissionAbsorption};
constexpr ClockMode kClockModes[] = {ClockMode::Loop, ClockMode::Once, ClockMode::Bounce};
constexpr HistogramNormalization kHistogramNormalizations[] = {HistogramNormalization::Off,
                                                               HistogramNormalization::Luminance,
                                                               HistogramNormalization::PerBand};

// The names a scene file spells each value of an enum with, in enum order.
template <class Enum, size_t N>
std::vector<std::string> namesOf(const Enum (&values)[N], const char* (*nameOf)(Enum))
{
    std::vector<std::string> out;
    for (Enum value : values) out.emplace_back(nameOf(value));
    return out;
}

}  // namespace

SchemaValue toSchemaValue(int v) { return int64_t{v}; }
SchemaValue toSchemaValue(uint32_t v) { return int64_t{v}; }
SchemaValue toSchemaValue(double v) { return v; }
SchemaValue toSchemaValue(bool v) { return v; }
SchemaValue toSchemaValue(const std::string& v) { return v; }
SchemaValue toSchemaValue(const glm::dvec3& v) { return v; }
SchemaValue toSchemaValue(ToneMap v) { return std::string(toneMapName(v)); }
SchemaValue toSchemaValue(const std::optional<glm::dvec3>& v)
{
    return v.value_or(glm::dvec3(0.0));
}
SchemaValue toSchemaValue(OpticsModel v) { return std::string(opticsModelName(v)); }
SchemaValue toSchemaValue(ClockMode v) { return std::string(clockModeName(v)); }
SchemaValue toSchemaValue(const std::optional<double>& v) { return v.value_or(0.0); }
SchemaValue toSchemaValue(HistogramNormalization v)
{
    return std::string(histogramNormalizationName(v));
}

// The narrowing conversions cannot lose data: the loader has checked the range.
void fromSchemaValue(const SchemaValue& v, int& out)
{
    out = static_cast<int>(std::get<int64_t>(v));
}
void fromSchemaValue(const SchemaValue& v, uint32_t& out)
{
    out = static_cast<uint32_t>(std::get<int64_t>(v));
}
void fromSchemaValue(const SchemaValue& v, double& out) { out = std::get<double>(v); }
void fromSchemaValue(const SchemaValue& v, bool& out) { out = std::get<bool>(v); }
void fromSchemaValue(const SchemaValue& v, std::string& out) { out = std::get<std::string>(v); }
void fromSchemaValue(const SchemaValue& v, glm::dvec3& out) { out = std::get<glm::dvec3>(v); }
void fromSchemaValue(const SchemaValue& v, std::optional<double>& out)
{
    out = std::get<double>(v);
}
void fromSchemaValue(const SchemaValue& v, std::optional<glm::dvec3>& out)
{
    out = std::get<glm::dvec3>(v);
}
void fromSchemaValue(const SchemaValue& v, OpticsModel& out)
{
    for (OpticsModel model : kOpticsModels)
        if (std::get<std::string>(v) == opticsModelName(model)) out = model;
}
void fromSchemaValue(const SchemaValue& v, ClockMode& out)
{
    for (ClockMode mode : kClockModes)
        if (std::get<std::string>(v) == clockModeName(mode)) out = mode;
}
void fromSchemaValue(const SchemaValue& v, ToneMap& out)
{
    parseToneMap(std::get<std::string>(v), out);
}
void fromSchemaValue(const SchemaValue& v, HistogramNormalization& out)
{
    parseHistogramNormalization(std::get<std::string>(v), out);
}

std::vector<std::string> histogramNormalizationChoices()
{
    return namesOf(kHistogramNormalizations, histogramNormalizationName);
}

const std::vector<std::string>& toneMapChoices()
{
    static const std::vector<std::string> names = namesOf(kToneMaps, toneMapName);
    return names;
}

const std::vector<std::string>& opticsModelChoices()
{
    static const std::vector<std::string> names = namesOf(kOpticsModels, opticsModelName);
    return names;
}

const char* opticsModelName(OpticsModel model)
{
    return model == OpticsModel::EmissionAbsorption ? "emission_absorption" : "reflection_emission";
}

const std::vector<std::string>& clockModeChoices()
{
    static const std::vector<std::string> names = namesOf(kClockModes, clockModeName);
    return names;
}

const char* clockModeName(ClockMode mode)
{
    switch (mode) {
        case ClockMode::Loop:
            return "loop";
        case ClockMode::Once:
            return "once";
        case ClockMode::Bounce:
            return "bounce";
    }
    return "loop";
}

}  // namespace nebula
