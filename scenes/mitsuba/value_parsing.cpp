#include "scenes/mitsuba/value_parsing.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

[[noreturn]] void fail(const SourceLocation& where, const std::string& what,
                       const std::string& text, const std::string& expected) {
    throw SceneError(where.str() + ": " + what + ": '" + text + "' is not " + expected);
}

std::string_view trim(std::string_view text) {
    while (!text.empty() && std::isspace((unsigned char)text.front())) text.remove_prefix(1);
    while (!text.empty() && std::isspace((unsigned char)text.back())) text.remove_suffix(1);
    return text;
}

// Parses exactly `token` as a finite float; returns false when it is not one.
bool parseFloatToken(std::string_view token, float* value) {
    if (token.empty()) return false;
    if (token.front() == '+') token.remove_prefix(1);
    double parsed = 0.0;
    auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), parsed,
                                        std::chars_format::general);
    if (error != std::errc() || end != token.data() + token.size()) return false;
    if (!std::isfinite(parsed) || std::fabs(parsed) > double(std::numeric_limits<float>::max()))
        return false;
    *value = float(parsed);
    return true;
}

}  // namespace

float parseFiniteFloat(const std::string& text, const SourceLocation& where,
                       const std::string& what) {
    float value = 0.0f;
    if (!parseFloatToken(trim(text), &value)) fail(where, what, text, "a finite number");
    return value;
}

std::vector<float> parseFloatList(const std::string& text, const SourceLocation& where,
                                  const std::string& what) {
    std::vector<float> values;
    size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (std::isspace((unsigned char)text[i]) || text[i] == ',')) ++i;
        if (i >= text.size()) break;
        size_t end = i;
        while (end < text.size() && !std::isspace((unsigned char)text[end]) && text[end] != ',')
            ++end;
        float value = 0.0f;
        if (!parseFloatToken(std::string_view(text).substr(i, end - i), &value))
            fail(where, what, text, "a list of finite numbers");
        values.push_back(value);
        i = end;
    }
    if (values.empty()) fail(where, what, text, "a list of finite numbers");
    return values;
}

int parseInteger(const std::string& text, const SourceLocation& where, const std::string& what) {
    std::string_view token = trim(text);
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    int value = 0;
    auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size())
        fail(where, what, text, "an integer");
    return value;
}

bool parseBoolean(const std::string& text, const SourceLocation& where, const std::string& what) {
    std::string lower;
    for (char c : trim(text)) lower += char(std::tolower((unsigned char)c));
    if (lower == "true") return true;
    if (lower == "false") return false;
    fail(where, what, text, "a boolean (true or false)");
}

std::string normalizeParameterName(const std::string& name) {
    std::string out;
    for (size_t i = 0; i < name.size(); ++i) {
        char c = name[i];
        bool upper = std::isupper((unsigned char)c);
        if (upper && i > 0) {
            char previous = name[i - 1];
            if (std::islower((unsigned char)previous) || std::isdigit((unsigned char)previous))
                out += '_';
        }
        out += char(std::tolower((unsigned char)c));
    }
    return out;
}

}  // namespace pg::mitsuba
