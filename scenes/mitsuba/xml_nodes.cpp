#include "scenes/mitsuba/xml_nodes.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pugixml.hpp>

#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace fs = std::filesystem;

const std::string* XmlNode::findAttribute(std::string_view name) const {
    for (const auto& [key, value] : attributes)
        if (key == name) return &value;
    return nullptr;
}

std::string XmlNode::attribute(std::string_view name, const std::string& fallback) const {
    const std::string* value = findAttribute(name);
    return value ? *value : fallback;
}

const std::string& XmlNode::requireAttribute(std::string_view name) const {
    const std::string* value = findAttribute(name);
    if (!value)
        throw SceneError(describe() + ": missing attribute '" + std::string(name) + "'");
    return *value;
}

std::string XmlNode::describe() const {
    std::string text = location.str() + ": <" + tag;
    for (const char* key : {"type", "name", "id"})
        if (const std::string* value = findAttribute(key))
            text += std::string(" ") + key + "=\"" + *value + "\"";
    return text + ">";
}

namespace {

constexpr int kMaxIncludeDepth = 32;
constexpr int kMaxElementDepth = 256;  // real scenes nest < 10 deep; bounds the recursion

// Maps byte offsets of a buffer to 1-based line numbers.
class LineTable {
public:
    explicit LineTable(const std::string& text) {
        for (size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') newlineOffsets_.push_back(i);
    }
    int lineOf(ptrdiff_t offset) const {
        if (offset < 0) return 0;
        auto it = std::lower_bound(newlineOffsets_.begin(), newlineOffsets_.end(), size_t(offset));
        return int(it - newlineOffsets_.begin()) + 1;
    }
    int columnOf(ptrdiff_t offset) const {
        if (offset < 0) return 0;
        auto it = std::lower_bound(newlineOffsets_.begin(), newlineOffsets_.end(), size_t(offset));
        size_t lineStart = it == newlineOffsets_.begin() ? 0 : *(it - 1) + 1;
        return int(size_t(offset) - lineStart) + 1;
    }

private:
    std::vector<size_t> newlineOffsets_;
};

bool isIdentifierStart(char c) { return std::isalpha((unsigned char)c) || c == '_'; }
bool isIdentifierChar(char c) { return std::isalnum((unsigned char)c) || c == '_'; }

class Parser {
public:
    Parser(const ParameterMap& overrides, std::string mainPath)
        : parameters_(overrides), mainPath_(std::move(mainPath)) {
        for (const auto& [name, value] : overrides) unusedOverrides_.insert(name);
    }

    XmlDocument run(const std::string& text, const std::string& path) {
        XmlDocument document;
        document.mainPath = mainPath_;
        std::vector<XmlNode> top = parseFileText(text, path, /*depth=*/0);
        document.searchPaths = searchPaths_;
        document.includedFiles = includedFiles_;
        if (top.size() != 1 || top[0].tag != "scene") {
            SourceLocation where{path, top.empty() ? 1 : top[0].location.line};
            throw SceneError(where.str() + ": the root element must be <scene>, found <" +
                             (top.empty() ? std::string("nothing") : top[0].tag) + ">");
        }
        document.root = std::move(top[0]);
        document.version = document.root.attribute("version");
        if (document.version.empty()) {
            document.warnings.push_back(document.root.location.str() +
                                        ": <scene> has no version attribute; assuming 3.0.0");
        } else {
            int major = 0;
            if (std::sscanf(document.version.c_str(), "%d", &major) != 1 || major < 0)
                throw SceneError(document.root.location.str() + ": <scene version=\"" +
                                 document.version + "\">: not a version number");
            document.majorVersion = major;
        }
        for (const std::string& name : unusedOverrides_)
            document.warnings.push_back("parameter -D " + name +
                                        " is not referenced by the scene (ignored)");
        return document;
    }

    std::vector<XmlNode> parseFileText(const std::string& text, const std::string& path,
                                       int depth) {
        pugi::xml_document xml;
        pugi::xml_parse_result result =
            xml.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
        LineTable lines(text);
        if (!result) {
            throw SceneError(path + ":" + std::to_string(lines.lineOf(result.offset)) + ":" +
                             std::to_string(lines.columnOf(result.offset)) +
                             ": malformed XML: " + result.description());
        }
        FileContext context{path, &lines};
        // <default> elements of this file's root apply to the whole file (collected first so
        // that their position in the file does not matter).
        for (pugi::xml_node root : xml.children()) {
            if (root.type() != pugi::node_element) continue;
            for (pugi::xml_node child : root.children())
                if (child.type() == pugi::node_element && std::string_view(child.name()) == "default")
                    applyDefault(child, context);
        }
        std::vector<XmlNode> nodes;
        for (pugi::xml_node root : xml.children())
            if (root.type() == pugi::node_element) convert(root, context, depth, 0, nodes);
        return nodes;
    }

private:
    struct FileContext {
        std::string path;
        const LineTable* lines;
    };

    SourceLocation locate(const pugi::xml_node& node, const FileContext& context) const {
        return SourceLocation{context.path, context.lines->lineOf(node.offset_debug())};
    }

    std::string substitute(const std::string& value, const SourceLocation& where,
                           const std::string& attributeName) {
        if (value.find('$') == std::string::npos) return value;
        std::string out;
        for (size_t i = 0; i < value.size();) {
            if (value[i] != '$' || i + 1 >= value.size() || !isIdentifierStart(value[i + 1])) {
                out += value[i++];
                continue;
            }
            size_t end = i + 1;
            while (end < value.size() && isIdentifierChar(value[end])) ++end;
            std::string name = value.substr(i + 1, end - i - 1);
            auto it = parameters_.find(name);
            if (it == parameters_.end())
                throw SceneError(where.str() + ": attribute " + attributeName + "=\"" + value +
                                 "\" uses undefined parameter $" + name +
                                 " (declare it with <default name=\"" + name +
                                 "\" value=...> or pass -D " + name + "=...)");
            unusedOverrides_.erase(name);
            out += it->second;
            i = end;
        }
        return out;
    }

    void applyDefault(const pugi::xml_node& node, const FileContext& context) {
        SourceLocation where = locate(node, context);
        pugi::xml_attribute name = node.attribute("name");
        pugi::xml_attribute value = node.attribute("value");
        if (!name || !value || std::string_view(name.value()).empty())
            throw SceneError(where.str() + ": <default> needs both 'name' and 'value' attributes");
        // -D overrides and earlier defaults win.
        if (parameters_.count(name.value())) return;
        parameters_[name.value()] = substitute(value.value(), where, "value");
    }

    void convert(const pugi::xml_node& node, const FileContext& context, int depth,
                 int elementDepth, std::vector<XmlNode>& out) {
        SourceLocation where = locate(node, context);
        if (elementDepth > kMaxElementDepth)
            throw SceneError(where.str() + ": elements nested deeper than " +
                             std::to_string(kMaxElementDepth) + " levels");
        std::string tag = node.name();
        if (tag == "default") return;  // already applied
        XmlNode converted;
        converted.tag = tag;
        converted.location = where;
        for (pugi::xml_attribute attribute : node.attributes()) {
            converted.attributes.emplace_back(
                attribute.name(), substitute(attribute.value(), where, attribute.name()));
        }
        if (tag == "include") {
            spliceInclude(converted, depth, out);
            return;
        }
        if (tag == "path") {
            addSearchPath(converted);
            return;
        }
        for (pugi::xml_node child : node.children())
            if (child.type() == pugi::node_element)
                convert(child, context, depth, elementDepth + 1, converted.children);
        out.push_back(std::move(converted));
    }

    // Mitsuba 3's <path value="folder"/>: a folder the file resolver searches, relative to the
    // file that has the element.
    void addSearchPath(const XmlNode& node) {
        const std::string& value = node.requireAttribute("value");
        if (value.empty()) throw SceneError(node.location.str() + ": <path value=\"\">: empty folder");
        fs::path folder(value);
        if (!folder.is_absolute()) folder = fs::path(node.location.file).parent_path() / folder;
        folder = folder.lexically_normal();
        std::error_code error;
        if (!fs::is_directory(folder, error))
            throw SceneError(node.location.str() + ": <path value=\"" + value + "\">: '" +
                             folder.string() + "' is not a folder");
        searchPaths_.insert(searchPaths_.begin(), folder.string());
    }

    void spliceInclude(const XmlNode& include, int depth, std::vector<XmlNode>& out) {
        const std::string& fileName = include.requireAttribute("filename");
        std::string path =
            resolveScenePath(fileName, include.location, mainPath_, "include", searchPaths_);
        std::string canonical = fs::weakly_canonical(path).string();
        if (std::find(includeStack_.begin(), includeStack_.end(), canonical) != includeStack_.end()) {
            std::string chain;
            for (const std::string& file : includeStack_) chain += file + " -> ";
            throw SceneError(include.location.str() + ": <include filename=\"" + fileName +
                             "\">: include cycle: " + chain + canonical);
        }
        if (depth >= kMaxIncludeDepth)
            throw SceneError(include.location.str() + ": includes nested deeper than " +
                             std::to_string(kMaxIncludeDepth));
        std::ifstream stream(path, std::ios::binary);
        if (!stream)
            throw SceneError(include.location.str() + ": <include>: cannot read '" + path + "'");
        std::stringstream buffer;
        buffer << stream.rdbuf();
        includeStack_.push_back(canonical);
        includedFiles_.push_back(path);
        std::vector<XmlNode> included = parseFileText(buffer.str(), path, depth + 1);
        includeStack_.pop_back();
        for (XmlNode& node : included) {
            if (node.tag == "scene") {
                for (XmlNode& child : node.children) out.push_back(std::move(child));
            } else {
                out.push_back(std::move(node));
            }
        }
    }

public:
    void pushIncludeRoot(const std::string& path) {
        includeStack_.push_back(fs::weakly_canonical(path).string());
    }

private:
    ParameterMap parameters_;
    std::set<std::string> unusedOverrides_;
    std::string mainPath_;
    std::vector<std::string> includeStack_;
    std::vector<std::string> searchPaths_;  // <path> folders, the most recent first
    std::vector<std::string> includedFiles_;  // XmlDocument::includedFiles
};

}  // namespace

std::string resolveScenePath(const std::string& fileName, const SourceLocation& mentionedAt,
                             const std::string& mainPath, const std::string& what,
                             const std::vector<std::string>& searchPaths) {
    if (fileName.empty())
        throw SceneError(mentionedAt.str() + ": " + what + ": empty file name");
    fs::path name(fileName);
    if (name.is_absolute()) {
        if (fs::exists(name)) return name.string();
        throw SceneError(mentionedAt.str() + ": " + what + ": file '" + fileName +
                         "' does not exist");
    }
    std::vector<fs::path> candidates;
    candidates.push_back(fs::path(mentionedAt.file).parent_path() / name);
    for (const std::string& folder : searchPaths) candidates.push_back(fs::path(folder) / name);
    fs::path fromMain = fs::path(mainPath).parent_path() / name;
    if (std::find(candidates.begin(), candidates.end(), fromMain) == candidates.end())
        candidates.push_back(fromMain);
    for (const fs::path& candidate : candidates) {
        std::error_code error;
        if (fs::exists(candidate, error)) return candidate.lexically_normal().string();
    }
    std::string tried;
    for (const fs::path& candidate : candidates)
        tried += (tried.empty() ? "" : ", ") + candidate.string();
    throw SceneError(mentionedAt.str() + ": " + what + ": file '" + fileName +
                     "' not found (tried " + tried + ")");
}

XmlDocument parseXmlFile(const std::string& path, const ParameterMap& overrides) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) throw SceneError(path + ": cannot open scene file");
    std::stringstream buffer;
    buffer << stream.rdbuf();
    if (stream.bad()) throw SceneError(path + ": error while reading scene file");
    Parser parser(overrides, path);
    parser.pushIncludeRoot(path);
    return parser.run(buffer.str(), path);
}

XmlDocument parseXmlString(const std::string& xml, const std::string& virtualPath,
                           const ParameterMap& overrides) {
    Parser parser(overrides, virtualPath);
    return parser.run(xml, virtualPath);
}

}  // namespace pg::mitsuba
