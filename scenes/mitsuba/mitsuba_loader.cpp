// Stage 2 driver: walks the <scene>'s top-level elements and hands them to the builders, then
// checks what only the whole scene can tell (area emitters nobody references, objects declared
// but never used) and validates the result.
#include "scenes/mitsuba/mitsuba_loader.h"

#include <exception>
#include <memory>

#include "scenes/mitsuba/bsdf_builder.h"
#include "scenes/mitsuba/build_context.h"
#include "scenes/mitsuba/emitter_builder.h"
#include "scenes/mitsuba/legacy_upgrade.h"
#include "scenes/mitsuba/medium_builder.h"
#include "scenes/mitsuba/sensor_builder.h"
#include "scenes/mitsuba/shape_builder.h"
#include "scenes/mitsuba/texture_builder.h"
#include "scenes/mitsuba/xml_nodes.h"
#include "scenes/scene_error.h"

namespace pg {
namespace {

using mitsuba::BuildContext;
using mitsuba::XmlDocument;
using mitsuba::XmlNode;

// Mitsuba's `path` and `direct` integrators (and `path`, Mitsuba 3's default when the scene
// has no integrator) ignore participating media: rays cross them unattenuated. So does ours
// for such scenes, with a warning, so that the image is what Mitsuba renders; null interfaces
// stay transparent.
void ignoreMediaOutsideVolpath(BuildContext& context, bool defaultIntegrator) {
    Scene& scene = context.scene;
    const std::string& type = scene.settings.integratorType;
    if (scene.media.empty() || !(defaultIntegrator || type == "path" || type == "direct")) return;
    context.warn(scene.sourcePath + ": the '" + type + "' integrator" +
                 (defaultIntegrator ? " (the default)" : "") + " ignores participating media, "
                 "as Mitsuba's does: " + std::to_string(scene.media.size()) +
                 " medium/media not rendered (use 'volpath' to render them)");
    for (Mesh& mesh : scene.meshes) mesh.interiorMedium = mesh.exteriorMedium = kNone;
    scene.camera.medium = kNone;
    scene.media.clear();
}

Scene buildScene(const XmlDocument& document, const MitsubaLoadOptions& options) {
    Scene scene;
    scene.sourcePath = document.mainPath;
    scene.sourceFiles = document.includedFiles;
    scene.settings.samplesPerPixel = 4;  // Mitsuba's default sample_count
    BuildContext context(scene, document, options);
    scene.settings.nullInterfacesCountDepth = context.isLegacyDialect();  // 0.6's volpath
    for (const std::string& warning : document.warnings) context.warn(warning);

    std::vector<const XmlNode*> sensors, integrators, shapes, emitters, declarations;
    for (const XmlNode& node : document.root.children) {
        if (node.tag == "sensor") sensors.push_back(&node);
        else if (node.tag == "integrator") integrators.push_back(&node);
        else if (node.tag == "shape" && node.attribute("type") == "shapegroup")
            declarations.push_back(&node);  // built by the instances that refer to it
        else if (node.tag == "shape") shapes.push_back(&node);
        else if (node.tag == "emitter") emitters.push_back(&node);
        else if (node.tag == "bsdf" || node.tag == "texture" || node.tag == "medium" ||
                 node.tag == "phase")
            declarations.push_back(&node);
        else if (node.tag == "alias") continue;  // resolved with the ids (BuildContext)
        else if (node.tag == "subsurface")
            throw SceneError(node.describe() + ": subsurface scattering integrators are not "
                             "supported (<subsurface>); bound a <medium> by a dielectric "
                             "shape instead");
        else if (node.tag == "null") {
            // Mitsuba 0.x's <null id="..."/>: an id bound to no object; a <ref> to it adds
            // nothing (PluginProperties skips it).
            node.requireAttribute("id");
            continue;
        }
        else
            throw SceneError(node.describe() + ": unsupported element at scene level (supported: "
                             "sensor, integrator, shape, emitter, bsdf, texture, default, include, "
                             "path, alias, null)");
    }
    if (integrators.size() > 1)
        context.warn(integrators[1]->describe() + ": more than one <integrator>; using the first (" +
                     integrators[0]->location.str() + ")");
    if (!integrators.empty()) mitsuba::buildIntegrator(context, *integrators[0]);
    if (sensors.size() > 1)
        context.warn(sensors[1]->describe() + ": more than one <sensor>; using the first (" +
                     sensors[0]->location.str() + ")");
    if (!sensors.empty()) mitsuba::buildSensor(context, *sensors[0]);
    for (const XmlNode* shape : shapes) mitsuba::buildShape(context, *shape);
    for (const XmlNode* emitter : emitters) {
        mitsuba::buildStandaloneEmitter(context, *emitter);
        if (emitter->attribute("type") == "area" && !context.referencedNodes.count(emitter))
            throw SceneError(emitter->describe() +
                             ": an area emitter must be inside a <shape> or referenced by one");
    }
    // Mitsuba instantiates every object declared at scene level, used or not, so an unused bsdf
    // or texture with an unknown type or a bad parameter makes it refuse the scene: ours are
    // built too (into a scratch scene: the render carries none of them) and their errors stop
    // the load; their warnings are kept.
    // (One scratch context for all of them: ids indexed and images read once.)
    Scene scratch;
    MitsubaLoadOptions scratchOptions = options;
    scratchOptions.warningCallback = nullptr;
    std::unique_ptr<BuildContext> scratchContext;
    for (const XmlNode* declaration : declarations) {
        bool used = context.referencedNodes.count(declaration) ||
                    context.materialsByNode.count(declaration) ||
                    context.texturesByNode.count(declaration) ||
                    context.mediaByNode.count(declaration) ||
                    context.shapeGroupsByNode.count(declaration);
        if (used) continue;
        if (!scratchContext)
            scratchContext = std::make_unique<BuildContext>(scratch, document, scratchOptions);
        const size_t firstWarning = scratch.warnings.size();
        if (declaration->tag == "bsdf") {
            if (declaration->attribute("type") != "null")
                mitsuba::buildMaterial(*scratchContext, *declaration);
        } else if (declaration->tag == "texture") {
            mitsuba::buildTexture(*scratchContext, *declaration);
        } else if (declaration->tag == "medium") {
            mitsuba::buildMedium(*scratchContext, *declaration);
        } else if (declaration->tag == "shape") {  // a shapegroup that no instance places
            mitsuba::buildShapeGroup(*scratchContext, *declaration);
            for (size_t w = firstWarning; w < scratch.warnings.size(); ++w)
                context.warn(scratch.warnings[w]);
            context.warn(declaration->describe() + ": no instance refers to this shapegroup: "
                         "it renders nothing (as in Mitsuba)");
            continue;
        } else {
            continue;  // a <phase> is built by the media that reference it
        }
        for (size_t w = firstWarning; w < scratch.warnings.size(); ++w) context.warn(scratch.warnings[w]);
        context.warn(declaration->describe() + ": declared but never used (ignored)");
    }
    ignoreMediaOutsideVolpath(context, integrators.empty());
    bindMeshAttributes(scene);
    validateScene(scene);
    return scene;
}

template <typename Function>
Scene withErrorContext(const std::string& path, Function&& load) {
    try {
        return load();
    } catch (const SceneError&) {
        throw;
    } catch (const std::exception& error) {
        throw SceneError(path + ": " + error.what());
    }
}

}  // namespace

Scene loadMitsubaScene(const std::string& path, const MitsubaLoadOptions& options) {
    return withErrorContext(path, [&] {
        XmlDocument document = mitsuba::parseXmlFile(path, options.parameters);
        mitsuba::upgradeLegacyScene(document);
        return buildScene(document, options);
    });
}

Scene loadMitsubaSceneFromString(const std::string& xml, const std::string& virtualPath,
                                 const MitsubaLoadOptions& options) {
    return withErrorContext(virtualPath, [&] {
        XmlDocument document = mitsuba::parseXmlString(xml, virtualPath, options.parameters);
        mitsuba::upgradeLegacyScene(document);
        return buildScene(document, options);
    });
}

}  // namespace pg
