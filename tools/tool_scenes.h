// The scenes the benchmarks and the evaluation program take on their command lines: a Mitsuba
// XML file, or "builtin" for the built-in Cornell box, validated and resized to a film width
// (the height follows the scene's aspect). Header-only: tools/*.cpp are one executable each.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/scene.h"

namespace pg::tools {

inline const char* const kBuiltInSceneName = "builtin";

// Throws SceneError (naming the file, line and value) for a scene that does not load.
inline Scene loadToolScene(const std::string& path, int width) {
    Scene scene = path == kBuiltInSceneName ? makeCornellBoxScene() : loadMitsubaScene(path);
    validateScene(scene);
    const double aspect = double(scene.film.height) / double(scene.film.width);
    scene.film.width = width;
    scene.film.height = std::max(1, int(std::lround(width * aspect)));
    return scene;
}

}  // namespace pg::tools
