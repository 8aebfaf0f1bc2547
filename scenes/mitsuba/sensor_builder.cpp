#include "scenes/mitsuba/sensor_builder.h"

#include <cmath>
#include <cstdlib>

#include "scenes/mitsuba/medium_builder.h"
#include "scenes/mitsuba/plugin_properties.h"
#include "scenes/mitsuba/value_parsing.h"
#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

void buildFilter(BuildContext& context, const XmlNode& node, Film& film) {
    PluginProperties plugin(node, context);
    const std::string& type = plugin.type();
    if (type == "box") {
        film.filter = FilterType::Box;
        film.filterRadius = plugin.getFloat("radius", 0.5f);
    } else if (type == "tent") {
        film.filter = FilterType::Tent;
        film.filterRadius = plugin.getFloat("radius", 1.0f);
    } else if (type == "gaussian") {
        film.filter = FilterType::Gaussian;
        film.gaussianStddev = plugin.getFloat("stddev", 0.5f);
        if (!(film.gaussianStddev > 0.0f)) plugin.fail(*plugin.find("stddev"), "must be > 0");
        film.filterRadius = 4.0f * film.gaussianStddev;
    } else {
        plugin.markAllUsed();
        context.warn(plugin.where() + ": reconstruction filter '" + type +
                     "' is not supported; using a gaussian with stddev 0.5");
        film.filter = FilterType::Gaussian;
        film.gaussianStddev = 0.5f;
        film.filterRadius = 2.0f;
    }
    if (!(film.filterRadius > 0.0f)) plugin.fail("filter radius must be > 0");
    plugin.reportUnused();
}

void buildFilm(BuildContext& context, const XmlNode& node, Film& film) {
    PluginProperties plugin(node, context);
    if (plugin.type() != "hdrfilm") {
        context.warn(plugin.where() + ": film '" + plugin.type() +
                     "' is treated as hdrfilm (we write OpenEXR and a PNG preview)");
    }
    film.width = plugin.getInteger("width", 768);
    film.height = plugin.getInteger("height", 576);
    constexpr int kMaxFilmSide = 1 << 15;  // keeps the framebuffer allocation sane
    if (film.width <= 0 || film.width > kMaxFilmSide)
        plugin.fail(*plugin.find("width"), "must be in [1, " + std::to_string(kMaxFilmSide) + "]");
    if (film.height <= 0 || film.height > kMaxFilmSide)
        plugin.fail(*plugin.find("height"), "must be in [1, " + std::to_string(kMaxFilmSide) + "]");
    std::string format = plugin.getString("file_format", "openexr");
    if (format != "openexr" && format != "exr")
        context.warn(plugin.where() + ": file_format '" + format + "' ignored; we write OpenEXR");
    std::string pixelFormat = plugin.getString("pixel_format", "rgb");
    if (pixelFormat != "rgb")
        context.warn(plugin.where() + ": pixel_format '" + pixelFormat + "' ignored; we write RGB");
    plugin.getString("component_format", "float32");  // output precision: we always write float32
    plugin.getBoolean("banner", false);               // 0.6 ldrfilm banner: never drawn
    film.filter = FilterType::Gaussian;  // Mitsuba's default rfilter
    film.gaussianStddev = 0.5f;
    film.filterRadius = 2.0f;
    std::vector<const XmlNode*> filters = plugin.takeNested("rfilter");
    if (filters.size() > 1) plugin.fail("has more than one <rfilter>");
    if (!filters.empty()) buildFilter(context, *filters[0], film);
    plugin.reportUnused();
}

void buildSampler(BuildContext& context, const XmlNode& node) {
    PluginProperties plugin(node, context);
    if (plugin.type() != "independent")
        context.warn(plugin.where() + ": sampler '" + plugin.type() +
                     "' is replaced by our independent (PCG) sampler with the same sample count");
    int count = plugin.getInteger("sample_count", 4);
    if (count <= 0) plugin.fail(*plugin.find("sample_count"), "must be > 0");
    context.scene.settings.samplesPerPixel = count;
    int seed = plugin.getInteger("seed", 0);
    context.scene.settings.seed = uint64_t(uint32_t(seed));
    plugin.getInteger("dimension", 0);  // stratification dimension: irrelevant without stratification
    plugin.getBoolean("jitter", true);
    plugin.reportUnused();
}

FovAxis parseFovAxis(PluginProperties& plugin) {
    std::string axis = plugin.getString("fov_axis", "x");
    if (axis == "x") return FovAxis::X;
    if (axis == "y") return FovAxis::Y;
    if (axis == "diagonal") return FovAxis::Diagonal;
    if (axis == "smaller") return FovAxis::Smaller;
    if (axis == "larger") return FovAxis::Larger;
    plugin.fail(*plugin.find("fov_axis"), "unknown value '" + axis +
                                              "' (expected x, y, diagonal, smaller or larger)");
}

}  // namespace

bool focalLengthToDiagonalFov(const std::string& text, float* fovDegrees) {
    std::string number = text;
    if (number.size() > 2 && number.compare(number.size() - 2, 2, "mm") == 0)
        number.resize(number.size() - 2);
    char* end = nullptr;
    double millimetres = std::strtod(number.c_str(), &end);
    if (end == number.c_str() || *end != '\0' || !(millimetres > 0.0) || !std::isfinite(millimetres))
        return false;
    const double diagonal = std::sqrt(36.0 * 36.0 + 24.0 * 24.0);  // 35 mm film
    *fovDegrees = float(2.0 * std::atan(diagonal / (2.0 * millimetres)) * 180.0 /
                        3.14159265358979323846);
    return true;
}

void readFieldOfView(PluginProperties& plugin, Camera& camera) {
    if (plugin.has("fov") && plugin.has("focal_length")) {
        plugin.fail("give either 'fov' or 'focal_length', not both");
    } else if (auto fov = plugin.findFloat("fov")) {
        camera.fovDegrees = *fov;
        if (!(*fov > 0.0f && *fov < 180.0f)) plugin.fail(*plugin.find("fov"), "must be in (0, 180) degrees");
        camera.fovAxis = parseFovAxis(plugin);
    } else {
        // As Mitsuba: without 'fov', a focal length (default 50mm) on 35 mm film's diagonal.
        std::string text = plugin.getString("focal_length", "50mm");
        if (!focalLengthToDiagonalFov(text, &camera.fovDegrees))
            plugin.fail(*plugin.find("focal_length"), "'" + text + "' is not a length like 50mm");
        camera.fovAxis = FovAxis::Diagonal;
    }
}

void buildSensor(BuildContext& context, const XmlNode& node) {
    PluginProperties plugin(node, context);
    const std::string& type = plugin.type();
    Camera& camera = context.scene.camera;
    if (type == "thinlens") {
        plugin.getFloat("aperture_radius", 0.0f);
        context.warn(plugin.where() + ": 'thinlens' is rendered as a pinhole 'perspective' camera "
                     "(no depth of field)");
    } else if (type == "orthographic") {
        camera.projection = CameraProjection::Orthographic;
    } else if (type != "perspective") {
        plugin.fail("unsupported sensor type (supported: perspective, orthographic)");
    }
    // (Orthographic: no field of view; the film spans x in [-1, 1] of camera space.)
    if (camera.projection != CameraProjection::Orthographic) readFieldOfView(plugin, camera);
    camera.nearClip = plugin.getFloat("near_clip", 1e-2f);
    if (!(camera.nearClip > 0.0f)) plugin.fail(*plugin.find("near_clip"), "must be > 0");
    // Primary rays end at the far clip plane (Mitsuba: default 1e4); farther geometry is not
    // seen directly (the ray counts as escaped), only through bounces.
    camera.farClip = plugin.getFloat("far_clip", 1e4f);
    if (!(camera.farClip > camera.nearClip)) {
        const std::string message =
            "must be greater than near_clip (" + std::to_string(camera.nearClip) + ")";
        if (PluginParameter* farClip = plugin.find("far_clip")) plugin.fail(*farClip, message);
        plugin.fail("far_clip (default 10000) " + message);
    }
    // Mitsuba's pinhole ignores focus_distance too (it only matters to thinlens).
    plugin.getFloat("focus_distance", 0.0f);
    camera.cameraToWorld = plugin.getTransform("to_world");
    if (!(std::fabs(glm::determinant(glm::mat3(camera.cameraToWorld))) > 0.0f))
        plugin.fail("to_world is singular");

    std::vector<const XmlNode*> films = plugin.takeNested("film");
    if (films.size() > 1) plugin.fail("has more than one <film>");
    if (!films.empty()) buildFilm(context, *films[0], context.scene.film);
    std::vector<const XmlNode*> samplers = plugin.takeNested("sampler");
    if (samplers.size() > 1) plugin.fail("has more than one <sampler>");
    if (!samplers.empty()) buildSampler(context, *samplers[0]);
    // The medium the camera sits in: <ref id="..."/> or a nested <medium> (any name).
    std::vector<const XmlNode*> media = plugin.takeNested("medium");
    if (PluginParameter* named = plugin.find("medium")) media.push_back(named->value);
    if (media.size() > 1) plugin.fail("has more than one medium");
    if (!media.empty()) {
        if (media[0]->tag != "medium") plugin.fail("'medium' does not refer to a <medium>");
        camera.medium = buildMedium(context, *media[0]);
    }
    plugin.reportUnused();
}

void buildIntegrator(BuildContext& context, const XmlNode& node) {
    BuildContext::CycleGuard guard(context, node);
    PluginProperties plugin(node, context);
    const std::string& type = plugin.type();
    RenderSettings& settings = context.scene.settings;
    settings.integratorType = type;
    std::vector<const XmlNode*> nested = plugin.takeNested("integrator");
    if (!nested.empty() && type == "moment") {
        // Mitsuba 3's moment: its nested integrator's image and, as a layer, the second moment
        // of its samples (render's "m2" layer). One nested integrator is rendered.
        plugin.markAllUsed();
        if (nested.size() > 1)
            context.warn(plugin.where() + ": 'moment' with " + std::to_string(nested.size()) +
                         " nested integrators renders the first (" + nested[0]->location.str() +
                         ") only");
        buildIntegrator(context, *nested[0]);
        settings.secondMomentLayer = true;
        return;
    }
    if (!nested.empty() && type == "aov") {
        plugin.markAllUsed();
        context.warn(plugin.where() + ": 'aov' is not supported; rendering its nested "
                     "integrator (" + nested[0]->location.str() + ") instead");
        buildIntegrator(context, *nested[0]);
        return;
    }
    settings.maxDepth = plugin.getInteger("max_depth", -1);
    if (settings.maxDepth < -1) plugin.fail(*plugin.find("max_depth"), "must be >= -1");
    settings.russianRouletteDepth = plugin.getInteger("rr_depth", 5);
    if (settings.russianRouletteDepth <= 0) plugin.fail(*plugin.find("rr_depth"), "must be > 0");
    settings.hideEmitters = plugin.getBoolean("hide_emitters", false);  // 0.6: hideEmitters
    if (type == "path") {
        // our integrator
    } else if (type == "volpath" || type == "volpath_simple" || type == "volpathmis") {
        // our integrator, with participating media (Mitsuba 3's volpath semantics)
    } else if (type == "ptracer") {
        context.warn(plugin.where() + ": 'ptracer' (a particle tracer) is rendered by our path "
                     "tracer: the same image in expectation, other noise");
        plugin.getInteger("samples_per_pass", 0);  // a particle tracer's batching: no meaning here
    } else if (type == "direct") {
        // Mitsuba 0.6 and 3: emitter and BSDF samples at the first hit, both shading_samples
        // (default 1) unless given; 3 refuses shading_samples next to either. One of each is a
        // path of two segments; other counts get the direct estimator (path_tracer.h).
        settings.maxDepth = 2;
        PluginParameter* shading = plugin.find("shading_samples");
        PluginParameter* emitter = plugin.find("emitter_samples");
        PluginParameter* bsdf = plugin.find("bsdf_samples");
        if (shading && (emitter || bsdf) && !context.isLegacyDialect())
            plugin.fail(*shading, "cannot be given with emitter_samples or bsdf_samples "
                                  "(Mitsuba 3 refuses both)");
        const int shadingSamples = plugin.getInteger("shading_samples", 1);
        if (shadingSamples < 0) plugin.fail(*shading, "must be >= 0");
        settings.directEmitterSamples = plugin.getInteger("emitter_samples", shadingSamples);
        settings.directBsdfSamples = plugin.getInteger("bsdf_samples", shadingSamples);
        if (settings.directEmitterSamples < 0) plugin.fail(*emitter, "must be >= 0");
        if (settings.directBsdfSamples < 0) plugin.fail(*bsdf, "must be >= 0");
        if (settings.directEmitterSamples + settings.directBsdfSamples == 0)
            plugin.fail("needs at least one emitter or BSDF sample (emitter_samples and "
                        "bsdf_samples are both 0)");
        if (settings.directEmitterSamples > kMaxDirectSamples ||
            settings.directBsdfSamples > kMaxDirectSamples)
            plugin.fail("at most " + std::to_string(kMaxDirectSamples) + " emitter and " +
                        std::to_string(kMaxDirectSamples) + " BSDF samples per pixel sample (got " +
                        std::to_string(settings.directEmitterSamples) + " and " +
                        std::to_string(settings.directBsdfSamples) + "): raise the spp instead");
        plugin.getBoolean("strict_normals", false);  // 0.6: our shading-normal rule is strict

    } else {
        context.warn(plugin.where() + ": unknown integrator type '" + type +
                     "' is mapped to our path tracer (max_depth " +
                     std::to_string(settings.maxDepth) + ", rr_depth " +
                     std::to_string(settings.russianRouletteDepth) + ")");
    }
    plugin.reportUnused();
}

}  // namespace pg::mitsuba
