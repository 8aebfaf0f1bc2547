#include "host/surface_interaction.h"

namespace pg {

SurfaceInteraction surfaceAtBarycentrics(const Scene& scene, uint32_t meshIndex,
                                         uint32_t triangleIndex, float b1, float b2) {
    const Mesh& mesh = scene.meshes[meshIndex];
    const glm::uvec3 triangle = mesh.triangles[triangleIndex];
    const float b0 = 1.0f - b1 - b2;
    const glm::vec3& p0 = mesh.positions[triangle.x];
    const glm::vec3& p1 = mesh.positions[triangle.y];
    const glm::vec3& p2 = mesh.positions[triangle.z];

    SurfaceInteraction si;
    si.meshIndex = meshIndex;
    si.triangleIndex = triangleIndex;
    si.position = interpolateTrianglePoint(p0, p1, p2, b0, b1, b2);

    const glm::vec3 faceNormal = glm::cross(p1 - p0, p2 - p0);
    const float faceNormalLength = glm::length(faceNormal);
    si.geometricNormal = faceNormalLength > 0.0f ? faceNormal / faceNormalLength : glm::vec3(0, 0, 1);

    si.shadingNormal = si.geometricNormal;
    if (!mesh.normals.empty()) {
        const glm::vec3 interpolated = b0 * mesh.normals[triangle.x] +
                                       b1 * mesh.normals[triangle.y] +
                                       b2 * mesh.normals[triangle.z];
        const float length = glm::length(interpolated);
        if (length > 0.0f && std::isfinite(length)) si.shadingNormal = interpolated / length;
    }

    if (!mesh.uvs.empty()) {
        si.uv = b0 * mesh.uvs[triangle.x] + b1 * mesh.uvs[triangle.y] + b2 * mesh.uvs[triangle.z];
    } else {
        si.uv = glm::vec2(b1, b2);
    }
    return si;
}

}  // namespace pg
