// SceneValidator::readValue: a TOML value checked against its SchemaKey (type, bounds, choices,
// sky angles) with an "expected ..., got ..." message at the value when it does not fit.

#include <algorithm>
#include <cmath>

#include "physics/coordinates.h"
#include "scene/SceneText.h"
#include "scene/SceneValidator.h"

namespace nebula {

namespace {

bool withinBounds(const SchemaKey& key, double v)
{
    if (key.min && (key.min->exclusive ? !(v > key.min->value) : !(v >= key.min->value)))
        return false;
    if (key.max && (key.max->exclusive ? !(v < key.max->value) : !(v <= key.max->value)))
        return false;
    return true;
}

// Accepts integers where a number is expected; `text` is the value as the user wrote it.
bool readNumber(const toml::node& node, double& out, std::string& text)
{
    if (const auto* i = node.as_integer()) {
        out = static_cast<double>(i->get());
        text = std::to_string(i->get());
        return true;
    }
    if (const auto* f = node.as_floating_point()) {
        out = f->get();
        text = formatNumber(out);
        return true;
    }
    return false;
}

}  // namespace

// What was found, for "expected X, got Y" when the type is wrong.
std::string describeFound(const toml::node& node)
{
    switch (node.type()) {
        case toml::node_type::integer:
            return "an integer (" + std::to_string(**node.as_integer()) + ")";
        case toml::node_type::floating_point:
            return "a number (" + formatNumber(**node.as_floating_point()) + ")";
        case toml::node_type::boolean:
            return std::string("a boolean (") + (**node.as_boolean() ? "true" : "false") + ")";
        case toml::node_type::string:
            return "a string (" + quoteForMessage(**node.as_string()) + ")";
        case toml::node_type::array: {
            const size_t n = node.as_array()->size();
            return n == 1 ? "an array of 1 value" : "an array of " + std::to_string(n) + " values";
        }
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        case toml::node_type::none:
            break;
    }
    return "nothing";
}

bool SceneValidator::readValue(const toml::node& node, const SchemaKey& key,
                               const std::string& path, SchemaValue& out)
{
    const Place at = placeOf(node);
    auto fail = [&](const std::string& found) {
        report(at, path, "expected " + describeExpectation(key) + ", got " + found);
        return false;
    };

    switch (key.type) {
        case SchemaType::Int: {
            if (const auto* f = node.as_floating_point()) {
                const double v = f->get();
                std::string found = formatNumber(v);
                if (std::isfinite(v) && v == std::floor(v))
                    found += " (write an integer without a decimal point)";
                return fail(found);
            }
            const auto* i = node.as_integer();
            if (!i) return fail(describeFound(node));
            const int64_t v = i->get();
            const bool powerOk = !key.powerOfTwo || (v > 0 && (v & (v - 1)) == 0);
            if (!withinBounds(key, static_cast<double>(v)) || !powerOk)
                return fail(std::to_string(v));
            out = v;
            return true;
        }
        case SchemaType::Number: {
            double v = 0.0;
            std::string text;
            if (!readNumber(node, v, text)) return fail(describeFound(node));
            if (!std::isfinite(v) || !withinBounds(key, v)) return fail(text);
            out = v;
            return true;
        }
        case SchemaType::Bool: {
            const auto* b = node.as_boolean();
            if (!b) return fail(describeFound(node));
            out = b->get();
            return true;
        }
        case SchemaType::String: {
            const auto* s = node.as_string();
            if (!s) return fail(describeFound(node));
            const std::string& v = s->get();
            if (key.nonEmpty && v.empty()) return fail("\"\"");
            if (!key.choices.empty() &&
                std::find(key.choices.begin(), key.choices.end(), v) == key.choices.end()) {
                const std::string guess = closestName(v, key.choices);
                return fail(quoteForMessage(v) +
                            (guess.empty() ? "" : "; did you mean \"" + guess + "\"?"));
            }
            out = v;
            return true;
        }
        case SchemaType::Vec3:
        case SchemaType::Colour:
            return readVec3(node, key, path, out);
        case SchemaType::Angle: {
            double v = 0.0;
            std::string text;
            if (readNumber(node, v, text)) {
                if (!std::isfinite(v) || !withinBounds(key, v)) return fail(text);
                out = v;
                return true;
            }
            const auto* s = node.as_string();
            if (!s) return fail(describeFound(node));
            // coordinates.h's message names the text and what is wrong with it.
            const AngleParse angle = key.angleKind == AngleKind::RightAscension
                                         ? parseRightAscension(s->get())
                                         : parseDeclination(s->get());
            if (!angle.ok) return fail(quoteForMessage(s->get()) + " (" + angle.error + ")");
            out = angle.value;
            return true;
        }
    }
    return false;
}

bool SceneValidator::readVec3(const toml::node& node, const SchemaKey& key, const std::string& path,
                              SchemaValue& out)
{
    const toml::array* array = node.as_array();
    if (!array || array->size() != 3) {
        report(placeOf(node), path,
               "expected " + describeExpectation(key) + ", got " + describeFound(node));
        return false;
    }
    // Each component is checked on its own so the message points at the bad one.
    SchemaKey component = key;
    component.type = SchemaType::Number;
    component.nonZero = false;
    component.expectationOverride.clear();
    glm::dvec3 v{0.0};
    bool ok = true;
    for (size_t i = 0; i < 3; ++i) {
        SchemaValue c;
        if (readValue(*array->get(i), component, path + "[" + std::to_string(i) + "]", c))
            v[static_cast<glm::length_t>(i)] = std::get<double>(c);
        else
            ok = false;
    }
    if (!ok) return false;
    if (key.nonZero && v == glm::dvec3(0.0)) {
        report(placeOf(node), path,
               "expected " + describeExpectation(key) + ", got " + formatVec3(v));
        return false;
    }
    out = v;
    return true;
}

}  // namespace nebula
