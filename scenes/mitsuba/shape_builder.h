// <shape> elements -> Scene::meshes in world space: obj, ply, serialized (shape_index),
// rectangle, cube, sphere (center, radius), disk; to_world, flip_normals, face_normals; the
// shape's bsdf (nested or by ref; Mitsuba's default diffuse 0.5 when none) and area emitter.
#pragma once

#include "scenes/mitsuba/build_context.h"

namespace pg::mitsuba {

// Builds one <shape>. Throws SceneError (file:line, plugin, parameter) for unsupported types,
// unreadable or malformed mesh files, a singular to_world, or more than one bsdf/emitter.
void buildShape(BuildContext& context, const XmlNode& shape);

// Per-vertex normals as the angle-weighted average of the adjacent face normals (what Mitsuba
// computes for meshes that come without normals). Vertices of degenerate-only faces get +z.
std::vector<glm::vec3> computeVertexNormals(const Mesh& mesh);

}  // namespace pg::mitsuba
