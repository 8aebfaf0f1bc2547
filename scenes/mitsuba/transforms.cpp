#include "scenes/mitsuba/transforms.h"

#include <cmath>

#include "scenes/mitsuba/value_parsing.h"
#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

std::string context(const XmlNode& op, const std::string& attribute) {
    return "<transform>: <" + op.tag + "> attribute '" + attribute + "'";
}

// value="x, y, z" or separate x/y/z attributes with a per-operation default for missing ones.
glm::vec3 readTriple(const XmlNode& op, float missingComponent) {
    if (const std::string* value = op.findAttribute("value")) {
        std::vector<float> numbers = parseFloatList(*value, op.location, context(op, "value"));
        if (numbers.size() == 1) return glm::vec3(numbers[0]);
        if (numbers.size() != 3)
            throw SceneError(op.location.str() + ": " + context(op, "value") +
                             ": expected 1 or 3 numbers, found " + std::to_string(numbers.size()));
        return glm::vec3(numbers[0], numbers[1], numbers[2]);
    }
    glm::vec3 result(missingComponent);
    const char* names[3] = {"x", "y", "z"};
    bool any = false;
    for (int i = 0; i < 3; ++i) {
        if (const std::string* text = op.findAttribute(names[i])) {
            result[i] = parseFiniteFloat(*text, op.location, context(op, names[i]));
            any = true;
        }
    }
    if (!any)
        throw SceneError(op.location.str() + ": <transform>: <" + op.tag +
                         "> needs a 'value' or x/y/z attributes");
    return result;
}

glm::vec3 readPoint(const XmlNode& op, const char* attribute) {
    const std::string& text = op.requireAttribute(attribute);
    std::vector<float> numbers = parseFloatList(text, op.location, context(op, attribute));
    if (numbers.size() != 3)
        throw SceneError(op.location.str() + ": " + context(op, attribute) +
                         ": expected 3 numbers, found " + std::to_string(numbers.size()));
    return glm::vec3(numbers[0], numbers[1], numbers[2]);
}

void checkAttributes(const XmlNode& op, std::initializer_list<const char*> allowed) {
    for (const auto& [key, value] : op.attributes) {
        bool known = false;
        for (const char* name : allowed) known = known || key == name;
        if (!known)
            throw SceneError(op.location.str() + ": <transform>: <" + op.tag +
                             "> has unknown attribute '" + key + "'");
    }
}

glm::mat4 parseOperation(const XmlNode& op) {
    if (op.tag == "translate") {
        checkAttributes(op, {"value", "x", "y", "z"});
        glm::mat4 m(1.0f);
        m[3] = glm::vec4(readTriple(op, 0.0f), 1.0f);
        return m;
    }
    if (op.tag == "scale") {
        checkAttributes(op, {"value", "x", "y", "z"});
        glm::vec3 s = readTriple(op, 1.0f);
        glm::mat4 m(1.0f);
        m[0][0] = s.x;
        m[1][1] = s.y;
        m[2][2] = s.z;
        return m;
    }
    if (op.tag == "rotate") {
        checkAttributes(op, {"value", "x", "y", "z", "angle"});
        glm::vec3 axis = readTriple(op, 0.0f);
        float angle = parseFiniteFloat(op.requireAttribute("angle"), op.location,
                                       context(op, "angle"));
        if (glm::dot(axis, axis) == 0.0f)
            throw SceneError(op.location.str() + ": <transform>: <rotate> axis is zero");
        return rotationMatrix(axis, angle);
    }
    if (op.tag == "matrix") {
        checkAttributes(op, {"value"});
        std::vector<float> v =
            parseFloatList(op.requireAttribute("value"), op.location, context(op, "value"));
        glm::mat4 m(1.0f);
        if (v.size() == 16) {
            for (int row = 0; row < 4; ++row)
                for (int column = 0; column < 4; ++column) m[column][row] = v[size_t(row * 4 + column)];
        } else if (v.size() == 9) {
            for (int row = 0; row < 3; ++row)
                for (int column = 0; column < 3; ++column) m[column][row] = v[size_t(row * 3 + column)];
        } else {
            throw SceneError(op.location.str() + ": " + context(op, "value") +
                             ": expected 16 (or 9) numbers in row-major order, found " +
                             std::to_string(v.size()));
        }
        return m;
    }
    // (Mitsuba's schema accepts the camel-case spelling too.)
    if (op.tag == "lookat" || op.tag == "lookAt") {
        checkAttributes(op, {"origin", "target", "up"});
        glm::vec3 origin = readPoint(op, "origin");
        glm::vec3 target = readPoint(op, "target");
        glm::vec3 up = op.findAttribute("up") ? readPoint(op, "up") : glm::vec3(0, 1, 0);
        glm::mat4 m;
        if (!lookAtMatrix(origin, target, up, &m))
            throw SceneError(op.location.str() +
                             ": <transform>: <lookat>: degenerate frame (origin equals target, "
                             "or 'up' is parallel to the viewing direction)");
        return m;
    }
    throw SceneError(op.location.str() + ": <transform>: unknown operation <" + op.tag +
                     "> (expected translate, rotate, scale, matrix or lookat)");
}

}  // namespace

bool lookAtMatrix(glm::vec3 origin, glm::vec3 target, glm::vec3 up, glm::mat4* out) {
    glm::vec3 toTarget = target - origin;
    float distance = glm::length(toTarget);
    if (!(distance > 0.0f) || !std::isfinite(distance)) return false;
    glm::vec3 dir = toTarget / distance;
    glm::vec3 leftUnnormalised = glm::cross(up, dir);
    float leftLength = glm::length(leftUnnormalised);
    if (!(leftLength > 1e-6f * std::max(glm::length(up), 1e-30f))) return false;
    glm::vec3 left = leftUnnormalised / leftLength;
    glm::vec3 newUp = glm::cross(dir, left);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(left, 0.0f);
    m[1] = glm::vec4(newUp, 0.0f);
    m[2] = glm::vec4(dir, 0.0f);
    m[3] = glm::vec4(origin, 1.0f);
    *out = m;
    return true;
}

glm::mat4 rotationMatrix(glm::vec3 axis, float angleDegrees) {
    glm::vec3 a = glm::normalize(axis);
    double radians = double(angleDegrees) * 3.14159265358979323846 / 180.0;
    float s = float(std::sin(radians)), c = float(std::cos(radians));
    float t = 1.0f - c;
    glm::mat4 m(1.0f);
    // Rodrigues' rotation formula, written by columns (glm is column-major).
    m[0] = glm::vec4(t * a.x * a.x + c, t * a.x * a.y + s * a.z, t * a.x * a.z - s * a.y, 0);
    m[1] = glm::vec4(t * a.x * a.y - s * a.z, t * a.y * a.y + c, t * a.y * a.z + s * a.x, 0);
    m[2] = glm::vec4(t * a.x * a.z + s * a.y, t * a.y * a.z - s * a.x, t * a.z * a.z + c, 0);
    return m;
}

glm::mat4 parseTransform(const XmlNode& transform) {
    glm::mat4 m(1.0f);
    for (const XmlNode& op : transform.children) m = parseOperation(op) * m;
    return m;
}

}  // namespace pg::mitsuba
