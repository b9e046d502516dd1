// What the schema says in words: the "expected ..." phrase of a key, a value as TOML, and the
// example scene of the reference.

#include <cmath>

#include "scene/SceneSchema.h"
#include "scene/SceneText.h"

namespace nebula {

namespace {

std::string describeBounds(const SchemaKey& key)
{
    // Bounds read as plain numbers ("> 0"), whichever type the key has.
    auto number = [](double v) {
        return v == std::floor(v) && std::fabs(v) < 1e15 ? std::to_string(static_cast<int64_t>(v))
                                                         : formatNumber(v);
    };
    if (key.min && key.max && !key.min->exclusive && !key.max->exclusive)
        return "from " + number(key.min->value) + " to " + number(key.max->value);
    std::string text;
    if (key.min) text += (key.min->exclusive ? "> " : ">= ") + number(key.min->value);
    if (key.max) {
        if (!text.empty()) text += " and ";
        text += (key.max->exclusive ? "< " : "<= ") + number(key.max->value);
    }
    return text;
}

}  // namespace

std::string describeExpectation(const SchemaKey& key)
{
    if (!key.expectationOverride.empty()) return key.expectationOverride;
    switch (key.type) {
        case SchemaType::Int: {
            const std::string bounds = describeBounds(key);
            std::string text = key.powerOfTwo ? "a power of two" : "an integer";
            return bounds.empty() ? text : text + " " + bounds;
        }
        case SchemaType::Number: {
            const std::string bounds = describeBounds(key);
            return bounds.empty() ? "a finite number" : "a number " + bounds;
        }
        case SchemaType::Bool:
            return "true or false";
        case SchemaType::Angle:
            return std::string(key.angleKind == AngleKind::RightAscension
                                   ? "a right ascension (\"05h35m17.3s\" or degrees"
                                   : "a declination (\"-05d23m28s\" or degrees") +
                   (describeBounds(key).empty() ? "" : " " + describeBounds(key)) + ")";
        case SchemaType::String: {
            if (key.choices.empty()) return key.nonEmpty ? "a non-empty string" : "a string";
            std::string text = "one of ";
            for (size_t i = 0; i < key.choices.size(); ++i)
                text += (i ? ", " : "") + quoteForMessage(key.choices[i]);
            return text;
        }
        case SchemaType::Vec3:
        case SchemaType::Colour: {
            std::string text = "an array of 3 numbers";
            const std::string bounds = describeBounds(key);
            if (!bounds.empty()) text += ", each " + bounds;
            if (key.nonZero) text += ", not all zero";
            return text;
        }
    }
    return "a value";
}

std::string formatSchemaValue(const SchemaValue& value)
{
    struct Formatter {
        std::string operator()(int64_t v) const { return std::to_string(v); }
        std::string operator()(double v) const { return formatNumber(v); }
        std::string operator()(bool v) const { return v ? "true" : "false"; }
        std::string operator()(const std::string& v) const { return quoteForMessage(v, 200); }
        std::string operator()(const glm::dvec3& v) const { return formatVec3(v); }
    };
    return std::visit(Formatter{}, value);
}

std::string minimalSceneExample()
{
    return "format = 1\n"
           "\n"
           "[render]\n"
           "width = 256\n"
           "height = 256\n"
           "tone_map = \"aces\"\n"
           "\n"
           "[camera]\n"
           "position = [0.0, -30.0, 5.0]\n"
           "look_at = [0.0, 0.0, 0.0]\n"
           "\n"
           "[[nebula]]\n"
           "name = \"bubble\"\n"
           "size_pc = 12.0\n"
           "\n"
           "[nebula.generator]\n"
           "seed = 7\n"
           "resolution = 64\n"
           "\n"
           "[nebula.dust]\n"
           "density_scale = 6.0\n"
           "\n"
           "[[nebula.star]]\n"
           "temperature_k = 25000.0\n"
           "luminosity_lsun = 20000.0\n";
}

}  // namespace nebula
