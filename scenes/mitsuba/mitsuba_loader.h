// Mitsuba scene loader: the 0.6 and 3.x XML dialects (camelCase and snake_case parameter names),
// <default>/$name parameters with -D overrides, <include>, <ref>, transforms, shapes, bsdfs,
// textures, emitters, sensor/film/sampler/integrator. Loading is staged (STYLE.md 7): the XML is
// parsed into nodes that remember file and line, then the Scene is built from them.
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include "scenes/scene.h"

namespace pg {

struct MitsubaLoadOptions {
    // -D name=value overrides; they win over <default> values in the file.
    std::map<std::string, std::string> parameters;
    // Called once per warning as it happens (also collected in Scene::warnings).
    void (*warningCallback)(const std::string& message) = nullptr;
};

// Loads a scene file. Throws SceneError (file:line, plugin, parameter, value) on bad input.
Scene loadMitsubaScene(const std::string& path, const MitsubaLoadOptions& options = {});

// Same, from XML text; `virtualPath` is used in messages and to resolve relative paths.
Scene loadMitsubaSceneFromString(const std::string& xml, const std::string& virtualPath,
                                 const MitsubaLoadOptions& options = {});

}  // namespace pg
