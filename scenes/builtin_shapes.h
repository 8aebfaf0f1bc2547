// Mitsuba's built-in shapes as triangle meshes in their object space (the loader applies
// to_world). All have outward (+z for the flat ones) normals, per-vertex shading normals and uvs.
#pragma once

#include "scenes/scene.h"

namespace pg {

// Mitsuba `rectangle`: the square [-1, 1]^2 in the z = 0 plane, normal +z,
// uv = ((x + 1) / 2, (y + 1) / 2). Two triangles.
Mesh makeRectangleMesh();

// Mitsuba `cube`: [-1, 1]^3 with flat faces (4 vertices per face so normals do not blend),
// outward normals, each face's uvs spanning [0, 1]^2 laid out as Mitsuba's cube.cpp tables lay
// them (e.g. +z: u = (y + 1) / 2, v = (x + 1) / 2). 24 vertices, 12 triangles.
Mesh makeCubeMesh();

// Mitsuba `sphere` (analytic there, tessellated here): a UV sphere of radius 1 around the
// origin with `rings` latitude bands and `segments` longitude segments; the vertices lie on the
// sphere and carry the exact normal (smooth shading), uv = (phi / 2 pi, theta / pi) with theta
// measured from +z. The poles are closed by triangle fans, so no triangle is degenerate. The
// inscribed polyhedron's area is slightly below 4 pi (0.022 % at the default 96 x 192, falling
// as 1/rings^2), which is how much an area light on it under-emits relative to Mitsuba's
// analytic sphere; its silhouette deviates from the sphere by at most 1 - cos(pi/192) = 1.3e-4
// radii.
Mesh makeSphereMesh(int rings = 96, int segments = 192);

// Mitsuba `cylinder` (analytic there, tessellated here): the open tube of radius 1 around the
// z axis from z = 0 to z = 1, no caps, outward normals (the exact ones, smooth shading),
// uv = (phi / 2 pi, z) as in Mitsuba; `segments` flat quads around (the seam's vertices are
// doubled for the uvs). The inscribed prism's area is 2 pi sin(pi / s) / (pi / s) of the tube's
// (2.5e-5 below at the default 256).
Mesh makeCylinderMesh(int segments = 256);

// Mitsuba `disk`: the unit disk in the z = 0 plane, normal +z, as a fan of `segments` triangles
// around the centre; uv = (r, phi / 2 pi) as in Mitsuba.
Mesh makeDiskMesh(int segments = 256);

}  // namespace pg
