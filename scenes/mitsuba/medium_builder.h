// Participating media: <medium type="homogeneous"> with its <phase> (isotropic, hg), in both
// dialects, nested in a shape (name="interior" / "exterior") or a sensor, or declared at scene
// level and referenced by <ref>.
#pragma once

#include "scenes/mitsuba/build_context.h"
#include "scenes/mitsuba/xml_nodes.h"

namespace pg::mitsuba {

// Builds (once per element) a <medium> element and returns its index in Scene::media. Throws
// SceneError for unsupported media (heterogeneous, grid volumes) and phase functions, and for
// bad coefficients, naming file, line and parameter.
//
// Mitsuba 0.6 (`sigmaA`/`sigmaS`, or `sigmaT`/`albedo`, or a `material` preset; `scale`; `g`):
// the coefficients start from the default preset Skin1 and what the element gives replaces
// them; presets are Mitsuba's table values times 100; sigma_s is reduced by (1 - g) for the
// medium's own `g` (Mitsuba's Medium::Medium), which is not the phase function's.
// Mitsuba 3 (`albedo`, default 0.75; `sigma_t`, default 1; `scale` multiplies sigma_t).
int32_t buildMedium(BuildContext& context, const XmlNode& medium);

}  // namespace pg::mitsuba
