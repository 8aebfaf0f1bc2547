// <shape> elements -> Scene::meshes: obj, ply, serialized (shape_index), rectangle, cube, sphere
// (center, radius), disk, cylinder; to_world, flip_normals, face_normals; the shape's bsdf
// (nested or by ref; Mitsuba's default diffuse 0.5 when none) and area emitter. shapegroup and
// instance (Mitsuba 0.6 and 3) stay instanced: a shapegroup renders nothing by itself; the first
// instance that refers to it places its shapes once, in the group's space (their own to_world
// applied), as a Scene::instanceGroups entry, and every instance adds a Scene::instances entry
// with its to_world (applied after the shapes' own).
#pragma once

#include "scenes/mitsuba/build_context.h"

namespace pg::mitsuba {

// Builds one <shape>. Throws SceneError (file:line, plugin, parameter) for unsupported types,
// unreadable or malformed mesh files, a singular to_world, or more than one bsdf/emitter.
void buildShape(BuildContext& context, const XmlNode& shape);

// Prepares a <shape type="shapegroup"> once (memoised in BuildContext::shapeGroupsByNode):
// its shapes' meshes, materials and media, not yet placed. Throws SceneError (file:line) for a
// shape with an emitter or a sensor, a nested shapegroup or instance (Mitsuba refuses nested
// instancing; a group that would contain itself is named as a cycle), or a non-shape child.
const ShapeGroup& buildShapeGroup(BuildContext& context, const XmlNode& shapegroup);

// The Scene::instanceGroups index of a <shape type="shapegroup">, placing its shapes in the scene
// (in the group's space, Mesh::group set) the first time (memoised in
// BuildContext::instanceGroupsByNode). Shapes left without triangles are skipped with a warning.
int32_t placeShapeGroup(BuildContext& context, const XmlNode& shapegroup);

// Per-vertex normals as the angle-weighted average of the adjacent face normals (what Mitsuba
// computes for meshes that come without normals). Vertices of degenerate-only faces get +z.
std::vector<glm::vec3> computeVertexNormals(const Mesh& mesh);

}  // namespace pg::mitsuba
