// The instancing test scene of the CPU and Vulkan render tests (tests/render/
// instances_render_test.cpp, tests/vulkan/vulkan_backend_test.cpp): the same Mitsuba 3 XML with
// a shapegroup instanced at three placements (and optionally a mirroring fourth), or with its
// shapes written out there.
#pragma once

#include <iterator>
#include <string>
#include <vector>

namespace pg::test {

// Three placements: a rotation with a uniform scale, a non-uniform scale, a rotation about a
// tilted axis (none mirrors: a mirroring instance keeps its geometric normal, which a shape
// written with that to_world does not).
inline const char* const kPlacements[] = {
    "<rotate z=\"1\" angle=\"30\"/><scale value=\"0.7\"/><translate x=\"-1.2\" y=\"0.3\"/>",
    "<scale x=\"0.5\" y=\"1.3\" z=\"0.8\"/><translate x=\"1.1\" y=\"-0.2\" z=\"0.1\"/>",
    "<rotate x=\"0.3\" y=\"1\" z=\"0.2\" angle=\"-50\"/><translate y=\"1.2\" z=\"0.4\"/>",
};

// The group's shapes, each with a to_world of its own followed by `placement` (the transforms
// of an instance's to_world, or nothing): a cube, a sphere placed by center and radius (which
// Mitsuba applies before to_world) and a cylinder moved beside the cube; `cylinderInterior`:
// markup for the cylinder's interior medium, if any.
inline std::string groupShapes(const std::string& placement,
                               const std::string& cylinderInterior = "") {
    auto toWorld = [&](const std::string& own) {
        return "<transform name=\"to_world\">" + own + placement + "</transform>";
    };
    return "<shape type=\"cube\"><ref id=\"plastic\"/>" + toWorld("") +
           "</shape>\n"
           "<shape type=\"sphere\"><point name=\"center\" x=\"0.2\" y=\"0\" z=\"1.4\"/>"
           "<float name=\"radius\" value=\"0.45\"/><ref id=\"metal\"/>" +
           toWorld("") +
           "</shape>\n"
           "<shape type=\"cylinder\"><float name=\"radius\" value=\"0.3\"/><ref id=\"glass\"/>" +
           cylinderInterior + toWorld("<translate x=\"1.4\" y=\"-0.5\"/>") + "</shape>\n";
}

// A fourth placement that mirrors (x -> -x): only instanced scenes use it.
inline const char* const kMirroringPlacement =
    "<scale x=\"-0.6\" y=\"0.6\" z=\"0.6\"/><translate x=\"0.2\" y=\"-1.6\" z=\"0.2\"/>";

// The scene: a floor, a point light and a sky, and the group of a plastic cube, an anisotropic
// metal sphere and a glass cylinder, instanced at the three placements (instanced) or written
// out there; `mirrored` (instanced only) adds an instance at kMirroringPlacement and fills the
// cylinder with a dense medium (interior: the side opposite the geometric normal, which the
// mirroring instance must keep inside), rendered by volpath.
inline std::string instancingTestSceneXml(bool instanced, int width, int height,
                                          bool mirrored = false) {
    std::string xml =
        "<scene version=\"3.0.0\">\n"
        "<integrator type=\"" +
        std::string(mirrored ? "volpath" : "path") +
        "\"><integer name=\"max_depth\" value=\"6\"/></integrator>\n"
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/>\n"
        "  <transform name=\"to_world\"><lookat origin=\"0, -6, 4\" target=\"0, 0, 0.5\" "
        "up=\"0, 0, 1\"/></transform>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"" +
        std::to_string(width) + "\"/><integer name=\"height\" value=\"" + std::to_string(height) +
        "\"/></film></sensor>\n"
        "<bsdf type=\"plastic\" id=\"plastic\"><rgb name=\"diffuse_reflectance\" "
        "value=\"0.7, 0.3, 0.2\"/></bsdf>\n"
        "<bsdf type=\"roughconductor\" id=\"metal\"><float name=\"alpha_u\" value=\"0.1\"/>"
        "<float name=\"alpha_v\" value=\"0.35\"/></bsdf>\n"
        "<bsdf type=\"dielectric\" id=\"glass\"/>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"5\"/></transform>"
        "<bsdf type=\"diffuse\"/></shape>\n"
        "<emitter type=\"point\"><point name=\"position\" x=\"1\" y=\"-2\" z=\"5\"/>"
        "<rgb name=\"intensity\" value=\"30\"/></emitter>\n"
        "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.3\"/></emitter>\n";
    if (instanced) {
        std::string interior;
        if (mirrored) {
            xml +=
                "<medium type=\"homogeneous\" id=\"fog\"><float name=\"sigma_t\" value=\"6\"/>"
                "<rgb name=\"albedo\" value=\"0.9, 0.5, 0.2\"/></medium>\n";
            interior = "<ref name=\"interior\" id=\"fog\"/>";
        }
        xml +=
            "<shape type=\"shapegroup\" id=\"group\">\n" + groupShapes("", interior) + "</shape>\n";
        std::vector<std::string> placements(std::begin(kPlacements), std::end(kPlacements));
        if (mirrored) placements.push_back(kMirroringPlacement);
        for (const std::string& placement : placements)
            xml += "<shape type=\"instance\"><ref id=\"group\"/><transform name=\"to_world\">" +
                   placement + "</transform></shape>\n";
    } else {
        for (const char* placement : kPlacements) xml += groupShapes(placement);
    }
    return xml + "</scene>\n";
}

}  // namespace pg::test
