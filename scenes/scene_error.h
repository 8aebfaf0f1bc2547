// The one exception type for bad scene input. Its message always names where the problem is
// (file, line, plugin, parameter, value) so a user can fix the file without a debugger.
#pragma once

#include <stdexcept>
#include <string>

namespace pg {

class SceneError : public std::runtime_error {
public:
    explicit SceneError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace pg
