// Command-line value parsing shared by the benchmarks. Header-only: tools/*.cpp are one
// executable each.
#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pg::tools {

// `value` of `option` as a positive integer; throws std::invalid_argument naming both.
inline long parsePositive(const char* option, const char* value) {
    char* end = nullptr;
    const long parsed = std::strtol(value, &end, 10);
    if (end == value || *end != '\0' || parsed <= 0)
        throw std::invalid_argument(std::string(option) + ": expected a positive integer, got '" +
                                    value + "'");
    return parsed;
}

}  // namespace pg::tools
