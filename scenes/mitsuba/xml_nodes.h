// Stage 1 of loading a Mitsuba scene (STYLE.md 7): the XML text becomes a tree of XmlNodes that
// remember file and line. This stage resolves everything that is purely textual: <default>
// parameters, $name substitution (with -D overrides), and <include> (spliced in place, relative to
// the including file, with cycle detection). Nothing here knows what a bsdf or a shape is.
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scenes/scene.h"

namespace pg::mitsuba {

struct XmlNode {
    std::string tag;  // element name: "scene", "shape", "float", "ref", ...
    // Attributes in file order, values already $-substituted.
    std::vector<std::pair<std::string, std::string>> attributes;
    std::vector<XmlNode> children;  // element children only (comments, text dropped)
    SourceLocation location;        // file and 1-based line of the start tag

    // Returns the attribute's value, or nullptr when the node has no such attribute.
    const std::string* findAttribute(std::string_view name) const;
    // Returns the attribute's value, or `fallback` when absent.
    std::string attribute(std::string_view name, const std::string& fallback = "") const;
    // Returns the attribute's value; throws SceneError naming the node when absent.
    const std::string& requireAttribute(std::string_view name) const;
    // "file:line: <shape type=\"obj\">" style prefix for messages.
    std::string describe() const;
};

struct XmlDocument {
    XmlNode root;               // the <scene> element, includes spliced in
    std::string mainPath;       // the file the user asked for (or the virtual path)
    std::string version;        // <scene version="..."> ("" when missing)
    int majorVersion = 3;       // 0 for "0.6.0", 3 for "3.0.0"; 3 when missing
    std::vector<std::string> warnings;  // textual-stage warnings (unused -D, missing version)
    // Folders added by Mitsuba 3's <path value="..."/> (relative to the file that has the
    // element), the most recent first, as Mitsuba's file resolver prepends them.
    std::vector<std::string> searchPaths;
    // Every file an <include> spliced in, in the order read (their text is part of the scene).
    std::vector<std::string> includedFiles;
};

// Parameters for $name substitution: -D overrides (win) plus <default> values.
using ParameterMap = std::map<std::string, std::string>;

// Parses a scene file. `overrides` are the -D name=value parameters. Throws SceneError with
// file:line for malformed XML, an unreadable file, an undefined $name, a bad <default> or
// <include>, or an include cycle.
XmlDocument parseXmlFile(const std::string& path, const ParameterMap& overrides);

// Same for XML text; `virtualPath` names it in messages and anchors relative includes.
XmlDocument parseXmlString(const std::string& xml, const std::string& virtualPath,
                           const ParameterMap& overrides);

// Resolves a file name written in the scene: absolute paths as they are; relative ones against
// the directory of the file that mentions them first, then against the <path> search folders
// (most recent first), then against the main scene's directory (Mitsuba's file resolver knows
// the main scene's folder, so fragments may name meshes relative to it). Returns the first
// candidate that exists; throws SceneError listing the candidates when none does.
std::string resolveScenePath(const std::string& fileName, const SourceLocation& mentionedAt,
                             const std::string& mainPath, const std::string& what,
                             const std::vector<std::string>& searchPaths = {});

}  // namespace pg::mitsuba
