// Validation and clean-up shared by the mesh readers (and usable by builders of built-in
// shapes): finite data, indices in range, unit shading normals, no zero-area triangles, mesh
// attributes of the right size that follow their triangles.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "scenes/io/mesh_io.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

const char* nonFiniteName(float value) {
    if (std::isnan(value)) return "a NaN";
    return value > 0 ? "a +Inf" : "a -Inf";
}

template <int N>
void requireFinite(const std::string& where, const std::vector<glm::vec<N, float>>& values,
                   const char* what) {
    for (size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < N; ++c)
            if (!std::isfinite(values[i][c]))
                throw SceneError(where + ": vertex " + std::to_string(i) + " has " +
                                 nonFiniteName(values[i][c]) + " " + what);
}

// Dimension, size, finiteness and unique names of the mesh attributes (validateMeshData).
void validateAttributes(const std::string& where, const Mesh& mesh) {
    for (size_t a = 0; a < mesh.attributes.size(); ++a) {
        const MeshAttribute& attribute = mesh.attributes[a];
        const std::string named = "attribute '" + attribute.name + "'";
        for (size_t b = 0; b < a; ++b)
            if (mesh.attributes[b].name == attribute.name)
                throw SceneError(where + ": mesh " + named + " already exists (two attributes " +
                                 "of that name)");
        if (attribute.dimension < 1 || attribute.dimension > 4)
            throw SceneError(where + ": mesh " + named + " has " +
                             std::to_string(attribute.dimension) + " floats per " +
                             (attribute.perFace ? "triangle" : "vertex") + " (1 to 4 allowed)");
        const char* element = attribute.perFace ? "triangle" : "vertex";
        const size_t count = attribute.perFace ? mesh.triangles.size() : mesh.positions.size();
        const size_t dimension = size_t(attribute.dimension);
        if (attribute.values.size() != dimension * count)
            throw SceneError(where + ": mesh " + named + " has " +
                             std::to_string(attribute.values.size()) + " values for " +
                             std::to_string(count) + " " +
                             (attribute.perFace ? "triangles" : "vertices") + " of " +
                             std::to_string(dimension) + " floats");
        for (size_t i = 0; i < attribute.values.size(); ++i)
            if (!std::isfinite(attribute.values[i]))
                throw SceneError(where + ": " + element + " " + std::to_string(i / dimension) +
                                 " has " + nonFiniteName(attribute.values[i]) + " value in " +
                                 named);
    }
}

glm::dvec3 faceCross(const Mesh& mesh, const glm::uvec3& triangle) {
    const glm::dvec3 a(mesh.positions[triangle.x]);
    const glm::dvec3 b(mesh.positions[triangle.y]);
    const glm::dvec3 c(mesh.positions[triangle.z]);
    return glm::cross(b - a, c - a);
}

}  // namespace

void validateMeshData(const std::string& where, const Mesh& mesh) {
    requireFinite(where, mesh.positions, "coordinate");
    if (!mesh.normals.empty()) {
        if (mesh.normals.size() != mesh.positions.size())
            throw SceneError(where + ": " + std::to_string(mesh.normals.size()) + " normals for " +
                             std::to_string(mesh.positions.size()) + " vertices");
        requireFinite(where, mesh.normals, "normal component");
    }
    if (!mesh.uvs.empty()) {
        if (mesh.uvs.size() != mesh.positions.size())
            throw SceneError(where + ": " + std::to_string(mesh.uvs.size()) +
                             " texture coordinates for " + std::to_string(mesh.positions.size()) +
                             " vertices");
        requireFinite(where, mesh.uvs, "texture coordinate");
    }
    const size_t vertexCount = mesh.positions.size();
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
            if (size_t(mesh.triangles[t][k]) >= vertexCount)
                throw SceneError(where + ": triangle " + std::to_string(t) + " index " +
                                 std::to_string(mesh.triangles[t][k]) + " out of range (" +
                                 std::to_string(vertexCount) + " vertices)");
    validateAttributes(where, mesh);
}

size_t dropDegenerateTriangles(Mesh& mesh) {
    const size_t vertexCount = mesh.positions.size();
    for (const MeshAttribute& attribute : mesh.attributes)
        if (attribute.perFace &&
            (attribute.dimension < 1 ||
             attribute.values.size() != size_t(attribute.dimension) * mesh.triangles.size()))
            throw SceneError(mesh.name + ": face attribute '" + attribute.name + "' has " +
                             std::to_string(attribute.values.size()) + " values for " +
                             std::to_string(mesh.triangles.size()) + " triangles of " +
                             std::to_string(attribute.dimension) + " floats");
    size_t kept = 0;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 triangle = mesh.triangles[t];
        for (int k = 0; k < 3; ++k)
            if (size_t(triangle[k]) >= vertexCount)
                throw SceneError(mesh.name + ": triangle " + std::to_string(t) + " index " +
                                 std::to_string(triangle[k]) + " out of range (" +
                                 std::to_string(vertexCount) + " vertices)");
        const double twiceArea = glm::length(faceCross(mesh, triangle));
        if (!(std::isfinite(twiceArea) && twiceArea > 0.0)) continue;
        // Keep the triangle and its face attribute entries (kept <= t: in place is safe).
        for (MeshAttribute& attribute : mesh.attributes) {
            if (!attribute.perFace) continue;
            const size_t dimension = size_t(attribute.dimension);
            std::copy_n(attribute.values.begin() + ptrdiff_t(t * dimension), dimension,
                        attribute.values.begin() + ptrdiff_t(kept * dimension));
        }
        mesh.triangles[kept++] = triangle;
    }
    const size_t dropped = mesh.triangles.size() - kept;
    mesh.triangles.resize(kept);
    for (MeshAttribute& attribute : mesh.attributes)
        if (attribute.perFace) attribute.values.resize(kept * size_t(attribute.dimension));
    return dropped;
}

size_t normalizeShadingNormals(Mesh& mesh) {
    if (mesh.normals.empty()) return 0;
    std::vector<bool> needsRepair(mesh.normals.size(), false);
    size_t repairs = 0;
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        const glm::dvec3 n(mesh.normals[i]);
        const double length = glm::length(n);
        if (length > 0.0 && std::isfinite(length)) {
            mesh.normals[i] = glm::vec3(n / length);
        } else {
            needsRepair[i] = true;
            ++repairs;
        }
    }
    if (repairs == 0) return 0;
    // Area-weighted face normals (the unnormalised cross product) summed per broken vertex.
    std::vector<glm::dvec3> sums(mesh.normals.size(), glm::dvec3(0.0));
    for (const glm::uvec3& triangle : mesh.triangles) {
        const glm::dvec3 cross = faceCross(mesh, triangle);
        if (!std::isfinite(cross.x + cross.y + cross.z)) continue;
        for (int k = 0; k < 3; ++k)
            if (needsRepair[triangle[k]]) sums[triangle[k]] += cross;
    }
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        if (!needsRepair[i]) continue;
        const double length = glm::length(sums[i]);
        mesh.normals[i] = length > 0.0 && std::isfinite(length) ? glm::vec3(sums[i] / length)
                                                                : glm::vec3(0, 0, 1);
    }
    return repairs;
}

MeshReadResult finishReadMesh(const std::string& path, Mesh mesh, size_t extraDropped,
                              std::vector<std::string> warnings) {
    if (mesh.name.empty()) mesh.name = std::filesystem::path(path).filename().string();
    mesh.source.file = path;
    validateMeshData(path, mesh);
    MeshReadResult result;
    result.repairedNormals = normalizeShadingNormals(mesh);
    result.droppedDegenerateTriangles = dropDegenerateTriangles(mesh) + extraDropped;
    result.mesh = std::move(mesh);
    result.warnings = std::move(warnings);
    return result;
}

}  // namespace pg
