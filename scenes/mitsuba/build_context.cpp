#include "scenes/mitsuba/build_context.h"

#include <functional>

#include "scenes/io/image_io.h"
#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

void indexIds(const XmlNode& node, std::map<std::string, const XmlNode*>& index) {
    // (<ref id> and <alias id> name an object; they do not declare one.)
    if (const std::string* id = node.findAttribute("id");
        id && node.tag != "ref" && node.tag != "alias") {
        if (id->empty()) throw SceneError(node.describe() + ": empty id attribute");
        auto [it, inserted] = index.emplace(*id, &node);
        if (!inserted)
            throw SceneError(node.describe() + ": id \"" + *id + "\" is already used at " +
                             it->second->location.str());
    }
    for (const XmlNode& child : node.children) indexIds(child, index);
}

}  // namespace

BuildContext::BuildContext(Scene& scene_, const XmlDocument& document_,
                           const MitsubaLoadOptions& options_)
    : scene(scene_), document(document_), options(options_) {
    indexIds(document.root, nodesById);
    // <alias id="existing" as="other"/> (Mitsuba 0.x and 3): a second id for the same object,
    // usable by <ref> anywhere (aliases may chain, in document order).
    for (const XmlNode& node : document.root.children) {
        if (node.tag != "alias") continue;
        const std::string& id = node.requireAttribute("id");
        const std::string& as = node.requireAttribute("as");
        if (as.empty()) throw SceneError(node.describe() + ": empty 'as' attribute");
        auto target = nodesById.find(id);
        if (target == nodesById.end())
            throw SceneError(node.describe() + ": no object with id \"" + id + "\" (declare it "
                             "before or after the alias, at any level)");
        auto [it, inserted] = nodesById.emplace(as, target->second);
        if (!inserted)
            throw SceneError(node.describe() + ": id \"" + as + "\" is already used at " +
                             it->second->location.str());
    }
}

void BuildContext::warn(const std::string& message) {
    if (!reportedWarnings_.insert(message).second) return;
    scene.warnings.push_back(message);
    if (options.warningCallback) options.warningCallback(message);
}

BuildContext::CycleGuard::CycleGuard(BuildContext& context, const XmlNode& node)
    : context_(context), node_(node) {
    if (!context.nodesBeingBuilt_.insert(&node).second)
        throw SceneError(node.describe() + ": refers to itself (a <ref> cycle)");
}

BuildContext::CycleGuard::~CycleGuard() { context_.nodesBeingBuilt_.erase(&node_); }

void BuildContext::warnOnce(const std::string& key, const std::string& message) {
    if (reportedKeys_.insert(key).second) warn(message);
}

const XmlNode& BuildContext::resolveId(const std::string& id, const SourceLocation& where) {
    auto it = nodesById.find(id);
    if (it == nodesById.end())
        throw SceneError(where.str() + ": <ref id=\"" + id + "\">: no object with this id");
    referencedNodes.insert(it->second);
    return *it->second;
}

int32_t BuildContext::loadImage(const std::string& path, bool linearizeSrgb,
                                const std::string& where) {
    std::string key = path + (linearizeSrgb ? "|srgb" : "|raw");
    if (auto it = imagesByPath.find(key); it != imagesByPath.end()) return it->second;
    Image image;
    try {
        image = readImage(path, linearizeSrgb);
    } catch (const SceneError& error) {
        throw SceneError(where + ": " + error.what());
    }
    scene.images.push_back(std::move(image));
    int32_t index = int32_t(scene.images.size() - 1);
    imagesByPath.emplace(key, index);
    return index;
}

}  // namespace pg::mitsuba
