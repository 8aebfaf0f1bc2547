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

// Mitsuba's material for a shape without a bsdf: diffuse, reflectance 0.5 (created once).
int32_t defaultMaterial(BuildContext& context);

}  // namespace pg::mitsuba
