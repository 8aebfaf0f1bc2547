#include "scenes/builtin_shapes.h"

#include <cmath>

namespace pg {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Mitsuba's uv of point p on the cube face with outward normal n (its cube.cpp texcoord
// tables, 0.6 and 3 alike): every face covers [0, 1]^2, with dp/du x dp/dv = -n.
glm::vec2 mitsubaCubeUv(const glm::vec3& n, const glm::vec3& p) {
    auto unit = [](float c) { return 0.5f * (c + 1.0f); };  // [-1, 1] -> [0, 1]
    if (n.y < -0.5f) return {unit(p.z), unit(p.x)};
    if (n.y > 0.5f) return {unit(-p.x), unit(-p.z)};
    if (n.x > 0.5f) return {unit(p.y), unit(-p.z)};
    if (n.x < -0.5f) return {unit(p.y), unit(p.z)};
    if (n.z > 0.5f) return {unit(p.y), unit(p.x)};
    return {unit(-p.y), unit(p.x)};  // -z
}

}  // namespace

Mesh makeRectangleMesh() {
    Mesh mesh;
    mesh.name = "rectangle";
    mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    mesh.normals.assign(4, glm::vec3(0, 0, 1));
    mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    return mesh;
}

Mesh makeCubeMesh() {
    Mesh mesh;
    mesh.name = "cube";
    // Each face: outward normal n and two in-plane axes (u, v) with cross(u, v) = n, so the
    // counter-clockwise winding (seen from outside) gives the outward geometric normal.
    struct Face {
        glm::vec3 n, u, v;
    };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
    };
    for (const Face& face : faces) {
        uint32_t base = uint32_t(mesh.positions.size());
        const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const glm::vec2& c : corners) {
            const glm::vec3 p = face.n + c.x * face.u + c.y * face.v;
            mesh.positions.push_back(p);
            mesh.normals.push_back(face.n);
            mesh.uvs.push_back(mitsubaCubeUv(face.n, p));
        }
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
    }
    return mesh;
}

Mesh makeSphereMesh(int rings, int segments) {
    if (rings < 2) rings = 2;
    if (segments < 3) segments = 3;
    Mesh mesh;
    mesh.name = "sphere";
    auto addVertex = [&](double theta, double phi, double u) {
        glm::vec3 p(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                    float(std::cos(theta)));
        mesh.positions.push_back(p);
        mesh.normals.push_back(p);
        mesh.uvs.push_back(glm::vec2(float(u), float(theta / kPi)));
    };
    // Pole vertices, one per segment so each fan triangle has its own uv.
    for (int s = 0; s < segments; ++s) addVertex(0.0, 0.0, (s + 0.5) / segments);
    // Ring vertices (rings - 1 rings), segments + 1 per ring (uv seam duplicated).
    const uint32_t firstRing = uint32_t(mesh.positions.size());
    for (int r = 1; r < rings; ++r) {
        double theta = kPi * r / rings;
        for (int s = 0; s <= segments; ++s) {
            double phi = 2.0 * kPi * (s % segments) / segments;
            addVertex(theta, phi, double(s) / segments);
        }
    }
    const uint32_t southPole = uint32_t(mesh.positions.size());
    for (int s = 0; s < segments; ++s) addVertex(kPi, 0.0, (s + 0.5) / segments);

    const uint32_t stride = uint32_t(segments + 1);
    auto ringVertex = [&](int r, int s) { return firstRing + uint32_t(r - 1) * stride + uint32_t(s); };
    // Winding: counter-clockwise seen from outside (outward geometric normal).
    for (int s = 0; s < segments; ++s)
        mesh.triangles.push_back({uint32_t(s), ringVertex(1, s), ringVertex(1, s + 1)});
    for (int r = 1; r < rings - 1; ++r) {
        for (int s = 0; s < segments; ++s) {
            uint32_t a = ringVertex(r, s), b = ringVertex(r + 1, s);
            uint32_t c = ringVertex(r + 1, s + 1), d = ringVertex(r, s + 1);
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
        }
    }
    for (int s = 0; s < segments; ++s)
        mesh.triangles.push_back(
            {ringVertex(rings - 1, s), southPole + uint32_t(s), ringVertex(rings - 1, s + 1)});
    return mesh;
}

Mesh makeDiskMesh(int segments) {
    if (segments < 3) segments = 3;
    Mesh mesh;
    mesh.name = "disk";
    // One centre vertex per triangle keeps uv = (0, phi) meaningful along the fan.
    for (int s = 0; s < segments; ++s) {
        double phi0 = 2.0 * kPi * s / segments, phi1 = 2.0 * kPi * (s + 1) / segments;
        uint32_t base = uint32_t(mesh.positions.size());
        mesh.positions.push_back(glm::vec3(0.0f));
        mesh.positions.push_back(glm::vec3(float(std::cos(phi0)), float(std::sin(phi0)), 0.0f));
        mesh.positions.push_back(glm::vec3(float(std::cos(phi1)), float(std::sin(phi1)), 0.0f));
        mesh.uvs.push_back(glm::vec2(0.0f, float((s + 0.5) / segments)));
        mesh.uvs.push_back(glm::vec2(1.0f, float(double(s) / segments)));
        mesh.uvs.push_back(glm::vec2(1.0f, float(double(s + 1) / segments)));
        for (int i = 0; i < 3; ++i) mesh.normals.push_back(glm::vec3(0, 0, 1));
        mesh.triangles.push_back({base, base + 1, base + 2});
    }
    return mesh;
}

Mesh makeCylinderMesh(int segments) {
    if (segments < 3) segments = 3;
    Mesh mesh;
    mesh.name = "cylinder";
    for (int s = 0; s <= segments; ++s) {
        const double phi = 2.0 * kPi * s / segments;
        const glm::vec3 radial(float(std::cos(phi)), float(std::sin(phi)), 0.0f);
        for (float z : {0.0f, 1.0f}) {
            mesh.positions.push_back(glm::vec3(radial.x, radial.y, z));
            mesh.normals.push_back(radial);
            mesh.uvs.push_back(glm::vec2(float(double(s) / segments), z));
        }
    }
    for (int s = 0; s < segments; ++s) {
        const uint32_t a = uint32_t(2 * s), d = a + 1, b = a + 2, c = a + 3;  // a, b at z = 0
        // (b - a) x (c - a) points away from the axis.
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
    }
    return mesh;
}

}  // namespace pg
