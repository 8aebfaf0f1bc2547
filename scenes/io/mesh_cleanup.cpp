// Validation and clean-up shared by the mesh readers (and usable by builders of built-in
// shapes): finite data, indices in range, unit shading normals, no zero-area triangles.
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
}

size_t dropDegenerateTriangles(Mesh& mesh) {
    const size_t vertexCount = mesh.positions.size();
    size_t kept = 0;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 triangle = mesh.triangles[t];
        for (int k = 0; k < 3; ++k)
            if (size_t(triangle[k]) >= vertexCount)
                throw SceneError(mesh.name + ": triangle " + std::to_string(t) + " index " +
                                 std::to_string(triangle[k]) + " out of range (" +
                                 std::to_string(vertexCount) + " vertices)");
        const double twiceArea = glm::length(faceCross(mesh, triangle));
        if (std::isfinite(twiceArea) && twiceArea > 0.0) mesh.triangles[kept++] = triangle;
    }
    const size_t dropped = mesh.triangles.size() - kept;
    mesh.triangles.resize(kept);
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

MeshReadResult finishReadMesh(const std::string& path, Mesh mesh, size_t extraDropped) {
    if (mesh.name.empty()) mesh.name = std::filesystem::path(path).filename().string();
    mesh.source.file = path;
    validateMeshData(path, mesh);
    MeshReadResult result;
    result.repairedNormals = normalizeShadingNormals(mesh);
    result.droppedDegenerateTriangles = dropDegenerateTriangles(mesh) + extraDropped;
    result.mesh = std::move(mesh);
    return result;
}

}  // namespace pg
