// The path tracer's per-vertex rules that its estimators share (path_tracer.cpp's paths and
// direct_lighting.cpp's direct estimator): which directions a surface vertex may use and how a
// path leaves it. Internal to host/cpu/.
#pragma once

#include <cmath>
#include <limits>

#include <glm/glm.hpp>

#include "host/cpu/path_tracer.h"
#include "host/sampling.h"
#include "shaders/shared/shading_frame.h"

namespace pg::path_detail {

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Null interfaces one ray may pass in a row before the path is given up (Mitsuba's limit).
inline constexpr int kMaxNullCrossings = 100;

inline bool isBlack(const Rgb& value) { return !(maxComponent(value) > 0.0f); }
inline bool isFinite(const Rgb& value) {
    return std::isfinite(value.x) && std::isfinite(value.y) && std::isfinite(value.z);
}

// A direction pair (wo, wi) is usable only when it is a reflection (or a transmission) both with
// respect to the geometric normal and in the shading frame (no light through a surface whose
// shading normal bends it; a sampled delta direction is mirrored onto its side instead:
// continuationDirection).
inline bool sidesAgree(const glm::vec3& woWorld, const glm::vec3& wiWorld, const glm::vec3& ng,
                       float woLocalZ, float wiLocalZ) {
    const bool geometricReflection = glm::dot(woWorld, ng) * glm::dot(wiWorld, ng) > 0.0f;
    const bool shadingReflection = woLocalZ * wiLocalZ > 0.0f;
    return geometricReflection == shadingReflection;
}

// The direction a path leaves a vertex in after sampling `sampled` (wiLocal in the shading
// frame), or false when it ends there. A smooth lobe's direction on the other side of the
// triangle than the shading frame says ends the path, as its NEE counterpart is rejected. A
// delta lobe's (a mirror or refraction about the interpolated shading normal, which near the
// silhouette of a tessellated smooth surface can point below the flat triangle; no light sample
// reaches it) is mirrored across the triangle's plane: the path goes on, with the BSDF's
// weight, on the side its reflection or transmission belongs to, so that a lossless specular
// surface loses no energy and still passes none through. Only where wo itself is on the same
// side of both normals: otherwise the BSDF took the wrong side for wo's (a dielectric the wrong
// relative index) and the path ends as before. Same on the device (path_trace.comp).
inline bool continuationDirection(const glm::vec3& wo, const glm::vec3& sampled,
                                  const glm::vec3& ng, float woLocalZ, float wiLocalZ, bool delta,
                                  glm::vec3* wi) {
    *wi = sampled;
    if (sidesAgree(wo, sampled, ng, woLocalZ, wiLocalZ)) return true;
    if (!delta || (glm::dot(wo, ng) > 0.0f) != (woLocalZ > 0.0f)) return false;
    *wi = pg_shared::pgMirrorAcrossPlane(sampled, ng);
    return sidesAgree(wo, *wi, ng, woLocalZ, wiLocalZ);  // false only in the plane itself
}

// The medium a ray leaving a surface of `mesh` along `direction` travels in: the side of the
// geometric normal it points to if the surface bounds media (interior opposite the normal,
// Mitsuba's convention), else the medium it was in.
inline int32_t mediumAfterSurface(const Mesh& mesh, const glm::vec3& ng,
                                  const glm::vec3& direction, int32_t current) {
    if (mesh.interiorMedium == kNone && mesh.exteriorMedium == kNone) return current;
    return glm::dot(direction, ng) < 0.0f ? mesh.interiorMedium : mesh.exteriorMedium;
}

inline void record(RayRecorder* recorder, const glm::vec3& origin, const glm::vec3& direction,
                   float tMin, float tMax, bool occlusion) {
    if (recorder != nullptr) recorder->add(origin, direction, tMin, tMax, occlusion);
}

}  // namespace pg::path_detail
