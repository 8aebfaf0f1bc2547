// <emitter> elements -> Scene::emitters: area (attached to a shape), point, spot, constant,
// envmap, directional; sunsky/sky/sun warn and fall back to a constant environment.
#pragma once

#include "scenes/mitsuba/build_context.h"

namespace pg::mitsuba {

// Builds the area emitter `emitter` attached to Scene::meshes[meshIndex] and links both ways
// (Mesh::emitter, Emitter::mesh). Throws SceneError if `emitter` is not of type area.
int32_t buildAreaEmitter(BuildContext& context, const XmlNode& emitter, int32_t meshIndex);

// Builds a top-level emitter. Area emitters are skipped here (the shapes that reference them
// build them). Throws SceneError for unsupported types and bad parameters.
void buildStandaloneEmitter(BuildContext& context, const XmlNode& emitter);

}  // namespace pg::mitsuba
