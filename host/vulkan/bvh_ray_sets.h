// Ray sets for testing and measuring BVH traversal (the consistency test against Embree and the
// traversal benchmark): camera rays, rays leaving random surface points in random directions
// and shadow segments between random surface points, spawned with the renderer's robust
// offsets (host/ray_offset.h). Deterministic for a given seed. Pure CPU.
#pragma once

#include <cstdint>
#include <vector>

#include "host/recorded_ray.h"
#include "host/vulkan/bvh_builder.h"
#include "scenes/scene.h"

namespace pg {

// One camera ray per pixel of a width x height film, through the pixel centre, in row order
// (the coherent primary rays of a frame). Closest-hit queries, tMin = the near clip distance.
std::vector<RecordedRay> primaryRays(const Scene& scene, int width, int height);

// `count` camera rays through uniformly random film positions of the scene's film.
std::vector<RecordedRay> randomCameraRays(const Scene& scene, size_t count, uint64_t seed);

// `count` closest-hit rays from uniformly random points of uniformly chosen triangles (degenerate
// triangles skipped) in uniformly random directions, origins offset off the surface
// (offsetRayOrigin), tMin = 0, tMax = +inf. Empty when `triangles` has no triangle of positive
// area.
std::vector<RecordedRay> randomSurfaceRays(const std::vector<BvhTriangle>& triangles, size_t count,
                                           uint64_t seed);

// `count` occlusion queries between pairs of random surface points (spawnShadowSegment: both
// ends offset, unnormalised direction, tMin = 0, tMax = kShadowRayTMax).
std::vector<RecordedRay> randomShadowSegments(const std::vector<BvhTriangle>& triangles,
                                              size_t count, uint64_t seed);

}  // namespace pg
