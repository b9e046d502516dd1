#include "scene/ViewScript.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>

#include "data/CatalogText.h"
#include "data/InputError.h"
#include "data/InputFile.h"
#include "scene/SceneSchema.h"
#include "scene/SceneText.h"

namespace nebula {

namespace {

constexpr size_t kMaxScriptBytes = 1 << 20;

const std::vector<std::string> kKeyNames = {"space",     "escape", "return",  "tab",
                                            "backspace", "f11",    "up",      "down",
                                            "left",      "right",  "page_up", "page_down"};

bool validKeyName(const std::string& k)
{
    if (k.size() == 1) return k[0] > 32 && k[0] < 127;
    for (const std::string& name : kKeyNames)
        if (k == name) return true;
    return false;
}

// The schema key a `set` path names, with how many numbers it takes (0: a text value).
struct SetTarget {
    const SchemaKey* key = nullptr;
    int numbers = 1;
};

SetTarget setTarget(const std::string& path)
{
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos) return {};
    const std::string section = path.substr(0, dot), name = path.substr(dot + 1);
    for (const SchemaKey& key : sceneSchemaKeys())
        if (schemaSectionPath(key.section) == section && key.name == name) {
            const bool vector = key.type == SchemaType::Vec3 || key.type == SchemaType::Colour;
            const bool word = key.type == SchemaType::String || key.type == SchemaType::Bool;
            return {&key, word ? 0 : vector ? 3 : 1};
        }
    return {};
}

// Whether `value` is inside the key's bounds; "expected ..." otherwise.
std::string outOfBounds(const SchemaKey& key, double value)
{
    const bool low =
        key.min && (key.min->exclusive ? !(value > key.min->value) : !(value >= key.min->value));
    const bool high =
        key.max && (key.max->exclusive ? !(value < key.max->value) : !(value <= key.max->value));
    const bool colourNegative = key.type == SchemaType::Colour && value < 0.0;
    const bool notInteger = key.type == SchemaType::Int && value != std::floor(value);
    const bool notPowerOfTwo =
        key.powerOfTwo && !(value >= 1.0 && std::exp2(std::round(std::log2(value))) == value);
    return low || high || colourNegative || notInteger || notPowerOfTwo ? describeExpectation(key)
                                                                        : "";
}

}  // namespace

const std::vector<std::string>& viewScriptSetKeys()
{
    static const std::vector<std::string> keys = {"render.exposure",
                                                  "render.tone_map",
                                                  "render.opacity",
                                                  "render.steps",
                                                  "render.resolution_scale",
                                                  "render.band_exposure",
                                                  "render.histogram_normalization",
                                                  "render.histogram_low_percentile",
                                                  "render.histogram_high_percentile",
                                                  "render.histogram_overlay",
                                                  "lod.impostor_below_px",
                                                  "lod.fade_px",
                                                  "lod.impostor_size",
                                                  "lod.refresh_angle_deg",
                                                  "lod.refreshes_per_frame",
                                                  "lod.full_resolution_budget_mib",
                                                  "nebula.dust.density_scale",
                                                  "nebula.dust.albedo",
                                                  "nebula.dust.g",
                                                  "nebula.dust.r_v",
                                                  "nebula.dust.multiple_scattering",
                                                  "nebula.emission.halpha_strength",
                                                  "nebula.emission.oiii_strength",
                                                  "nebula.emission.halpha_color",
                                                  "nebula.emission.oiii_color",
                                                  "nebula.band_exposure",
                                                  "nebula.star.luminosity_lsun",
                                                  "nebula.star.temperature_k",
                                                  "nebula.star.offset_pc",
                                                  "labels"};
    return keys;
}

std::vector<ViewScriptEvent> parseViewScript(const std::string& text, const std::string& name)
{
    static const std::map<std::string, std::pair<ViewScriptAction, int>> actions = {
        // action -> (event, number of arguments; -1: one name, the rest of the line)
        {"key", {ViewScriptAction::Key, -1}},
        {"keydown", {ViewScriptAction::KeyDown, -1}},
        {"keyup", {ViewScriptAction::KeyUp, -1}},
        {"click", {ViewScriptAction::Click, 2}},
        {"drag", {ViewScriptAction::Drag, 4}},
        {"set", {ViewScriptAction::Set, 0}},
        {"select", {ViewScriptAction::Select, -1}},
        {"goto", {ViewScriptAction::GoTo, -1}},
        {"wait", {ViewScriptAction::Wait, 0}},
        {"screenshot", {ViewScriptAction::Screenshot, 0}},
        {"save", {ViewScriptAction::Save, 0}},
        {"quit", {ViewScriptAction::Quit, 0}}};
    std::vector<ViewScriptEvent> events;
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    double lastTime = 0.0;
    while (std::getline(lines, line)) {
        ++number;
        auto fail = [&](const std::string& what) {
            throw InputError(name + ":" + std::to_string(number) + ": " + what);
        };
        if (const size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream words(line);
        std::vector<std::string> w{std::istream_iterator<std::string>(words),
                                   std::istream_iterator<std::string>()};
        if (w.empty()) continue;
        ViewScriptEvent event;
        event.line = number;
        if (!parseFiniteNumber(w[0], event.timeSeconds) || event.timeSeconds < 0.0)
            fail("expected a time in seconds >= 0 first, got " + quoteForMessage(w[0]));
        if (event.timeSeconds < lastTime)
            fail("times must not decrease: " + formatNumber(event.timeSeconds) + " after " +
                 formatNumber(lastTime));
        lastTime = event.timeSeconds;
        if (w.size() < 2) fail("expected an action after the time");
        const auto found = actions.find(w[1]);
        if (found == actions.end()) {
            std::vector<std::string> names;
            for (const auto& [n, a] : actions) names.push_back(n);
            const std::string near = closestName(w[1], names);
            fail("unknown action " + quoteForMessage(w[1]) +
                 (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
        }
        event.action = found->second.first;
        const int arguments = found->second.second;
        const std::vector<std::string> args(w.begin() + 2, w.end());
        if (arguments == -1) {
            if (args.empty()) fail(w[1] + ": expected a name");
            for (size_t i = 0; i < args.size(); ++i) event.name += (i ? " " : "") + args[i];
            const bool isKey = event.action == ViewScriptAction::Key ||
                               event.action == ViewScriptAction::KeyDown ||
                               event.action == ViewScriptAction::KeyUp;
            if (isKey && !validKeyName(event.name))
                fail(w[1] + ": unknown key " + quoteForMessage(event.name) +
                     " (a printable character, or one of space, escape, return, tab, backspace, "
                     "f11, up, down, left, right, page_up, page_down)");
        } else if (event.action == ViewScriptAction::Set) {
            if (args.size() < 2) fail("set: expected a key and a value");
            std::string path = args[0];
            std::smatch m;
            if (std::regex_match(path, m, std::regex(R"(nebula\.star\[(\d{1,4})\]\.(\w+))"))) {
                event.starIndex = std::stoi(m[1]);
                path = "nebula.star." + std::string(m[2]);
            } else if (path.rfind("nebula.star.", 0) == 0) {
                fail("set: " + quoteForMessage(path) + ": say which star, e.g. nebula.star[0]." +
                     path.substr(12));
            }
            bool known = false;
            for (const std::string& k : viewScriptSetKeys()) known |= k == path;
            if (!known)
                fail("set: " + quoteForMessage(path) + " is not on the panel (" +
                     std::to_string(viewScriptSetKeys().size()) +
                     " keys are: render.exposure, nebula.dust.albedo, nebula.star[J].offset_pc, "
                     "...)");
            event.name = path;
            const std::vector<std::string> values(args.begin() + 1, args.end());
            if (path == "labels") {
                if (values.size() != 1 || (values[0] != "true" && values[0] != "false"))
                    fail("set labels: expected true or false");
                event.text = values[0];
            } else {
                const SetTarget target = setTarget(path);
                if (!target.key) fail("set: " + path + " is not a scene key");
                if (target.numbers == 0) {
                    if (values.size() != 1) fail("set " + path + ": expected one word");
                    std::vector<std::string> choices = target.key->choices;
                    if (target.key->type == SchemaType::Bool) choices = {"true", "false"};
                    bool ok = choices.empty();
                    for (const std::string& c : choices) ok |= c == values[0];
                    if (!ok)
                        fail("set " + path + ": expected " + describeExpectation(*target.key) +
                             ", got " + quoteForMessage(values[0]));
                    event.text = values[0];
                } else {
                    if (int(values.size()) != target.numbers)
                        fail("set " + path + ": expected " + std::to_string(target.numbers) +
                             (target.numbers == 1 ? " number" : " numbers") + ", got " +
                             std::to_string(values.size()));
                    for (const std::string& v : values) {
                        double x = 0.0;
                        if (!parseFiniteNumber(v, x))
                            fail("set " + path + ": expected a finite number, got " +
                                 quoteForMessage(v));
                        if (const std::string why = outOfBounds(*target.key, x); !why.empty())
                            fail("set " + path + ": expected " + why + ", got " + v);
                        event.numbers.push_back(x);
                    }
                }
            }
        } else {
            if (int(args.size()) != arguments)
                fail(w[1] + ": expected " +
                     (arguments == 0 ? std::string("nothing after it")
                                     : std::to_string(arguments) + " numbers") +
                     ", got " + std::to_string(args.size()) + " words");
            for (const std::string& a : args) {
                double x = 0.0;
                if (!parseFiniteNumber(a, x) || x < 0.0 || x > 65535.0)
                    fail(w[1] + ": expected window pixels (0 to 65535), got " + quoteForMessage(a));
                event.numbers.push_back(x);
            }
        }
        events.push_back(std::move(event));
    }
    return events;
}

std::vector<ViewScriptEvent> readViewScript(const std::string& path)
{
    if (const std::string problem = regularFileProblem(path); !problem.empty())
        throw InputError("--script: " + problem);
    std::ifstream in(path, std::ios::binary);
    std::string text(kMaxScriptBytes + 1, '\0');
    in.read(text.data(), std::streamsize(text.size()));
    text.resize(size_t(in.gcount()));
    if (text.size() > kMaxScriptBytes)
        throw InputError(path + ": a script of more than 1 MiB (expected a few lines of events)");
    if (text.find('\0') != std::string::npos)
        throw InputError(path + ": a binary file (NUL byte), expected text lines of events");
    return parseViewScript(text, path);
}

}  // namespace nebula
