// Mesh file readers: Wavefront OBJ, Stanford PLY (ascii, binary little and big endian) and
// Mitsuba's `serialized` (zlib-compressed) format. They return meshes in the file's own object
// space (the loader applies to_world). Every failure throws SceneError naming the file and what
// is wrong (truncated data, index out of range, NaN/Inf coordinate, unknown property, ...).
// Zero-area triangles are dropped and counted in MeshReadResult::droppedDegenerateTriangles.
//
// Common behaviour of all three readers (finishReadMesh below):
// - polygons are triangulated as fans (v0, vi, vi+1), as Mitsuba does;
// - vertex normals are normalised; a zero-length normal in the file is replaced by the
//   area-weighted average of the adjacent face normals (counted in repairedNormals);
// - NaN/Inf in positions, normals or uvs is an error naming the vertex;
// - `Mesh::name` is set (the OBJ/PLY file name, the serialized shape name when stored) and
//   `Mesh::source.file` is the path; material/emitter stay kNone;
// - uvs are returned exactly as stored in the file (no v flip);
// - mesh attributes (Mesh::attributes, PLY only) are validated like the geometry (sizes,
//   finite values, unique names); a face attribute keeps one entry per triangle through the
//   fanning and the dropping of degenerate triangles;
// - the result may hold no triangles when all of them were degenerate (the caller decides
//   whether that is an error; droppedDegenerateTriangles says how many there were).
#pragma once

#include <string>
#include <vector>

#include "scenes/scene.h"

namespace pg {

struct MeshReadResult {
    Mesh mesh;
    size_t droppedDegenerateTriangles = 0;
    size_t repairedNormals = 0;  // zero-length normals replaced by face-normal averages
    // What the reader ignored and the caller should report (PLY properties that form no mesh
    // attribute), each starting with the file: "<path>:<header line>: ...".
    std::vector<std::string> warnings;
};

// Wavefront OBJ: `v` (x y z, optional w or r g b ignored), `vt` (u [v] [w]), `vn`, `f` with
// v, v/vt, v//vn, v/vt/vn and negative (relative) indices; polygons are fanned. `o`, `g`, `s`,
// `usemtl`, `mtllib`, `l`, `p` and unknown statements are ignored (one mesh per file, as
// Mitsuba's obj shape). Vertices are split where a position is used with different uv/normal.
// If only some face corners carry uvs (or normals), uvs (normals) are dropped for the whole
// mesh. Errors name "<path>:<line>".
MeshReadResult readObj(const std::string& path);
// Stanford PLY, format ascii 1.0, binary_little_endian 1.0 or binary_big_endian 1.0. Vertex
// properties x y z (required), nx ny nz, and u v / s t / texture_u texture_v / texture_s
// texture_t; face list `vertex_indices` or `vertex_index` of any integer count/index type.
// The other scalar properties of the vertex and face elements become Mitsuba 3's mesh
// attributes (Mesh::attributes, named "vertex_..." or "face_..."):
// - r g b [a] or red green blue [alpha]: "<element>_color", 3 (4 with alpha) floats;
// - consecutive <prefix>_<c> with one-character postfixes c running through one of x y z w,
//   r g b a, 0 1 2 3 or 1 2 3 4 from its start: "<element>_<prefix>" ("..._<prefix>_color" for
//   r g b a), kept only with exactly 1 or 3 fields;
// - properties that fit neither (no '_', a longer postfix, a prefix already used, a broken
//   sequence, 2 or 4 fields) are ignored with a warning in MeshReadResult::warnings.
// Integer-typed attribute values are normalised (value / the type's maximum, >= -1) and
// sRGB-decoded as Mitsuba does; floats are taken as stored. A face's values are repeated for
// every triangle of its fan (faces of fewer than 3 vertices give none). A NaN/Inf value is an
// error naming the vertex or the file's face, two attributes of one name are an error.
// Other elements and list properties are skipped by their size.
MeshReadResult readPly(const std::string& path);
// `shapeIndex`: which mesh of a multi-mesh serialized file (0-based).
// Versions 3 and 4 (4 stores the shape name), single or double precision, vertex normals,
// uvs and colours (colours are read and discarded), the "face normals" flag (vertex normals
// are then dropped so that the renderer uses face normals). An index outside
// [0, shape count) is an error naming the count.
MeshReadResult readSerialized(const std::string& path, int shapeIndex);
// Number of shapes stored in a serialized file (from its end-of-file dictionary).
int countSerializedShapes(const std::string& path);

// Removes triangles with zero area (or non-finite area) in place; returns how many it dropped.
// Area is computed in double precision; a triangle is dropped when its cross product is
// exactly zero (repeated or collinear vertices) or not finite. Face attributes are compacted
// with the triangles they belong to. Throws SceneError (naming mesh.name) if a triangle
// references a vertex that does not exist or a face attribute's size does not match.
size_t dropDegenerateTriangles(Mesh& mesh);

// Throws SceneError "<where>: vertex N has a NaN coordinate" (or Inf, or a non-finite normal
// or uv), "<where>: triangle N index I out of range (V vertices)", or a size mismatch between
// positions and normals/uvs. Mesh attributes: "<where>: vertex N (triangle N for a face
// attribute) has a NaN value in attribute 'NAME'", a dimension outside 1..4, a value count
// other than dimension * (vertex or triangle count), and two attributes of one name.
void validateMeshData(const std::string& where, const Mesh& mesh);

// Normalises mesh.normals in place (no-op when empty). Zero-length normals are replaced by the
// area-weighted average of the adjacent faces' normals, or (0, 0, 1) for a vertex no triangle
// uses. Returns how many normals were replaced. Requires validated data.
size_t normalizeShadingNormals(Mesh& mesh);

// The common tail of every reader: validateMeshData(path, mesh), normalizeShadingNormals,
// dropDegenerateTriangles; sets name (if empty) and source.file. `extraDropped` adds
// degenerate polygons the reader already removed (e.g. faces with fewer than 3 vertices);
// `warnings` are passed through to MeshReadResult::warnings.
MeshReadResult finishReadMesh(const std::string& path, Mesh mesh, size_t extraDropped = 0,
                              std::vector<std::string> warnings = {});

}  // namespace pg
