#pragma once
// Internal to the scene library: a parsed TOML tree written back as text, the way a person
// writes a scene file (plain keys first, then [tables] and [[arrays of tables]] with their
// dotted names), numbers in their shortest exact form (formatNumber: 0.45, not toml++'s
// 0.45000000000000001). Only what scene files hold: tables, arrays, strings, integers, floats
// and booleans; anything else (dates, times) is written as toml++ writes it.

#include <toml++/toml.h>

#include <string>

namespace nebula {

std::string tomlText(const toml::table& root);

}  // namespace nebula
