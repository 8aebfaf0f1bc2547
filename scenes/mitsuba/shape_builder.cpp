#include "scenes/mitsuba/shape_builder.h"

#include <cmath>
#include <utility>

#include "scenes/builtin_shapes.h"
#include "scenes/instances.h"
#include "scenes/io/mesh_io.h"
#include "scenes/mitsuba/bsdf_builder.h"
#include "scenes/mitsuba/emitter_builder.h"
#include "scenes/mitsuba/medium_builder.h"
#include "scenes/mitsuba/plugin_properties.h"
#include "scenes/scene_error.h"
#include "shaders/shared/shading_frame.h"

namespace pg::mitsuba {
namespace {

// Angle between two vectors, robust for nearly (anti)parallel ones.
float angleBetween(glm::vec3 a, glm::vec3 b) {
    return 2.0f * std::atan2(glm::length(a - b), glm::length(a + b));
}

MeshReadResult readMeshFile(BuildContext& context, PluginProperties& plugin) {
    PluginParameter* file = plugin.find("filename");
    if (!file) plugin.fail("missing parameter 'filename'");
    std::string path = resolveScenePath(plugin.getString("filename", ""), file->node->location,
                                        context.document.mainPath,
                                        plugin.label() + ": parameter 'filename'",
                                        context.document.searchPaths);
    try {
        if (plugin.type() == "obj") {
            MeshReadResult result = readObj(path);
            // Mitsuba flips v for OBJ files by default (their v = 0 is the image's bottom row,
            // the lookup's is its top: texture_shared.h).
            if (plugin.getBoolean("flip_tex_coords", true))
                for (glm::vec2& uv : result.mesh.uvs) uv.y = 1.0f - uv.y;
            return result;
        }
        if (plugin.type() == "ply") {
            MeshReadResult result = readPly(path);
            // Mitsuba 3's ply reads flip_tex_coords too, false by default.
            if (plugin.getBoolean("flip_tex_coords", false))
                for (glm::vec2& uv : result.mesh.uvs) uv.y = 1.0f - uv.y;
            return result;
        }
        int shapeIndex = plugin.getInteger("shape_index", 0);
        if (shapeIndex < 0) plugin.fail(*plugin.find("shape_index"), "must be >= 0");
        return readSerialized(path, shapeIndex);
    } catch (const SceneError& error) {
        // The reader names the file and the problem; add where the scene asked for it.
        throw SceneError(plugin.where() + ": " + error.what());
    }
}

Mesh makeBuiltinMesh(PluginProperties& plugin, glm::mat4* objectToWorld) {
    const std::string& type = plugin.type();
    if (type == "rectangle") return makeRectangleMesh();
    if (type == "cube") return makeCubeMesh();
    if (type == "disk") return makeDiskMesh();
    if (type == "cylinder") {
        // Mitsuba: the unit tube scaled by radius and |p1 - p0|, its axis turned onto p1 - p0
        // and moved to p0, before to_world.
        const glm::vec3 p0 = plugin.findVector("p0").value_or(glm::vec3(0.0f));
        const glm::vec3 p1 = plugin.findVector("p1").value_or(glm::vec3(0.0f, 0.0f, 1.0f));
        const float radius = plugin.getFloat("radius", 1.0f);
        if (!(radius > 0.0f) || !std::isfinite(radius))
            plugin.fail(*plugin.find("radius"), "must be a finite value > 0");
        const glm::vec3 axis = p1 - p0;
        const float length = glm::length(axis);
        if (!(length > 0.0f) || !std::isfinite(length))
            plugin.fail("p0 and p1 must be distinct finite points (the cylinder's axis)");
        // A right-handed basis around the axis (s x t = n keeps the normals outward).
        const pg_shared::ShadingFrame basis = pg_shared::pgShadingFrameFromNormal(axis / length);
        glm::mat4 local(1.0f);
        local[0] = glm::vec4(radius * basis.s, 0.0f);
        local[1] = glm::vec4(radius * basis.t, 0.0f);
        local[2] = glm::vec4(axis, 0.0f);
        local[3] = glm::vec4(p0, 1.0f);
        *objectToWorld = *objectToWorld * local;
        return makeCylinderMesh();
    }
    // sphere: Mitsuba applies center and radius before to_world.
    glm::vec3 center = plugin.findVector("center").value_or(glm::vec3(0.0f));
    float radius = plugin.getFloat("radius", 1.0f);
    if (!(radius > 0.0f)) plugin.fail(*plugin.find("radius"), "must be > 0");
    glm::mat4 local(1.0f);
    local[0][0] = local[1][1] = local[2][2] = radius;
    local[3] = glm::vec4(center, 1.0f);
    *objectToWorld = *objectToWorld * local;
    return makeSphereMesh();
}

void transformMesh(Mesh& mesh, const glm::mat4& m) {
    for (glm::vec3& p : mesh.positions) p = glm::vec3(m * glm::vec4(p, 1.0f));
    glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(m)));
    for (glm::vec3& n : mesh.normals) {
        glm::vec3 transformed = normalMatrix * n;
        float length = glm::length(transformed);
        n = length > 0.0f ? transformed / length : glm::vec3(0, 0, 1);
    }
}

// A unit sphere's mesh under `objectToWorld` is still a sphere when the transform is a
// similarity (orthogonal columns of one length): then it records the centre and radius.
void describeAnalyticSphere(const glm::mat4& objectToWorld, Mesh* mesh) {
    const float scale = similarityScale(glm::mat3(objectToWorld));
    if (!(scale > 0.0f)) return;
    mesh->analyticSphere = true;
    mesh->sphereCenter = glm::vec3(objectToWorld[3]);
    mesh->sphereRadius = scale;
}

void flipNormals(Mesh& mesh) {
    for (glm::uvec3& t : mesh.triangles) std::swap(t.y, t.z);
    for (glm::vec3& n : mesh.normals) n = -n;
}

int32_t shapeMaterial(BuildContext& context, PluginProperties& plugin, bool boundsMedium,
                      bool emits) {
    std::vector<const XmlNode*> bsdfs = plugin.takeNested("bsdf");
    if (PluginParameter* named = plugin.find("bsdf")) {  // <ref name="bsdf" id="..."/>
        if (named->value->tag != "bsdf") plugin.fail(*named, "does not refer to a <bsdf>");
        bsdfs.push_back(named->value);
    }
    if (bsdfs.size() > 1) plugin.fail("has more than one bsdf");
    if (bsdfs.empty()) {
        // Mitsuba 0.6's Shape::configure: a shape without bsdf that bounds a medium (and does
        // not emit) is a null interface. Mitsuba 3 gives every shape without bsdf a diffuse
        // one, medium boundaries included (its scenes say <bsdf type="null"/>).
        if (boundsMedium && !emits && context.isLegacyDialect()) return kNone;
        if (boundsMedium && !emits)
            context.warn(plugin.where() + ": bounds a medium but has no bsdf: Mitsuba 3 makes it "
                         "an opaque diffuse surface, and so does this renderer; add "
                         "<bsdf type=\"null\"/> for an invisible medium boundary");
        return defaultMaterial(context, emits);
    }
    if (bsdfs[0]->attribute("type") == "null") {  // Mitsuba 3's (and 0.6's internal) null bsdf
        PluginProperties null(*bsdfs[0], context);
        null.reportUnused();
        return kNone;
    }
    return buildMaterial(context, *bsdfs[0]);
}

// The shape's interior and exterior media: <ref name="interior" id="..."/> or a nested
// <medium name="interior" ...>. A nested medium without a name is an error (as in Mitsuba).
void readShapeMedia(BuildContext& context, PluginProperties& plugin, Mesh* mesh) {
    if (!plugin.takeNested("medium").empty())
        plugin.fail("a nested <medium> needs name=\"interior\" or name=\"exterior\"");
    const std::pair<const char*, int32_t*> sides[] = {{"interior", &mesh->interiorMedium},
                                                      {"exterior", &mesh->exteriorMedium}};
    for (const auto& [name, medium] : sides) {
        PluginParameter* parameter = plugin.find(name);
        if (parameter == nullptr) continue;
        if (parameter->value->tag != "medium") plugin.fail(*parameter, "does not refer to a <medium>");
        *medium = buildMedium(context, *parameter->value);
    }
}

}  // namespace

std::vector<glm::vec3> computeVertexNormals(const Mesh& mesh) {
    std::vector<glm::vec3> normals(mesh.positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 p[3] = {mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]};
        glm::vec3 faceNormal = glm::cross(p[1] - p[0], p[2] - p[0]);
        float length = glm::length(faceNormal);
        if (!(length > 0.0f)) continue;
        faceNormal /= length;
        for (int corner = 0; corner < 3; ++corner) {
            glm::vec3 e1 = p[(corner + 1) % 3] - p[corner], e2 = p[(corner + 2) % 3] - p[corner];
            float l1 = glm::length(e1), l2 = glm::length(e2);
            if (!(l1 > 0.0f) || !(l2 > 0.0f)) continue;
            normals[t[corner]] += angleBetween(e1 / l1, e2 / l2) * faceNormal;
        }
    }
    for (glm::vec3& n : normals) {
        float length = glm::length(n);
        n = length > 0.0f ? n / length : glm::vec3(0, 0, 1);
    }
    return normals;
}

namespace {

// A shape's or an instance's transform (`what` names it) must be finite and invertible.
void checkTransform(const PluginProperties& plugin, const glm::mat4& m, const char* what) {
    for (int row = 0; row < 4; ++row)
        for (int column = 0; column < 4; ++column)
            if (!std::isfinite(m[column][row])) plugin.fail(std::string(what) + " is not finite");
    if (!(std::fabs(glm::determinant(glm::mat3(m))) > 0.0f))
        plugin.fail(std::string(what) + " is singular (zero scale?)");
}

// What every shape does before it is placed: the mesh in its object space (read or built,
// normals computed where Mitsuba computes them) and the matrix to its parent's space (to_world
// and a built-in shape's own placement), checked to be finite and invertible.
ShapeGroupMember prepareShape(BuildContext& context, PluginProperties& plugin) {
    ShapeGroupMember shape;
    shape.type = plugin.type();
    shape.where = plugin.where();
    const std::string& type = shape.type;
    shape.objectToGroup = plugin.getTransform("to_world");
    if (type == "obj" || type == "ply" || type == "serialized") {
        MeshReadResult result = readMeshFile(context, plugin);
        for (const std::string& warning : result.warnings) context.warn(shape.where + ": " + warning);
        shape.mesh = std::move(result.mesh);
        shape.droppedInFile = result.droppedDegenerateTriangles;
    } else if (type == "rectangle" || type == "cube" || type == "sphere" || type == "disk" ||
               type == "cylinder") {
        shape.mesh = makeBuiltinMesh(plugin, &shape.objectToGroup);
    } else {
        plugin.fail("unsupported shape type (supported: obj, ply, serialized, rectangle, cube, "
                    "sphere, disk, cylinder, shapegroup, instance)");
    }
    checkTransform(plugin, shape.objectToGroup, "to_world");

    bool faceNormals = plugin.getBoolean("face_normals", false);
    if (faceNormals) shape.mesh.normals.clear();
    // Mitsuba computes smooth normals for meshes that come without them. Not for serialized
    // files: their reader drops the normals exactly when the file asks for face normals.
    else if (shape.mesh.normals.empty() && !shape.mesh.triangles.empty() && type != "serialized")
        shape.mesh.normals = computeVertexNormals(shape.mesh);
    shape.flipNormals = plugin.getBoolean("flip_normals", false);
    return shape;
}

// The prepared shape in its parent's space (the world, or its instance group's) under
// `objectToParent`: positions by the matrix, normals by its inverse transpose, flip_normals, a
// sphere's centre and radius under a similarity, and the triangles the transform collapsed
// dropped (warned with those of the file).
Mesh placeShape(BuildContext& context, const ShapeGroupMember& shape, Mesh mesh,
                const glm::mat4& objectToParent) {
    transformMesh(mesh, objectToParent);
    if (shape.flipNormals) flipNormals(mesh);
    if (shape.type == "sphere" && !shape.flipNormals) describeAnalyticSphere(objectToParent, &mesh);
    const size_t dropped = shape.droppedInFile + dropDegenerateTriangles(mesh);
    if (dropped > 0)
        context.warn(shape.where + ": dropped " + std::to_string(dropped) + " zero-area triangle(s)");
    return mesh;
}

// The shape's bsdf and media onto `mesh` (Mitsuba's rules for shapes without bsdf), and the
// nested area emitter, if any (more than one is an error).
const XmlNode* readShapeSurface(BuildContext& context, PluginProperties& plugin, Mesh* mesh) {
    readShapeMedia(context, plugin, mesh);
    std::vector<const XmlNode*> emitters = plugin.takeNested("emitter");
    if (emitters.size() > 1) plugin.fail("has more than one emitter");
    const bool boundsMedium = mesh->interiorMedium != kNone || mesh->exteriorMedium != kNone;
    mesh->material = shapeMaterial(context, plugin, boundsMedium, !emitters.empty());
    if (mesh->material == kNone && !emitters.empty())
        plugin.fail("a shape with a null bsdf cannot be an area emitter");
    return emitters.empty() ? nullptr : emitters[0];
}

// Whether `instance` (a <shape type="instance">) names `group` among its children.
bool instanceRefersTo(const BuildContext& context, const XmlNode& instance, const XmlNode& group) {
    for (const XmlNode& child : instance.children) {
        if (&child == &group) return true;
        if (child.tag != "ref") continue;
        auto it = context.nodesById.find(child.attribute("id"));
        if (it != context.nodesById.end() && it->second == &group) return true;
    }
    return false;
}

void buildInstance(BuildContext& context, PluginProperties& plugin, const XmlNode& node) {
    const glm::mat4 toWorld = plugin.getTransform("to_world");
    checkTransform(plugin, toWorld, "to_world");
    // Mitsuba 3's instance takes exactly one shapegroup and nothing else ("Only a shapegroup can
    // be specified in an instance"); Mitsuba 0.6's hands other children to Shape::addChild,
    // which keeps a bsdf that no intersection reads (they report the group's shapes), and
    // keeps the last shapegroup given.
    const XmlNode* group = nullptr;
    const XmlNode* groupGivenAt = nullptr;
    for (const auto& [written, target] : plugin.takeAllPlugins()) {
        const std::string what = (written->tag == "ref" ? "<ref id=\"" + written->attribute("id") +
                                                              "\"> (" + target->location.str() + ")"
                                                        : "nested <" + target->tag + ">");
        if (target->tag == "shape" && target->attribute("type") == "shapegroup") {
            if (group && !context.isLegacyDialect())
                plugin.fail("has more than one shapegroup (" + groupGivenAt->location.str() +
                            ", " + written->location.str() + "); Mitsuba 3 refuses this");
            if (group)
                context.warn(plugin.where() + ": more than one shapegroup; using the last (" +
                             written->location.str() + "), as Mitsuba 0.6 does");
            group = target;
            groupGivenAt = written;
        } else if (target->tag == "bsdf" && context.isLegacyDialect()) {
            context.warn(written->location.str() + ": " + plugin.label() + ": " + what +
                         ": an instance's bsdf is ignored (its shapegroup's shapes keep their "
                         "own bsdfs, as in Mitsuba 0.6)");
        } else {
            throw SceneError(written->location.str() + ": " + plugin.label() + ": " + what + " is <" + target->tag +
                        (target->findAttribute("type") ? " type=\"" + target->attribute("type") + "\""
                                                       : std::string()) +
                        ">, not a shapegroup: an instance takes one <ref id=\"...\"/> to a "
                        "<shape type=\"shapegroup\"> and its to_world (the group's shapes carry "
                        "the bsdfs; emitters cannot be instanced)");
        }
    }
    if (!group)
        plugin.fail("refers to no shapegroup: an instance needs <ref id=\"...\"/> naming a "
                    "<shape type=\"shapegroup\">");
    const int32_t sceneGroup = placeShapeGroup(context, *group);
    context.scene.instances.push_back(
        makeInstance(sceneGroup, toWorld, node.attribute("id", "instance@" + node.location.str()),
                     node.location));
    plugin.reportUnused();
}

}  // namespace

int32_t placeShapeGroup(BuildContext& context, const XmlNode& node) {
    if (auto it = context.instanceGroupsByNode.find(&node);
        it != context.instanceGroupsByNode.end())
        return it->second;
    const ShapeGroup& shapes = buildShapeGroup(context, node);
    InstanceGroup group;
    group.name = node.attribute("id", "shapegroup@" + node.location.str());
    group.source = node.location;
    const int32_t index = int32_t(context.scene.instanceGroups.size());
    for (const ShapeGroupMember& member : shapes.members) {
        Mesh mesh = placeShape(context, member, member.mesh, member.objectToGroup);
        if (mesh.triangles.empty()) {
            context.warn(member.where +
                         ": the shape has no triangles left; skipped (its "
                         "shapegroup's instances do not draw it)");
            continue;
        }
        mesh.group = index;
        group.meshes.push_back(context.scene.addMesh(std::move(mesh)));
    }
    context.scene.instanceGroups.push_back(std::move(group));
    context.instanceGroupsByNode.emplace(&node, index);
    return index;
}

const ShapeGroup& buildShapeGroup(BuildContext& context, const XmlNode& node) {
    if (auto it = context.shapeGroupsByNode.find(&node); it != context.shapeGroupsByNode.end())
        return it->second;
    PluginProperties plugin(node, context);
    ShapeGroup group;
    for (const auto& [written, target] : plugin.takeAllPlugins()) {
        const std::string type = target->attribute("type");
        const std::string at = written->location.str() + ": " + plugin.label() + ": ";
        if (target->tag != "shape")
            throw SceneError(at + "a shapegroup holds only shapes, not <" +
                        target->tag + " type=\"" + type + "\">");
        if (type == "shapegroup" || type == "instance") {
            const bool cycle = target == &node || (type == "instance" &&
                                                   instanceRefersTo(context, *target, node));
            throw SceneError(at + "<shape type=\"" + type + "\"> inside a "
                        "shapegroup: nested instancing is not permitted (Mitsuba 0.6 and 3 refuse "
                        "it)" + (cycle ? "; here the group would contain itself (a cycle)" : ""));
        }
        PluginProperties shapePlugin(*target, context);
        // Mitsuba 0.6 and 3: "Instancing of emitters is not supported", "Instancing of
        // sensors is not supported".
        for (const char* tag : {"emitter", "sensor"}) {
            std::vector<const XmlNode*> forbidden = shapePlugin.takeNested(tag);
            if (!forbidden.empty())
                throw SceneError(forbidden[0]->location.str() + ": " + shapePlugin.label() +
                                 ": a shape inside a shapegroup cannot have " +
                                 (tag[0] == 'e' ? "an " : "a ") + std::string(tag) + " (Mitsuba does not "
                                 "instance " + tag + "s; write the shape outside the group)");
        }
        ShapeGroupMember member = prepareShape(context, shapePlugin);
        member.mesh.name = target->attribute("id", type + "@" + target->location.str());
        member.mesh.source = target->location;
        readShapeSurface(context, shapePlugin, &member.mesh);
        shapePlugin.reportUnused();
        group.triangleCount += member.mesh.triangles.size();
        group.members.push_back(std::move(member));
    }
    plugin.reportUnused();
    return context.shapeGroupsByNode.emplace(&node, std::move(group)).first->second;
}

void buildShape(BuildContext& context, const XmlNode& node) {
    PluginProperties plugin(node, context);
    const std::string& type = plugin.type();
    if (type == "shapegroup") {  // renders nothing by itself
        buildShapeGroup(context, node);
        return;
    }
    if (type == "instance") {
        buildInstance(context, plugin, node);
        return;
    }
    ShapeGroupMember shape = prepareShape(context, plugin);
    Mesh mesh = placeShape(context, shape, std::move(shape.mesh), shape.objectToGroup);
    mesh.name = node.attribute("id", type + "@" + node.location.str());
    mesh.source = node.location;
    const XmlNode* emitter = readShapeSurface(context, plugin, &mesh);
    if (mesh.triangles.empty()) {
        plugin.markAllUsed();
        context.warn(plugin.where() + ": the shape has no triangles left; skipped" +
                     std::string(emitter ? " together with its area emitter" : ""));
        return;
    }
    int32_t meshIndex = context.scene.addMesh(std::move(mesh));
    if (emitter) buildAreaEmitter(context, *emitter, meshIndex);
    plugin.reportUnused();
}

}  // namespace pg::mitsuba
