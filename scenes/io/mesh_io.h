// Mesh file readers: Wavefront OBJ, Stanford PLY (ascii, binary little and big endian) and
// Mitsuba's `serialized` (zlib-compressed) format. They return meshes in the file's own object
// space (the loader applies to_world). Every failure throws SceneError naming the file and what
// is wrong (truncated data, index out of range, NaN/Inf coordinate, unknown property, ...).
// Zero-area triangles are dropped and counted in MeshReadResult::droppedDegenerateTriangles.
#pragma once

#include <string>

#include "scenes/scene.h"

namespace pg {

struct MeshReadResult {
    Mesh mesh;
    size_t droppedDegenerateTriangles = 0;
};

MeshReadResult readObj(const std::string& path);
MeshReadResult readPly(const std::string& path);
// `shapeIndex`: which mesh of a multi-mesh serialized file (0-based).
MeshReadResult readSerialized(const std::string& path, int shapeIndex);

// Removes triangles with zero area (or non-finite area) in place; returns how many it dropped.
size_t dropDegenerateTriangles(Mesh& mesh);

}  // namespace pg
