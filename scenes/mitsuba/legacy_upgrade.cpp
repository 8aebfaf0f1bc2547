#include "scenes/mitsuba/legacy_upgrade.h"

#include <cstdio>
#include <string>

#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

// "0.4.2" -> 402 (major * 10000 + minor * 100 + patch); -1 when not a version.
int versionNumber(const std::string& text) {
    int major = 0, minor = 0, patch = 0;
    const int read = std::sscanf(text.c_str(), "%d.%d.%d", &major, &minor, &patch);
    if (read < 1) return -1;
    return major * 10000 + minor * 100 + patch;
}

std::string* attributeOf(XmlNode& node, const std::string& name) {
    for (auto& [key, value] : node.attributes)
        if (key == name) return &value;
    return nullptr;
}

void setAttribute(XmlNode& node, const std::string& name, const std::string& value) {
    if (std::string* existing = attributeOf(node, name)) {
        *existing = value;
        return;
    }
    node.attributes.emplace_back(name, value);
}

bool hasType(const XmlNode& node, const char* type) { return node.attribute("type") == type; }

// Renames the child parameter called `from` (any tag) to `to`.
void renameParameter(XmlNode& plugin, const std::string& from, const std::string& to) {
    for (XmlNode& child : plugin.children) {
        if (std::string* name = attributeOf(child, "name"); name && *name == from) *name = to;
    }
}

XmlNode makeNode(const std::string& tag, const SourceLocation& where,
                 std::vector<std::pair<std::string, std::string>> attributes) {
    XmlNode node;
    node.tag = tag;
    node.location = where;
    node.attributes = std::move(attributes);
    return node;
}

// upgrade_0.3.0.xsl (pre-0.3.0 scenes).
void upgradeTo030(XmlNode& node) {
    // <lookAt ox=.. oy=.. oz=.. tx=.. ty=.. tz=.. [ux uy uz]/> -> <scale x="-1"/> <lookAt origin
    // target up/> (the first of the handedness fixes).
    for (size_t i = 0; i < node.children.size(); ++i) {
        XmlNode& child = node.children[i];
        if (child.tag != "lookAt" || !child.findAttribute("ox")) continue;
        auto triple = [&](const char* x, const char* y, const char* z) {
            return child.attribute(x) + ", " + child.attribute(y) + ", " + child.attribute(z);
        };
        XmlNode lookAt = makeNode("lookAt", child.location,
                                  {{"origin", triple("ox", "oy", "oz")},
                                   {"target", triple("tx", "ty", "tz")}});
        if (child.findAttribute("ux")) lookAt.attributes.emplace_back("up", triple("ux", "uy", "uz"));
        child = std::move(lookAt);
        node.children.insert(node.children.begin() + long(i),
                             makeNode("scale", node.children[i].location, {{"x", "-1"}}));
        ++i;
    }
    if (node.tag == "bsdf") {
        for (XmlNode& child : node.children) {
            const std::string name = child.attribute("name");
            if (name == "diffuseAmount" || name == "specularAmount")
                throw SceneError(child.location.str() + ": parameter '" + name +
                                 "' of a pre-0.3 scene: Mitsuba's upgrade turns it into a "
                                 "'scale' texture, which is not supported; scale the "
                                 "reflectance instead");
        }
        if (hasType(node, "lambertian")) setAttribute(node, "type", "diffuse");
        if (hasType(node, "ward")) {
            renameParameter(node, "alphaX", "alphaU");
            renameParameter(node, "alphaY", "alphaV");
        }
        if (hasType(node, "microfacet")) {
            setAttribute(node, "type", "roughplastic");
            renameParameter(node, "alphaB", "alpha");
        }
        if (hasType(node, "mirror")) {
            setAttribute(node, "type", "conductor");
            node.children.push_back(
                makeNode("string", node.location, {{"name", "material"}, {"value", "Cr"}}));
        }
        if (hasType(node, "roughmetal")) {
            setAttribute(node, "type", "roughconductor");
            renameParameter(node, "alphaB", "alpha");
            renameParameter(node, "ior", "eta");
        }
        if (hasType(node, "roughglass")) {
            setAttribute(node, "type", "roughdielectric");
            renameParameter(node, "alphaB", "alpha");
        }
        if (hasType(node, "composite")) setAttribute(node, "type", "mixturebsdf");
    }
    if (node.tag == "texture") {
        if (hasType(node, "exrtexture") || hasType(node, "ldrtexture")) setAttribute(node, "type", "bitmap");
        if (hasType(node, "checkerboard") || hasType(node, "gridtexture")) {
            renameParameter(node, "brightColor", "color0");
            renameParameter(node, "darkColor", "color1");
        }
    }
    if (node.tag == "shape") {
        if (hasType(node, "sphere")) renameParameter(node, "inverted", "flipNormals");
        if (hasType(node, "cylinder")) {
            // p1 -> p0 first, then p2 -> p1.
            renameParameter(node, "p1", "p0");
            renameParameter(node, "p2", "p1");
        }
        bool hasMaterial = false;
        for (const XmlNode& child : node.children)
            hasMaterial = hasMaterial || child.tag == "bsdf" || child.tag == "ref" || child.tag == "medium";
        if (!hasMaterial) node.children.push_back(makeNode("bsdf", node.location, {{"type", "diffuse"}}));
    }
    renameParameter(node, "sizeMultiplier", "densityMultiplier");
    for (XmlNode& child : node.children) upgradeTo030(child);
}

// upgrade_0.4.0.xsl (0.3.x scenes).
void upgradeTo040(XmlNode& node) {
    if (node.tag == "camera") {
        node.tag = "sensor";
        bool mapSmallerSide = true;
        for (size_t i = 0; i < node.children.size(); ++i) {
            if (node.children[i].attribute("name") != "mapSmallerSide") continue;
            mapSmallerSide = node.children[i].attribute("value") != "false";
            node.children.erase(node.children.begin() + long(i));
            break;
        }
        if (hasType(node, "perspective")) {
            node.children.insert(node.children.begin(),
                                 makeNode("string", node.location,
                                          {{"name", "fovAxis"},
                                           {"value", mapSmallerSide ? "smaller" : "larger"}}));
        }
        // The handedness fix: <scale x="-1"/> first in the camera's toWorld.
        for (XmlNode& child : node.children) {
            if (child.tag == "transform" && child.attribute("name") == "toWorld")
                child.children.insert(child.children.begin(),
                                      makeNode("scale", child.location, {{"x", "-1"}}));
        }
    }
    if (node.tag == "luminaire") {
        if (hasType(node, "area") || hasType(node, "constant")) renameParameter(node, "intensity", "radiance");
        if (hasType(node, "directional")) renameParameter(node, "intensity", "irradiance");
        node.tag = "emitter";
    }
    if (node.tag == "integrator") {
        renameParameter(node, "luminaireSamples", "emitterSamples");
        if (hasType(node, "errctrl")) setAttribute(node, "type", "adaptive");
    }
    if (node.tag == "sampler") renameParameter(node, "depth", "dimension");
    if (node.tag == "film") {
        if (hasType(node, "exrfilm")) setAttribute(node, "type", "hdrfilm");
        if (hasType(node, "pngfilm")) setAttribute(node, "type", "ldrfilm");
        for (XmlNode& child : node.children) {
            if (child.tag == "boolean" && child.attribute("name") == "alpha") {
                const bool alpha = child.attribute("value") == "true";
                child = makeNode("string", child.location,
                                 {{"name", "pixelFormat"}, {"value", alpha ? "rgba" : "rgb"}});
            }
        }
    }
    if (node.tag == "blackbody") {
        for (auto& [name, value] : node.attributes)
            if (name == "multiplier") name = "scale";
    }
    for (XmlNode& child : node.children) {
        if (child.tag != "float") continue;
        if (std::string* name = attributeOf(child, "name")) {
            if (*name == "focusDepth") *name = "focusDistance";
            else if (*name == "intensityScale" || *name == "densityMultiplier") *name = "scale";
        }
    }
    for (XmlNode& child : node.children) upgradeTo040(child);
}

// upgrade_0.5.0.xsl (0.4.x scenes).
void upgradeTo050(XmlNode& node) {
    if (node.tag == "bsdf" && hasType(node, "bump")) setAttribute(node, "type", "bumpmap");
    for (XmlNode& child : node.children) upgradeTo050(child);
}

}  // namespace

void upgradeLegacyScene(XmlDocument& document) {
    if (document.version.empty()) return;  // no version: read as 3.0.0
    const int version = versionNumber(document.version);
    if (version < 0 || version >= 500) return;
    std::string applied;
    if (version < 300) {
        upgradeTo030(document.root);
        applied += "0.3.0, ";
    }
    if (version < 400) {
        upgradeTo040(document.root);
        applied += "0.4.0, ";
    }
    upgradeTo050(document.root);
    applied += "0.5.0";
    document.warnings.push_back(document.root.location.str() + ": <scene version=\"" +
                                document.version + "\">: upgraded as Mitsuba's stylesheets do (" +
                                applied + ")");
}

}  // namespace pg::mitsuba
