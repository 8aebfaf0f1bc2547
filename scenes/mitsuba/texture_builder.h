// Colour parameters and textures: <rgb>, <srgb>, <spectrum>, <float> (grey), and <texture>
// elements (bitmap, checkerboard), nested or by <ref name=... id=...>.
#pragma once

#include <string>

#include "scenes/mitsuba/build_context.h"
#include "scenes/mitsuba/plugin_properties.h"

namespace pg::mitsuba {

// Linear RGB of a colour element (<rgb>, <srgb>, <spectrum>, <float>). `bounded`: the colour is
// a reflectance, so spectra converting outside [0, 1] are clamped with a warning (as Mitsuba
// does). Throws SceneError naming `what` for malformed values.
Rgb parseColorElement(const XmlNode& element, const std::string& what, bool bounded,
                      BuildContext& context);

// A texturable colour parameter of `plugin` as a texture id: a constant texture for colour
// elements, a bitmap/checkerboard for <texture>. `fallback` is used when absent.
TextureId buildColorParameter(BuildContext& context, PluginProperties& plugin,
                              const std::string& name, Rgb fallback, bool bounded = true);

// A colour parameter that cannot be textured (emitter radiance, conductor eta/k). A <texture>
// here is an error naming the parameter.
Rgb getColorParameter(BuildContext& context, PluginProperties& plugin, const std::string& name,
                      Rgb fallback, bool bounded);

// Builds (once per element) a <texture> element and returns its index in Scene::textures.
TextureId buildTexture(BuildContext& context, const XmlNode& textureElement);

}  // namespace pg::mitsuba
