// bench_instancing: what keeping Mitsuba's instances costs and saves on the CPU path (a program
// that prints a table, not a test).
//
//   bench_instancing [--instances N] [--spp S] [--width W] [--threads T]
//
// The scene: a shapegroup of a sphere (Mitsuba's tessellation), a cube and a cylinder, placed by
// N instances (default 400) on a grid of rotated, scaled copies over a diffuse floor, under a
// point light and a constant sky. It is rendered twice on the CPU path with the same seed: as
// loaded (Embree instances of one copy of the group) and flattened (flattenInstances, one
// world-space copy per instance, what the Vulkan path uploads). Per form it prints the mesh data
// the scene holds, the bytes Embree allocated (its memory monitor), the BVH build time, the
// render passes' time and rays per second of it (the render's own BVH build is not in it); then the
// two images' relMSE and mean ratio (the same estimator on geometry that differs by float rounding,
// so both should be near 0 and 1).
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>

#include "host/cpu/embree_scene.h"
#include "host/image_metrics.h"
#include "host/render_scene.h"
#include "scenes/instances.h"
#include "scenes/mitsuba/mitsuba_loader.h"
#include "tools/tool_arguments.h"

namespace {

using pg::tools::parsePositive;

std::string benchSceneXml(int instances, int width) {
    const int height = width * 3 / 4;
    std::string xml =
        "<scene version=\"3.0.0\">\n"
        "<integrator type=\"path\"><integer name=\"max_depth\" value=\"5\"/></integrator>\n"
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"50\"/>\n"
        "  <transform name=\"to_world\"><lookat origin=\"0, -30, 22\" target=\"0, 0, 0\" "
        "up=\"0, 0, 1\"/></transform>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"" +
        std::to_string(width) + "\"/><integer name=\"height\" value=\"" + std::to_string(height) +
        "\"/><rfilter type=\"box\"/></film></sensor>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"40\"/></transform>"
        "<bsdf type=\"diffuse\"/></shape>\n"
        "<emitter type=\"point\"><point name=\"position\" x=\"5\" y=\"-8\" z=\"30\"/>"
        "<rgb name=\"intensity\" value=\"900\"/></emitter>\n"
        "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.2\"/></emitter>\n"
        "<shape type=\"shapegroup\" id=\"group\">\n"
        "  <shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"0\" z=\"1.5\"/>"
        "<float name=\"radius\" value=\"0.5\"/><bsdf type=\"roughconductor\"/></shape>\n"
        "  <shape type=\"cube\"><transform name=\"to_world\"><scale value=\"0.5\"/>"
        "<translate z=\"0.5\"/></transform><bsdf type=\"plastic\"/></shape>\n"
        "  <shape type=\"cylinder\"><float name=\"radius\" value=\"0.15\"/><transform name="
        "\"to_world\"><translate x=\"0.8\"/></transform><bsdf type=\"diffuse\"/></shape>\n"
        "</shape>\n";
    int side = 1;
    while (side * side < instances) ++side;
    for (int i = 0; i < instances; ++i) {
        const float x = (float(i % side) - 0.5f * float(side - 1)) * (36.0f / float(side));
        const float y = (float(i / side) - 0.5f * float(side - 1)) * (36.0f / float(side));
        const float scale = 0.5f + 0.5f * float((i * 7) % 5) / 4.0f;
        xml +=
            "<shape type=\"instance\"><ref id=\"group\"/><transform name=\"to_world\">"
            "<scale value=\"" +
            std::to_string(scale) + "\"/><rotate z=\"1\" angle=\"" +
            std::to_string((i * 37) % 360) + "\"/><translate x=\"" + std::to_string(x) + "\" y=\"" +
            std::to_string(y) + "\"/></transform></shape>\n";
    }
    return xml + "</scene>\n";
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct FormRow {
    pg::MeshDataSize meshData;
    size_t embreeBytes = 0;
    double buildSeconds = 0.0;
    pg::RenderResult result;
};

FormRow measure(const pg::Scene& scene, int spp, int threads) {
    FormRow row;
    row.meshData = pg::meshDataSize(scene);
    const auto start = std::chrono::steady_clock::now();
    const pg::EmbreeScene embree(scene);
    row.buildSeconds = secondsSince(start);
    row.embreeBytes = embree.embreeBytes();
    pg::RenderOptions options;
    options.backend = pg::RenderBackendKind::Cpu;
    options.samplesPerPixel = spp;
    options.threads = threads;
    options.seed = 7;
    row.result = pg::renderScene(scene, options);
    return row;
}

double mebibytes(size_t bytes) { return double(bytes) / double(1u << 20); }

}  // namespace

int main(int argc, char** argv) {
    try {
        int instances = 400, spp = 4, width = 320, threads = 2;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (i + 1 >= argc) throw std::invalid_argument(arg + ": expected a value");
            const char* value = argv[++i];
            if (arg == "--instances")
                instances = int(parsePositive("--instances", value));
            else if (arg == "--spp")
                spp = int(parsePositive("--spp", value));
            else if (arg == "--width")
                width = int(parsePositive("--width", value));
            else if (arg == "--threads")
                threads = int(parsePositive("--threads", value));
            else
                throw std::invalid_argument("unknown option '" + arg +
                                            "' (options: --instances, "
                                            "--spp, --width, --threads)");
        }
        const pg::Scene instanced =
            pg::loadMitsubaSceneFromString(benchSceneXml(instances, width), "bench_instancing.xml");
        auto start = std::chrono::steady_clock::now();
        const pg::Scene flattened = pg::flattenInstances(instanced);
        const double flattenSeconds = secondsSince(start);

        std::printf(
            "bench_instancing: %d instances of a %zu-triangle group (%zu triangles drawn), "
            "%dx%d, %d spp, %d threads\n",
            instances, pg::meshDataSize(instanced).triangles - 2,
            pg::flattenedMeshDataSize(instanced).triangles, instanced.film.width,
            instanced.film.height, spp, threads);
        std::printf("(flattening took %.3f s)\n\n", flattenSeconds);
        std::printf("%-10s %10s %12s %12s %10s %10s %12s\n", "form", "held tris", "mesh MiB",
                    "Embree MiB", "build s", "render s", "Mrays/s");
        const FormRow a = measure(instanced, spp, threads);
        const FormRow b = measure(flattened, spp, threads);
        for (const auto& [name, row] : {std::pair<const char*, const FormRow*>{"instanced", &a},
                                        std::pair<const char*, const FormRow*>{"flattened", &b}}) {
            const pg::RenderStats& stats = row->result.stats;
            std::printf(
                "%-10s %10zu %12.2f %12.2f %10.3f %10.3f %12.3f\n", name, row->meshData.triangles,
                mebibytes(row->meshData.bytes), mebibytes(row->embreeBytes), row->buildSeconds,
                stats.renderSeconds,
                stats.renderSeconds > 0.0 ? double(stats.rays) / stats.renderSeconds * 1e-6 : 0.0);
        }
        const pg::ImageComparison comparison = pg::compareImages(a.result.color, b.result.color);
        std::printf(
            "\nratios instanced / flattened: mesh data %.4f, Embree memory %.4f, build %.3f, "
            "render %.3f\n",
            double(a.meshData.bytes) / double(b.meshData.bytes),
            double(a.embreeBytes) / double(b.embreeBytes), a.buildSeconds / b.buildSeconds,
            a.result.stats.renderSeconds / b.result.stats.renderSeconds);
        std::printf("images: relMSE %.3g, mean ratio %.5f, rays ratio %.5f\n", comparison.relMse,
                    comparison.testMeanAll / comparison.referenceMeanAll,
                    double(a.result.stats.rays) / double(b.result.stats.rays));
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_instancing: %s\n", error.what());
        return 1;
    }
}
