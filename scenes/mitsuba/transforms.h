// <transform> elements: translate, rotate, scale, matrix and lookat, composed in file order the
// way Mitsuba does it (each new operation left-multiplies: M = op * M, so the first operation in
// the file is applied to the object first).
#pragma once

#include <glm/glm.hpp>

#include "scenes/mitsuba/xml_nodes.h"

namespace pg::mitsuba {

// Mitsuba's look-at camera/object frame. dir = normalize(target - origin),
// left = normalize(cross(up, dir)), newUp = cross(dir, left); the matrix has the columns
// (left, newUp, dir, origin). Returns false (and leaves *out alone) when the frame is degenerate
// (origin == target, or up parallel to the viewing direction).
bool lookAtMatrix(glm::vec3 origin, glm::vec3 target, glm::vec3 up, glm::mat4* out);

// Rotation by `angleDegrees` about `axis` (right-handed, axis normalised here).
glm::mat4 rotationMatrix(glm::vec3 axis, float angleDegrees);

// Parses a <transform> element. Throws SceneError (file:line, operation, attribute) for unknown
// operations, malformed or non-finite numbers, a zero rotation axis, a degenerate lookat, or a
// matrix that is not 16 (or 9) numbers.
glm::mat4 parseTransform(const XmlNode& transform);

}  // namespace pg::mitsuba
