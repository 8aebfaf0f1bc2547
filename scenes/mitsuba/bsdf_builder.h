// <bsdf> elements -> Scene::materials: diffuse, difftrans, twosided, conductor, roughconductor,
// dielectric, thindielectric, roughdielectric, plastic, roughplastic (Beckmann or GGX), normalmap
// and bumpmap (Material::normalMap / bumpMap on their inner bsdf); mask warns once and falls back
// to its inner bsdf. Unsupported types fail with file, line and type.
#pragma once

#include "scenes/mitsuba/build_context.h"

namespace pg::mitsuba {

// Builds `bsdf` once (memoised per element, so a bsdf shared by id is one Material) and returns
// its index in Scene::materials.
int32_t buildMaterial(BuildContext& context, const XmlNode& bsdf);

// Mitsuba's material for a shape without a bsdf (Shape::configure in 0.6, the Shape
// constructor in 3): diffuse of reflectance 0.5, or 0 for an emitter's shape (created once each).
int32_t defaultMaterial(BuildContext& context, bool emitter);

}  // namespace pg::mitsuba
