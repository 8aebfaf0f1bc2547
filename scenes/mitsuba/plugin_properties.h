// The parameters of one plugin element (<bsdf>, <shape>, <emitter>, ...), collected from its
// children with both dialects' names normalised to snake_case, with typed getters that name the
// file, line, plugin and parameter in every error, and bookkeeping of what the builder used so
// that parameters the loader does not understand are reported instead of silently ignored.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "scenes/mitsuba/build_context.h"
#include "scenes/mitsuba/xml_nodes.h"

namespace pg::mitsuba {

// One named parameter (<float name="fov" .../>, <texture name="reflectance">, <ref name=...>).
struct PluginParameter {
    std::string name;                // snake_case
    const XmlNode* node = nullptr;   // the element as written (for <ref>, the ref itself)
    const XmlNode* value = nullptr;  // the element holding the value (the ref's target)
    bool used = false;
};

// A nested plugin without a name, e.g. the <bsdf> inside a <shape> or a <ref id> to one.
struct NestedPlugin {
    const XmlNode* node = nullptr;    // as written
    const XmlNode* target = nullptr;  // the plugin element (the ref's target, or node itself)
    bool used = false;
};

class PluginProperties {
public:
    // Collects the parameters of `plugin`. Throws SceneError for duplicate parameter names,
    // unknown child elements, parameters without a name and dangling <ref>s.
    PluginProperties(const XmlNode& plugin, BuildContext& context);

    const XmlNode& node() const { return plugin_; }
    const std::string& type() const { return type_; }
    // "bsdf 'diffuse' (id \"white\")" for messages.
    std::string label() const;
    // "file:line: bsdf 'diffuse'" for messages about the plugin as a whole.
    std::string where() const;

    bool has(const std::string& name) const;
    // The parameter (marked used) or nullptr.
    PluginParameter* find(const std::string& name);

    float getFloat(const std::string& name, float fallback);
    std::optional<float> findFloat(const std::string& name);
    int getInteger(const std::string& name, int fallback);
    bool getBoolean(const std::string& name, bool fallback);
    std::string getString(const std::string& name, const std::string& fallback);
    std::optional<std::string> findString(const std::string& name);
    // <point> or <vector>: value="x, y, z" or x/y/z attributes (missing ones are 0).
    std::optional<glm::vec3> findVector(const std::string& name);
    // <transform name=...>; identity when absent.
    glm::mat4 getTransform(const std::string& name);
    bool hasTransform(const std::string& name) const;

    // Nested plugins with the given tag ("bsdf", "emitter", "rfilter", ...), marked used.
    std::vector<const XmlNode*> takeNested(const std::string& tag);
    // Every plugin given to this one, in file order, marked used: the nested plugins and the
    // parameters whose value is a plugin (<ref name="..." id="..."/>, a named nested plugin).
    // Each as {the element as written, the plugin element (a <ref>'s target)}.
    std::vector<std::pair<const XmlNode*, const XmlNode*>> takeAllPlugins();

    // Throws SceneError "file:line: <plugin>: parameter 'name': <message>".
    [[noreturn]] void fail(const PluginParameter& parameter, const std::string& message) const;
    [[noreturn]] void fail(const std::string& message) const;
    // "file:line: <plugin>: parameter 'name'" for one parameter.
    std::string describe(const PluginParameter& parameter) const;

    // Marks everything used (a plugin replaced wholesale by a fallback, with its own warning).
    void markAllUsed();
    // Warns about every parameter and nested plugin the builder did not use.
    void reportUnused();

private:
    PluginParameter& require(const std::string& name, const std::vector<std::string>& tags);
    std::string valueText(const PluginParameter& parameter) const;

    const XmlNode& plugin_;
    BuildContext& context_;
    std::string type_;
    std::vector<PluginParameter> parameters_;
    std::vector<NestedPlugin> nested_;
};

// True for element names that are plugins (shape, bsdf, texture, emitter, sensor, ...).
bool isPluginTag(const std::string& tag);

}  // namespace pg::mitsuba
