#include "scenes/mitsuba/plugin_properties.h"

#include <algorithm>

#include "scenes/mitsuba/transforms.h"
#include "scenes/mitsuba/value_parsing.h"
#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

const char* const kParameterTags[] = {"float", "integer", "boolean", "string",   "rgb",
                                      "srgb",  "spectrum", "blackbody", "point", "vector",
                                      "transform", "color"};
const char* const kPluginTags[] = {"shape", "bsdf", "texture", "emitter", "sensor", "film",
                                   "sampler", "rfilter", "integrator", "medium", "phase",
                                   "volume", "subsurface"};

bool isParameterTag(const std::string& tag) {
    return std::any_of(std::begin(kParameterTags), std::end(kParameterTags),
                       [&](const char* t) { return tag == t; });
}

}  // namespace

bool isPluginTag(const std::string& tag) {
    return std::any_of(std::begin(kPluginTags), std::end(kPluginTags),
                       [&](const char* t) { return tag == t; });
}

PluginProperties::PluginProperties(const XmlNode& plugin, BuildContext& context)
    : plugin_(plugin), context_(context), type_(plugin.attribute("type")) {
    for (const XmlNode& child : plugin.children) {
        const std::string* name = child.findAttribute("name");
        const XmlNode* value = &child;
        if (child.tag == "ref") {
            value = &context.resolveId(child.requireAttribute("id"), child.location);
            if (value->tag == "null") continue;  // a <null id> object: nothing to add
        } else if (child.tag == "animation") {
            throw SceneError(child.location.str() + ": " + label() + ": <" + child.tag +
                             "> parameters are not supported");
        } else if (!isParameterTag(child.tag) && !isPluginTag(child.tag)) {
            throw SceneError(child.location.str() + ": " + label() + ": unknown element <" +
                             child.tag + ">");
        }
        bool isParameter = isParameterTag(child.tag) || (name && !name->empty());
        if (!isParameter) {
            nested_.push_back(NestedPlugin{&child, value, false});
            continue;
        }
        if (!name || name->empty())
            throw SceneError(child.location.str() + ": " + label() + ": <" + child.tag +
                             "> parameter without a 'name' attribute");
        std::string normalized = normalizeParameterName(*name);
        for (const PluginParameter& existing : parameters_) {
            if (existing.name == normalized)
                throw SceneError(child.location.str() + ": " + label() + ": parameter '" +
                                 *name + "' is given twice (first at " +
                                 existing.node->location.str() + ")");
        }
        parameters_.push_back(PluginParameter{normalized, &child, value, false});
    }
}

std::string PluginProperties::label() const {
    std::string text = plugin_.tag + " '" + type_ + "'";
    if (const std::string* id = plugin_.findAttribute("id")) text += " (id \"" + *id + "\")";
    return text;
}

std::string PluginProperties::where() const { return plugin_.location.str() + ": " + label(); }

std::string PluginProperties::describe(const PluginParameter& parameter) const {
    return parameter.node->location.str() + ": " + label() + ": parameter '" + parameter.name +
           "'";
}

void PluginProperties::fail(const PluginParameter& parameter, const std::string& message) const {
    throw SceneError(describe(parameter) + ": " + message);
}

void PluginProperties::fail(const std::string& message) const {
    throw SceneError(where() + ": " + message);
}

bool PluginProperties::has(const std::string& name) const {
    return std::any_of(parameters_.begin(), parameters_.end(),
                       [&](const PluginParameter& p) { return p.name == name; });
}

PluginParameter* PluginProperties::find(const std::string& name) {
    for (PluginParameter& parameter : parameters_) {
        if (parameter.name == name) {
            parameter.used = true;
            return &parameter;
        }
    }
    return nullptr;
}

PluginParameter& PluginProperties::require(const std::string& name,
                                           const std::vector<std::string>& tags) {
    PluginParameter* parameter = find(name);
    if (std::find(tags.begin(), tags.end(), parameter->value->tag) == tags.end()) {
        std::string expected;
        for (const std::string& tag : tags) expected += (expected.empty() ? "<" : " or <") + tag + ">";
        fail(*parameter, "expected " + expected + ", found <" + parameter->value->tag + ">");
    }
    return *parameter;
}

std::string PluginProperties::valueText(const PluginParameter& parameter) const {
    const std::string* value = parameter.value->findAttribute("value");
    if (!value) fail(parameter, "missing 'value' attribute");
    return *value;
}

std::optional<float> PluginProperties::findFloat(const std::string& name) {
    if (!has(name)) return std::nullopt;
    PluginParameter& parameter = require(name, {"float", "integer"});
    return parseFiniteFloat(valueText(parameter), parameter.node->location,
                            label() + ": parameter '" + name + "'");
}

float PluginProperties::getFloat(const std::string& name, float fallback) {
    return findFloat(name).value_or(fallback);
}

int PluginProperties::getInteger(const std::string& name, int fallback) {
    if (!has(name)) return fallback;
    PluginParameter& parameter = require(name, {"integer"});
    return parseInteger(valueText(parameter), parameter.node->location,
                        label() + ": parameter '" + name + "'");
}

bool PluginProperties::getBoolean(const std::string& name, bool fallback) {
    if (!has(name)) return fallback;
    PluginParameter& parameter = require(name, {"boolean"});
    return parseBoolean(valueText(parameter), parameter.node->location,
                        label() + ": parameter '" + name + "'");
}

std::optional<std::string> PluginProperties::findString(const std::string& name) {
    if (!has(name)) return std::nullopt;
    PluginParameter& parameter = require(name, {"string"});
    return valueText(parameter);
}

std::string PluginProperties::getString(const std::string& name, const std::string& fallback) {
    return findString(name).value_or(fallback);
}

std::optional<glm::vec3> PluginProperties::findVector(const std::string& name) {
    if (!has(name)) return std::nullopt;
    PluginParameter& parameter = require(name, {"point", "vector"});
    const XmlNode& node = *parameter.value;
    std::string what = label() + ": parameter '" + name + "'";
    if (const std::string* value = node.findAttribute("value")) {
        std::vector<float> numbers = parseFloatList(*value, node.location, what);
        if (numbers.size() == 1) return glm::vec3(numbers[0]);
        if (numbers.size() != 3) fail(parameter, "expected 3 numbers in '" + *value + "'");
        return glm::vec3(numbers[0], numbers[1], numbers[2]);
    }
    glm::vec3 result(0.0f);
    const char* axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
        if (const std::string* text = node.findAttribute(axes[i]))
            result[i] = parseFiniteFloat(*text, node.location, what + " " + axes[i]);
    return result;
}

bool PluginProperties::hasTransform(const std::string& name) const { return has(name); }

glm::mat4 PluginProperties::getTransform(const std::string& name) {
    if (!has(name)) return glm::mat4(1.0f);
    PluginParameter& parameter = require(name, {"transform"});
    return parseTransform(*parameter.value);
}

std::vector<const XmlNode*> PluginProperties::takeNested(const std::string& tag) {
    std::vector<const XmlNode*> result;
    for (NestedPlugin& nested : nested_) {
        if (nested.target->tag == tag) {
            nested.used = true;
            result.push_back(nested.target);
        }
    }
    return result;
}

std::vector<std::pair<const XmlNode*, const XmlNode*>> PluginProperties::takeAllPlugins() {
    std::vector<std::pair<const XmlNode*, const XmlNode*>> result;
    for (NestedPlugin& nested : nested_) {
        nested.used = true;
        result.emplace_back(nested.node, nested.target);
    }
    for (PluginParameter& parameter : parameters_) {
        if (!isPluginTag(parameter.value->tag)) continue;
        parameter.used = true;
        result.emplace_back(parameter.node, parameter.value);
    }
    // (The elements as written are this plugin's children, one array in file order.)
    std::sort(result.begin(), result.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    return result;
}

void PluginProperties::markAllUsed() {
    for (PluginParameter& parameter : parameters_) parameter.used = true;
    for (NestedPlugin& nested : nested_) nested.used = true;
}

void PluginProperties::reportUnused() {
    for (const PluginParameter& parameter : parameters_) {
        if (!parameter.used)
            context_.warn(describe(parameter) + " is not supported by this renderer (ignored)");
    }
    for (const NestedPlugin& nested : nested_) {
        if (!nested.used)
            context_.warn(nested.node->location.str() + ": " + label() + ": nested <" +
                          nested.target->tag + " type=\"" + nested.target->attribute("type") +
                          "\"> is not used here (ignored)");
    }
}

}  // namespace pg::mitsuba
