// Strict parsing of the numbers, lists and booleans written in Mitsuba attributes. Every
// function throws SceneError with `where` (file:line) and `what` (plugin and parameter) in the
// message when the text is not exactly what it should be: trailing garbage, NaN, Inf,
// out-of-range values and empty strings are all errors, never silently turned into zero.
#pragma once

#include <string>
#include <vector>

#include "scenes/scene.h"

namespace pg::mitsuba {

// One finite float ("0.5", "-1e-3"). `what` names the plugin/parameter for the message.
float parseFiniteFloat(const std::string& text, const SourceLocation& where,
                       const std::string& what);

// A list of finite floats separated by commas and/or whitespace ("1, 2 3").
std::vector<float> parseFloatList(const std::string& text, const SourceLocation& where,
                                  const std::string& what);

// One integer in int range ("64", "-1"); no fraction, no exponent.
int parseInteger(const std::string& text, const SourceLocation& where, const std::string& what);

// "true" or "false" (any case).
bool parseBoolean(const std::string& text, const SourceLocation& where, const std::string& what);

// Mitsuba 0.6 used camelCase names (toWorld, intIOR, shapeIndex), 3.x snake_case (to_world,
// int_ior, shape_index). Returns the snake_case form so both dialects meet in one name:
// an underscore goes before an upper-case letter that follows a lower-case letter or digit,
// then everything is lower-cased ("intIOR" -> "int_ior", "sampleCount" -> "sample_count").
std::string normalizeParameterName(const std::string& name);

}  // namespace pg::mitsuba
