// <sensor> (perspective, with its <film> + <rfilter> and <sampler>) and <integrator> ->
// Scene::camera, Scene::film, Scene::settings.
#pragma once

#include "scenes/mitsuba/build_context.h"

namespace pg::mitsuba {

// Builds the camera, film, filter and sample count from a <sensor>. Throws SceneError for
// unsupported sensor types and invalid values (fov outside (0, 180), non-positive sizes, ...).
void buildSensor(BuildContext& context, const XmlNode& sensor);

// Reads max_depth / rr_depth. Our one integrator is the unidirectional path tracer: other types
// are mapped to it with a warning ('direct' as max_depth 2).
void buildIntegrator(BuildContext& context, const XmlNode& integrator);

// Mitsuba's focal_length ("50mm") -> field of view in degrees along the 35 mm film's diagonal.
// Returns false for text that is not a positive length in mm.
bool focalLengthToDiagonalFov(const std::string& text, float* fovDegrees);

class PluginProperties;
// Mitsuba's field of view of a perspective sensor (and of a projector): `fov` in (0, 180) with
// `fov_axis` (default x), or `focal_length` (default 50mm) along the 35 mm film's diagonal,
// into camera.fovDegrees and camera.fovAxis.
void readFieldOfView(PluginProperties& plugin, Camera& camera);

}  // namespace pg::mitsuba
