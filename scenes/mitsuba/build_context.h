// Stage 2 of loading (STYLE.md 7): the state shared by the builders that turn XmlNodes into the
// Scene: the id index (so <ref id> may point forwards, as in Mitsuba), memoised materials and
// textures (a bsdf used by many shapes is one Material), the image cache, and warnings (each
// distinct warning is reported once).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "scenes/mitsuba/mitsuba_loader.h"
#include "scenes/mitsuba/xml_nodes.h"
#include "scenes/scene.h"

namespace pg::mitsuba {

// One shape of a <shape type="shapegroup"> (shape_builder.cpp), prepared once for all the
// instances that place the group: its mesh in its own object space (normals already computed
// where Mitsuba computes them; material and media set), the matrix into the group's space
// (to_world with the built-in shape's own placement), and what is applied after transforming.
struct ShapeGroupMember {
    Mesh mesh;
    glm::mat4 objectToGroup{1.0f};
    std::string type;          // the shape's plugin type ("sphere", "obj", ...)
    bool flipNormals = false;  // flip_normals
    size_t droppedInFile = 0;  // degenerate triangles the mesh reader dropped
    std::string where;         // "file:line: shape 'sphere'" for messages
};

// A <shape type="shapegroup"> as read: its shapes in their object space, with their to_world
// (placeShapeGroup puts them into the scene once, in the group's space).
struct ShapeGroup {
    std::vector<ShapeGroupMember> members;
    size_t triangleCount = 0;
};

struct BuildContext {
    BuildContext(Scene& scene, const XmlDocument& document, const MitsubaLoadOptions& options);

    Scene& scene;
    const XmlDocument& document;
    const MitsubaLoadOptions& options;

    std::map<std::string, const XmlNode*> nodesById;  // every element with an id attribute
    std::set<const XmlNode*> referencedNodes;          // targets of <ref> that were resolved
    std::map<const XmlNode*, int32_t> materialsByNode;  // memoised bsdfs
    std::map<const XmlNode*, int32_t> texturesByNode;   // memoised textures
    std::map<const XmlNode*, int32_t> mediaByNode;      // memoised media
    int32_t defaultMaterial = kNone;         // shapes without bsdf (bsdf_builder.h)
    int32_t defaultEmitterMaterial = kNone;  // emitting shapes without bsdf
    std::map<std::string, int32_t> imagesByPath;        // path + "|raw" / "|srgb" -> image
    std::map<const XmlNode*, ShapeGroup> shapeGroupsByNode;  // built shapegroups
    std::map<const XmlNode*, int32_t> instanceGroupsByNode;  // Scene::instanceGroups indices

    // Records a warning (Scene::warnings and the callback); identical texts are reported once.
    void warn(const std::string& message);
    // Records `message` only the first time `key` is seen (one warning for many similar cases).
    void warnOnce(const std::string& key, const std::string& message);

    // Resolves <ref id="..."> (or any id) to its element; throws SceneError at `where`.
    const XmlNode& resolveId(const std::string& id, const SourceLocation& where);

    // Reads an image through the image reader (scenes/io), once per path and colour handling.
    // Returns the index into Scene::images. `where` is used for the error message.
    int32_t loadImage(const std::string& path, bool linearizeSrgb, const std::string& where);

    // Marks `node` as being built for the lifetime of the guard; throws SceneError if it already
    // is (a <ref> cycle such as a twosided bsdf that references itself).
    class CycleGuard {
    public:
        CycleGuard(BuildContext& context, const XmlNode& node);
        ~CycleGuard();
        CycleGuard(const CycleGuard&) = delete;
        CycleGuard& operator=(const CycleGuard&) = delete;

    private:
        BuildContext& context_;
        const XmlNode& node_;
    };

    // Scene version 0.x ("0.6.0") vs 3.x: a few defaults differ between the dialects.
    bool isLegacyDialect() const { return document.majorVersion < 2; }

private:
    std::set<std::string> reportedWarnings_;
    std::set<std::string> reportedKeys_;
    std::set<const XmlNode*> nodesBeingBuilt_;
};

}  // namespace pg::mitsuba
