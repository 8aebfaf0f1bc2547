#include "scenes/mitsuba/emitter_builder.h"

#include <cmath>

#include "scenes/mitsuba/medium_builder.h"
#include "scenes/mitsuba/plugin_properties.h"
#include "scenes/mitsuba/sensor_builder.h"
#include "scenes/mitsuba/texture_builder.h"
#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

glm::vec3 transformPoint(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

glm::vec3 transformedDirection(PluginProperties& plugin, const glm::mat4& m) {
    glm::vec3 d(m * glm::vec4(0, 0, 1, 0));
    float length = glm::length(d);
    if (!(length > 0.0f) || !std::isfinite(length)) plugin.fail("to_world maps +z to a zero direction");
    return d / length;
}

void buildPoint(BuildContext& context, PluginProperties& plugin, Emitter& emitter) {
    emitter.type = EmitterType::Point;
    emitter.radiance = getColorParameter(context, plugin, "intensity", Rgb(1.0f), false);
    glm::mat4 toWorld = plugin.getTransform("to_world");
    if (auto position = plugin.findVector("position")) {
        if (plugin.hasTransform("to_world")) plugin.fail("give either 'position' or 'to_world', not both");
        emitter.position = *position;
    } else {
        emitter.position = transformPoint(toWorld, glm::vec3(0.0f));
    }
}

void buildSpot(BuildContext& context, PluginProperties& plugin, Emitter& emitter) {
    emitter.type = EmitterType::Spot;
    emitter.radiance = getColorParameter(context, plugin, "intensity", Rgb(1.0f), false);
    glm::mat4 toWorld = plugin.getTransform("to_world");
    emitter.position = transformPoint(toWorld, glm::vec3(0.0f));
    emitter.direction = transformedDirection(plugin, toWorld);
    emitter.toWorld = toWorld;
    // Mitsuba's projected texture multiplies the intensity (light_math_shared.h pgSpotTextureUv).
    if (plugin.has("texture"))
        emitter.texture = buildColorParameter(context, plugin, "texture", Rgb(1.0f), false);
    emitter.cutoffAngleDegrees = plugin.getFloat("cutoff_angle", 20.0f);
    emitter.beamWidthDegrees = plugin.getFloat("beam_width", emitter.cutoffAngleDegrees * 0.75f);
    if (!(emitter.cutoffAngleDegrees > 0.0f && emitter.cutoffAngleDegrees <= 90.0f))
        plugin.fail(*plugin.find("cutoff_angle"), "must be in (0, 90] degrees");
    if (!(emitter.beamWidthDegrees > 0.0f) || emitter.beamWidthDegrees > emitter.cutoffAngleDegrees)
        plugin.fail("beam_width must be in (0, cutoff_angle]");
}

// Mitsuba 3's projector: `irradiance` (a texture or a colour; required), `scale` (default 1),
// to_world, and the perspective sensor's field of view (fov / fov_axis / focal_length) for the
// texture's resolution (a bitmap's pixels; 1 x 1 for anything else, as Mitsuba's textures).
void buildProjector(BuildContext& context, PluginProperties& plugin, Emitter& emitter) {
    emitter.type = EmitterType::Projector;
    if (!plugin.has("irradiance")) plugin.fail("missing parameter 'irradiance' (a texture or a colour)");
    emitter.texture = buildColorParameter(context, plugin, "irradiance", Rgb(1.0f), false);
    const float scale = plugin.getFloat("scale", 1.0f);
    if (!(scale >= 0.0f) || !std::isfinite(scale)) plugin.fail(*plugin.find("scale"), "must be finite and >= 0");
    emitter.radiance = Rgb(scale);
    const glm::mat4 toWorld = plugin.getTransform("to_world");
    if (!(std::fabs(glm::determinant(glm::mat3(toWorld))) > 0.0f)) plugin.fail("to_world is singular");
    emitter.toWorld = toWorld;
    emitter.position = transformPoint(toWorld, glm::vec3(0.0f));
    emitter.direction = glm::vec3(toWorld * glm::vec4(0.0f, 0.0f, 1.0f, 0.0f));  // unnormalised
    int width = 1, height = 1;
    const Texture& irradiance = context.scene.textures[size_t(emitter.texture)];
    if (irradiance.type == TextureType::Bitmap) {
        const Image& image = context.scene.images[size_t(irradiance.image)];
        width = image.width;
        height = image.height;
    }
    Camera fieldOfView;
    readFieldOfView(plugin, fieldOfView);
    float fovX = 0.0f, fovY = 0.0f;
    fieldOfView.fieldOfView(width, height, &fovX, &fovY);
    emitter.projectorCot = 1.0f / std::tan(0.5f * fovX);
    emitter.projectorAspect = float(width) / float(height);
}

void buildDirectional(BuildContext& context, PluginProperties& plugin, Emitter& emitter) {
    emitter.type = EmitterType::Directional;
    emitter.radiance = getColorParameter(context, plugin, "irradiance", Rgb(1.0f), false);
    if (auto direction = plugin.findVector("direction")) {
        if (plugin.hasTransform("to_world")) plugin.fail("give either 'direction' or 'to_world', not both");
        float length = glm::length(*direction);
        if (!(length > 0.0f)) plugin.fail(*plugin.find("direction"), "is the zero vector");
        emitter.direction = *direction / length;
    } else {
        emitter.direction = transformedDirection(plugin, plugin.getTransform("to_world"));
    }
}

void buildEnvmap(BuildContext& context, PluginProperties& plugin, Emitter& emitter) {
    emitter.type = EmitterType::Envmap;
    PluginParameter* file = plugin.find("filename");
    if (!file) plugin.fail("missing parameter 'filename'");
    std::string path = resolveScenePath(plugin.getString("filename", ""), file->node->location,
                                        context.document.mainPath,
                                        plugin.label() + ": parameter 'filename'",
                                        context.document.searchPaths);
    emitter.image = context.loadImage(path, true, plugin.where());
    emitter.scale = plugin.getFloat("scale", 1.0f);
    if (!(emitter.scale >= 0.0f)) plugin.fail(*plugin.find("scale"), "must be >= 0");
    emitter.toWorld = plugin.getTransform("to_world");
}

void buildSkyFallback(BuildContext& context, PluginProperties& plugin, Emitter& emitter) {
    float scale = plugin.getFloat("scale", 1.0f) * plugin.getFloat("sky_scale", 1.0f);
    plugin.markAllUsed();
    emitter.type = EmitterType::Constant;
    emitter.radiance = Rgb(scale);
    context.warn(plugin.where() + ": '" + plugin.type() + "' is not supported; replaced by a "
                 "constant environment of radiance " + std::to_string(scale) +
                 " (no sun, no sky gradient)");
}

}  // namespace

int32_t buildAreaEmitter(BuildContext& context, const XmlNode& node, int32_t meshIndex) {
    PluginProperties plugin(node, context);
    if (plugin.type() != "area")
        plugin.fail("only 'area' emitters can be attached to a shape");
    Emitter emitter;
    emitter.type = EmitterType::Area;
    emitter.source = node.location;
    // Mitsuba 3's radiance may be a texture (evaluated at the surface's uv).
    if (PluginParameter* radiance = plugin.find("radiance"); radiance && radiance->value->tag == "texture") {
        emitter.texture = buildColorParameter(context, plugin, "radiance", Rgb(1.0f), false);
        emitter.radiance = Rgb(1.0f);
    } else {
        emitter.radiance = getColorParameter(context, plugin, "radiance", Rgb(1.0f), false);
    }
    emitter.mesh = meshIndex;
    emitter.twoSided = false;  // Mitsuba's area lights emit on the normal side only
    plugin.reportUnused();
    int32_t index = context.scene.addEmitter(emitter);
    context.scene.meshes[size_t(meshIndex)].emitter = index;
    return index;
}

void buildStandaloneEmitter(BuildContext& context, const XmlNode& node) {
    PluginProperties plugin(node, context);
    const std::string& type = plugin.type();
    Emitter emitter;
    emitter.source = node.location;
    if (type == "area") {
        // Built by the shapes that reference it; the loader checks that some shape does.
        plugin.markAllUsed();
        return;
    } else if (type == "point") {
        buildPoint(context, plugin, emitter);
    } else if (type == "spot") {
        buildSpot(context, plugin, emitter);
    } else if (type == "constant") {
        emitter.type = EmitterType::Constant;
        emitter.radiance = getColorParameter(context, plugin, "radiance", Rgb(1.0f), false);
    } else if (type == "envmap") {
        buildEnvmap(context, plugin, emitter);
    } else if (type == "directional") {
        buildDirectional(context, plugin, emitter);
    } else if (type == "projector") {
        buildProjector(context, plugin, emitter);
    } else if (type == "sunsky" || type == "sky" || type == "sun") {
        buildSkyFallback(context, plugin, emitter);
    } else {
        plugin.fail("unsupported emitter type (supported: area, point, spot, constant, envmap, "
                    "directional, projector; sunsky falls back to constant)");
    }
    // Mitsuba 0.6 tells an emitter inside a medium which one it is (<ref id="fog"/>). Ours
    // needs no such hint (shadow rays start in the shading point's medium and change medium at
    // the surfaces they cross), so the medium is built (checked) and otherwise not used.
    for (const XmlNode* medium : plugin.takeNested("medium")) buildMedium(context, *medium);
    plugin.reportUnused();
    context.scene.addEmitter(emitter);
}

}  // namespace pg::mitsuba
