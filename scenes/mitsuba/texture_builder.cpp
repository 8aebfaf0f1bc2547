#include "scenes/mitsuba/texture_builder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "scenes/mitsuba/spectrum_to_rgb.h"
#include "scenes/mitsuba/value_parsing.h"
#include "scenes/mitsuba/xml_nodes.h"
#include "scenes/scene_error.h"

namespace pg::mitsuba {
namespace {

std::string trim(const std::string& text) {
    size_t begin = text.find_first_not_of(" \t\r\n");
    size_t end = text.find_last_not_of(" \t\r\n");
    return begin == std::string::npos ? std::string() : text.substr(begin, end - begin + 1);
}

Rgb parseRgbTriple(const XmlNode& element, const std::string& what) {
    const std::string& text = element.requireAttribute("value");
    std::vector<float> numbers = parseFloatList(text, element.location, what);
    if (numbers.size() == 1) return Rgb(numbers[0]);
    if (numbers.size() != 3)
        throw SceneError(element.location.str() + ": " + what + ": expected 1 or 3 numbers in '" +
                         text + "', found " + std::to_string(numbers.size()));
    return Rgb(numbers[0], numbers[1], numbers[2]);
}

Rgb parseHexColor(const std::string& text, const XmlNode& element, const std::string& what) {
    std::string digits = trim(text).substr(1);
    if (digits.size() != 6 || !std::all_of(digits.begin(), digits.end(),
                                           [](char c) { return std::isxdigit((unsigned char)c); }))
        throw SceneError(element.location.str() + ": " + what + ": '" + text +
                         "' is not a #rrggbb colour");
    Rgb color;
    for (int i = 0; i < 3; ++i)
        color[i] = float(std::stoi(digits.substr(size_t(2 * i), 2), nullptr, 16)) / 255.0f;
    return color;
}

// A spectrum file as Mitsuba 0.6 (.spd) and 3 read them: one "wavelength value" pair per line
// (nm, any whitespace between), '#' starts a comment, blank lines are skipped. Throws
// SceneError naming the file and line of anything else.
void readSpectrumFile(const std::string& path, std::vector<float>* wavelengths,
                      std::vector<float>* values) {
    std::ifstream stream(path);
    if (!stream) throw SceneError(path + ": cannot read the spectrum file");
    std::string line;
    int lineNumber = 0;
    while (std::getline(stream, line)) {
        ++lineNumber;
        const size_t comment = line.find('#');
        if (comment != std::string::npos) line.erase(comment);
        const std::string text = trim(line);
        if (text.empty()) continue;
        std::istringstream fields(text);
        std::string wavelength, value, extra;
        fields >> wavelength >> value;
        const SourceLocation where{path, lineNumber};
        if (value.empty() || (fields >> extra))
            throw SceneError(where.str() + ": expected 'wavelength value', found '" + text + "'");
        wavelengths->push_back(parseFiniteFloat(wavelength, where, "spectrum file wavelength"));
        values->push_back(parseFiniteFloat(value, where, "spectrum file value"));
    }
}

// How the conversion treats this spectrum (spectrum_to_rgb.h). Mitsuba 3 decides by the
// parameter's name and whether it sits directly in an emitter (is_unbounded_spectrum and
// within_emitter in src/core/xml.cpp); here every unbounded colour that is not one of its named
// coefficients is an emitter's.
SpectrumRole spectrumRole(const XmlNode& element, bool bounded) {
    if (bounded) return SpectrumRole::Reflectance;
    const std::string name = element.attribute("name");
    if (name == "eta" || name == "k" || name == "int_ior" || name == "ext_ior" || name == "sigma_t")
        return SpectrumRole::UnboundedCoefficient;
    return SpectrumRole::Emission;
}

SpectrumDialect spectrumDialect(const BuildContext& context) {
    return context.isLegacyDialect() ? SpectrumDialect::Mitsuba06 : SpectrumDialect::Mitsuba3;
}

Rgb parseSpectrum(const XmlNode& element, const std::string& what, bool bounded,
                  BuildContext& context) {
    std::vector<float> wavelengths, values;
    if (const std::string* fileName = element.findAttribute("filename")) {
        const std::string path =
            resolveScenePath(*fileName, element.location, context.document.mainPath,
                             what + ": <spectrum filename>", context.document.searchPaths);
        readSpectrumFile(path, &wavelengths, &values);
        context.scene.sourceFiles.push_back(path);
    } else if (const std::string* list = element.findAttribute("wavelengths")) {
        wavelengths = parseFloatList(*list, element.location, what + " wavelengths");
        values = parseFloatList(element.requireAttribute("values"), element.location,
                                what + " values");
        if (wavelengths.size() != values.size())
            throw SceneError(element.location.str() + ": " + what + ": " +
                             std::to_string(wavelengths.size()) + " wavelengths but " +
                             std::to_string(values.size()) + " values");
    } else {
        const std::string& text = element.requireAttribute("value");
        if (text.find(':') == std::string::npos) {
            return uniformSpectrumToLinearSrgb(parseFiniteFloat(text, element.location, what),
                                               spectrumRole(element, bounded),
                                               spectrumDialect(context));
        }
        size_t start = 0;
        while (start <= text.size()) {
            size_t comma = text.find(',', start);
            std::string token = trim(text.substr(start, comma == std::string::npos ? std::string::npos
                                                                                 : comma - start));
            start = comma == std::string::npos ? text.size() + 1 : comma + 1;
            if (token.empty()) continue;
            size_t colon = token.find(':');
            if (colon == std::string::npos)
                throw SceneError(element.location.str() + ": " + what + ": '" + token +
                                 "' is not a wavelength:value pair");
            wavelengths.push_back(parseFiniteFloat(token.substr(0, colon), element.location,
                                                   what + " wavelength"));
            values.push_back(parseFiniteFloat(token.substr(colon + 1), element.location,
                                              what + " value"));
        }
    }
    if (wavelengths.empty())
        throw SceneError(element.location.str() + ": " + what + ": empty spectrum");
    for (size_t i = 0; i < wavelengths.size(); ++i) {
        if (wavelengths[i] <= 0.0f || (i > 0 && wavelengths[i] <= wavelengths[i - 1]))
            throw SceneError(element.location.str() + ": " + what +
                             ": wavelengths must be positive and strictly increasing (" +
                             std::to_string(wavelengths[i]) + " nm)");
    }
    Rgb rgb = sampledSpectrumToLinearSrgb(wavelengths, values, spectrumRole(element, bounded),
                                          spectrumDialect(context));
    // Both Mitsubas clamp negative components (Mitsuba 0.6's clampNegative, Mitsuba 3's
    // spectrum_list_to_srgb); Mitsuba 3 clamps a reflectance to [0, 1] too. (Mitsuba 0.6 leaves a
    // reflectance above 1 alone; it is clamped here as well, the renderer's reflectances being <= 1.)
    const Rgb clamped = bounded ? glm::clamp(rgb, Rgb(0.0f), Rgb(1.0f)) : glm::max(rgb, Rgb(0.0f));
    if (clamped != rgb) {
        context.warn(element.location.str() + ": " + what + ": the spectrum converts to RGB outside " +
                     (bounded ? "[0, 1]" : "[0, inf)") + "; clamped (as Mitsuba does)");
        rgb = clamped;
    }
    return rgb;
}

// Mitsuba 0.6's <blackbody temperature="5000K" scale="2"/> (the temperature in kelvin, with or
// without the unit; scale defaults to 1): Planck's spectrum in W / (m^2 sr nm) times the scale,
// converted to RGB. A reflectance (bounded) outside [0, 1] is clamped with a warning, as spectra are.
Rgb parseBlackBody(const XmlNode& element, const std::string& what, bool bounded,
                   BuildContext& context) {
    std::string temperature = trim(element.requireAttribute("temperature"));
    if (!temperature.empty() && (temperature.back() == 'K' || temperature.back() == 'k'))
        temperature = trim(temperature.substr(0, temperature.size() - 1));
    const float kelvin = parseFiniteFloat(temperature, element.location, what + " temperature");
    if (!(kelvin > 0.0f))
        throw SceneError(element.location.str() + ": " + what + ": temperature must be positive, got " +
                         element.requireAttribute("temperature"));
    float scale = 1.0f;
    if (const std::string* scaleText = element.findAttribute("scale"))
        scale = parseFiniteFloat(*scaleText, element.location, what + " scale");
    // Mitsuba 0.6 clamps the converted black body to >= 0 before applying the scale.
    Rgb rgb = glm::max(blackBodyToLinearSrgb(kelvin), Rgb(0.0f)) * scale;
    if (!std::isfinite(rgb.r) || !std::isfinite(rgb.g) || !std::isfinite(rgb.b))
        throw SceneError(element.location.str() + ": " + what + ": black body at " + temperature +
                         " K times " + std::to_string(scale) + " is not a finite colour");
    if (bounded) {
        const Rgb clamped = glm::clamp(rgb, Rgb(0.0f), Rgb(1.0f));
        if (clamped != rgb) {
            context.warn(element.location.str() + ": " + what +
                         ": the black body converts to RGB outside [0, 1]; clamped (as Mitsuba does)");
            rgb = clamped;
        }
    }
    return rgb;
}

// Mitsuba's to_uv is a 4x4 transform applied to (u, v, 0, 1): keep rows and columns 0, 1, 3.
glm::mat3 uvTransformFrom4x4(const glm::mat4& m) {
    glm::mat3 uv(1.0f);
    const int index[3] = {0, 1, 3};
    for (int column = 0; column < 3; ++column)
        for (int row = 0; row < 3; ++row) uv[column][row] = m[index[column]][index[row]];
    uv[0][2] = 0.0f;
    uv[1][2] = 0.0f;
    uv[2][2] = 1.0f;
    return uv;
}

glm::mat3 readUvTransform(PluginProperties& plugin) {
    // 0.6 dialect: uscale/vscale/uoffset/voffset (uvscale scales both).
    float uvScale = plugin.getFloat("uvscale", 1.0f);
    glm::mat3 scaleOffset(1.0f);
    scaleOffset[0][0] = plugin.getFloat("uscale", 1.0f) * uvScale;
    scaleOffset[1][1] = plugin.getFloat("vscale", 1.0f) * uvScale;
    scaleOffset[2][0] = plugin.getFloat("uoffset", 0.0f);
    scaleOffset[2][1] = plugin.getFloat("voffset", 0.0f);
    return uvTransformFrom4x4(plugin.getTransform("to_uv")) * scaleOffset;
}

TextureId buildBitmap(BuildContext& context, PluginProperties& plugin) {
    Texture texture;
    texture.source = plugin.node().location;
    PluginParameter* file = plugin.find("filename");
    if (!file) plugin.fail("missing parameter 'filename'");
    std::string fileName = plugin.getString("filename", "");
    std::string path = resolveScenePath(fileName, file->node->location, context.document.mainPath,
                                        plugin.label() + ": parameter 'filename'",
                                        context.document.searchPaths);
    bool raw = plugin.getBoolean("raw", false);
    if (auto gamma = plugin.findFloat("gamma")) {  // 0.6: gamma 1 means linear data
        if (*gamma == 1.0f) raw = true;
        else if (*gamma != -1.0f && *gamma != 2.2f)
            context.warn(plugin.where() + ": gamma " + std::to_string(*gamma) +
                         " is not supported; using the sRGB curve");
    }
    std::string filter = plugin.getString("filter_type", "bilinear");
    if (filter == "bilinear") texture.filter = TextureFilter::Bilinear;
    else if (filter == "nearest") texture.filter = TextureFilter::Nearest;
    else if (filter == "ewa" || filter == "trilinear") {
        context.warn(plugin.where() + ": filter_type '" + filter +
                     "' is not supported; using bilinear filtering");
        texture.filter = TextureFilter::Bilinear;
    } else {
        plugin.fail(*plugin.find("filter_type"), "unknown value '" + filter +
                                                     "' (expected bilinear or nearest)");
    }
    std::string wrap = plugin.getString("wrap_mode", "repeat");
    if (wrap == "repeat") texture.wrap = TextureWrap::Repeat;
    else if (wrap == "mirror") texture.wrap = TextureWrap::Mirror;
    else if (wrap == "clamp") texture.wrap = TextureWrap::Clamp;
    else plugin.fail(*plugin.find("wrap_mode"), "unknown value '" + wrap +
                                                   "' (expected repeat, mirror or clamp)");
    texture.uvTransform = readUvTransform(plugin);
    texture.type = TextureType::Bitmap;
    texture.image = context.loadImage(path, !raw, plugin.where());
    return context.scene.addTexture(texture);
}

TextureId buildCheckerboard(BuildContext& context, PluginProperties& plugin) {
    Texture texture;
    texture.type = TextureType::Checkerboard;
    texture.source = plugin.node().location;
    texture.color0 = getColorParameter(context, plugin, "color0", Rgb(0.4f), true);
    texture.color1 = getColorParameter(context, plugin, "color1", Rgb(0.2f), true);
    texture.uvTransform = readUvTransform(plugin);
    return context.scene.addTexture(texture);
}

}  // namespace

Rgb parseColorElement(const XmlNode& element, const std::string& what, bool bounded,
                      BuildContext& context) {
    if (element.tag == "rgb" || element.tag == "color") {
        const std::string& text = element.requireAttribute("value");
        if (!trim(text).empty() && trim(text)[0] == '#')
            return srgbToLinear(parseHexColor(text, element, what));
        return parseRgbTriple(element, what);
    }
    if (element.tag == "srgb") {
        const std::string& text = element.requireAttribute("value");
        Rgb encoded = (!trim(text).empty() && trim(text)[0] == '#')
                          ? parseHexColor(text, element, what)
                          : parseRgbTriple(element, what);
        return srgbToLinear(encoded);
    }
    if (element.tag == "spectrum") return parseSpectrum(element, what, bounded, context);
    if (element.tag == "blackbody") return parseBlackBody(element, what, bounded, context);
    if (element.tag == "float" || element.tag == "integer")
        return Rgb(parseFiniteFloat(element.requireAttribute("value"), element.location, what));
    throw SceneError(element.location.str() + ": " + what + ": expected a colour (<rgb>, <srgb>, "
                     "<spectrum>, <blackbody>, <float>), found <" + element.tag + ">");
}

TextureId buildColorParameter(BuildContext& context, PluginProperties& plugin,
                              const std::string& name, Rgb fallback, bool bounded) {
    PluginParameter* parameter = plugin.find(name);
    if (!parameter) return context.scene.addConstantTexture(fallback);
    if (parameter->value->tag == "texture") return buildTexture(context, *parameter->value);
    Texture constant;
    constant.type = TextureType::Constant;
    constant.value = parseColorElement(*parameter->value, plugin.label() + ": parameter '" + name + "'",
                                       bounded, context);
    constant.source = parameter->node->location;
    return context.scene.addTexture(constant);
}

Rgb getColorParameter(BuildContext& context, PluginProperties& plugin, const std::string& name,
                      Rgb fallback, bool bounded) {
    PluginParameter* parameter = plugin.find(name);
    if (!parameter) return fallback;
    if (parameter->value->tag == "texture")
        plugin.fail(*parameter, "a texture is not supported here; give a constant colour");
    return parseColorElement(*parameter->value, plugin.label() + ": parameter '" + name + "'",
                             bounded, context);
}

// Mitsuba 3's mesh_attribute: the named attribute of the mesh a lookup lands on, times `scale`.
// Which meshes have it is checked once the scene is built (bindMeshAttributes).
TextureId buildMeshAttribute(BuildContext& context, PluginProperties& plugin) {
    Texture texture;
    texture.type = TextureType::MeshAttribute;
    texture.source = plugin.node().location;
    if (!plugin.find("name"))
        plugin.fail("needs <string name=\"name\" value=\"vertex_...\"/> (or \"face_...\"): the "
                    "mesh attribute to read");
    texture.attributeName = plugin.getString("name", "");
    if (texture.attributeName.rfind("vertex_", 0) != 0 && texture.attributeName.rfind("face_", 0) != 0)
        plugin.fail(*plugin.find("name"), "the attribute name must start with \"vertex_\" or "
                    "\"face_\" (was \"" + texture.attributeName + "\")");
    texture.attributeScale = plugin.getFloat("scale", 1.0f);
    if (!std::isfinite(texture.attributeScale))
        plugin.fail(*plugin.find("scale"), "must be finite");
    return context.scene.addTexture(texture);
}

TextureId buildTexture(BuildContext& context, const XmlNode& element) {
    if (auto it = context.texturesByNode.find(&element); it != context.texturesByNode.end())
        return it->second;
    PluginProperties plugin(element, context);
    TextureId id = kNone;
    if (plugin.type() == "bitmap") id = buildBitmap(context, plugin);
    else if (plugin.type() == "checkerboard") id = buildCheckerboard(context, plugin);
    else if (plugin.type() == "mesh_attribute") id = buildMeshAttribute(context, plugin);
    else
        plugin.fail("unsupported texture type (supported: bitmap, checkerboard, mesh_attribute)");
    plugin.reportUnused();
    context.texturesByNode.emplace(&element, id);
    return id;
}

}  // namespace pg::mitsuba
