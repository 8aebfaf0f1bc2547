// bench_vulkan: the Vulkan path against the CPU path, side by side in one run, on the same
// scenes (the built-in Cornell box and the shared scenes by default):
//   1. unguided rendering: paths/s and rays/s of both paths (render frames only: scene upload,
//      BVH build and pipeline creation are printed separately), the device's raw traversal rate
//      on the CPU path tracer's own rays (our GLSL BVH traversal alone, shaders/tests/
//      bvh_trace.comp) and the path tracer's ray rate over that ceiling;
//   2. what specialising the kernel to the scene saves, and what sizing the guiding mixture's
//      arrays to the field's most lobes saves (a field fitted with at most 8 lobes, cosine and
//      BSDF products, kernels made for 8 and for 32 lobes);
//   3. guided training, strictly in turn and overlapped: per frame the device time, the host's
//      wait and readback, and the device idle time before it (the fit and the upload), then the
//      totals with the fit (Field::update) and upload times, and the idle share of the frames.
// Timings are wall/device seconds on this machine; compare only rows of one run.
//
//   bench_vulkan [SCENE.xml ...] [--res WxH] [--spp N] [--train-spp N] [--device D] [--threads N]
//                [--only unguided,specialization,capacity,guided]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "host/cpu/cpu_backend.h"
#include "host/image_metrics.h"
#include "host/render_session.h"
#include "host/vulkan/device_bvh.h"
#include "host/vulkan/device_ray_tracer.h"
#include "host/vulkan/vulkan_backend.h"
#include "host/vulkan/vulkan_context.h"
#include "scenes/mitsuba/mitsuba_loader.h"

namespace {

struct Arguments {
    std::vector<std::string> scenes;
    int width = 128, height = 96;
    int spp = 16;
    int trainingSpp = 16;
    int threads = 2;
    std::string device;
    // Which tables to print (--only unguided,specialization,capacity,guided; default all).
    bool unguided = true, specialization = true, capacity = true, guided = true;
};

Arguments parseArguments(int argc, char** argv) {
    Arguments arguments;
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "bench_vulkan: %s needs a value\n", argument.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (argument == "--res") {
            const std::string text = value();
            if (std::sscanf(text.c_str(), "%dx%d", &arguments.width, &arguments.height) != 2 ||
                arguments.width <= 0 || arguments.height <= 0) {
                std::fprintf(stderr, "bench_vulkan: --res expects WxH, got '%s'\n", text.c_str());
                std::exit(2);
            }
        } else if (argument == "--spp") {
            arguments.spp = std::max(1, std::atoi(value().c_str()));
        } else if (argument == "--train-spp") {
            arguments.trainingSpp = std::max(1, std::atoi(value().c_str()));
        } else if (argument == "--threads") {
            arguments.threads = std::max(1, std::atoi(value().c_str()));
        } else if (argument == "--device") {
            arguments.device = value();
        } else if (argument == "--only") {
            std::string list = ",";  // (appended: GCC 12 warns falsely on "," + value() + ",")
            list += value();
            list += ",";
            arguments.unguided = list.find(",unguided,") != std::string::npos;
            arguments.specialization = list.find(",specialization,") != std::string::npos;
            arguments.capacity = list.find(",capacity,") != std::string::npos;
            arguments.guided = list.find(",guided,") != std::string::npos;
            if (!arguments.unguided && !arguments.specialization && !arguments.capacity &&
                !arguments.guided) {
                std::fprintf(stderr, "bench_vulkan: --only expects a list of unguided, "
                                     "specialization, capacity, guided; got '%s'\n",
                             list.substr(1, list.size() - 2).c_str());
                std::exit(2);
            }
        } else if (argument.rfind("--", 0) == 0) {
            std::fprintf(stderr, "bench_vulkan: unknown option '%s'\n", argument.c_str());
            std::exit(2);
        } else {
            arguments.scenes.push_back(argument);
        }
    }
    if (arguments.scenes.empty()) {
        arguments.scenes.push_back("<cornell-box>");
        // The shared scenes: $PG_SHARED_DIR, else ../shared from the current directory (the
        // repository root), else next to the repository the program was built in.
        std::filesystem::path shared = "../shared/scenes";
        if (const char* folder = std::getenv("PG_SHARED_DIR")) shared = std::filesystem::path(folder) / "scenes";
        std::error_code error;
        if (!std::filesystem::exists(shared, error)) {
            const std::filesystem::path self = std::filesystem::canonical("/proc/self/exe", error);
            shared = self.parent_path().parent_path().parent_path() / "shared" / "scenes";
        }
        for (const char* scene : {"veach-mis/scene.xml", "matpreview/matpreview.xml",
                                  "torus/scene.xml", "cbox-mitsuba3/cbox.xml"}) {
            if (std::filesystem::exists(shared / scene))
                arguments.scenes.push_back((shared / scene).string());
        }
    }
    return arguments;
}

pg::Scene loadScene(const std::string& name, const Arguments& arguments) {
    pg::Scene scene = name == "<cornell-box>" ? pg::makeCornellBoxScene() : pg::loadMitsubaScene(name);
    scene.film.width = arguments.width;
    scene.film.height = arguments.height;
    return scene;
}

std::string shortName(const std::string& path) {
    if (path == "<cornell-box>") return "cornell-box (built-in)";
    const std::filesystem::path p(path);
    return p.parent_path().filename().string() + "/" + p.filename().string();
}

double sumDevice(const std::vector<pg::vk::VulkanFrameTiming>& timings, bool training) {
    double sum = 0.0;
    for (const auto& timing : timings)
        if (timing.training == training) sum += timing.deviceSeconds;
    return sum;
}

double sumHost(const std::vector<pg::vk::VulkanFrameTiming>& timings, bool training) {
    double sum = 0.0;
    for (const auto& timing : timings) {
        if (timing.training == training)
            sum += timing.recordSeconds + timing.waitSeconds + timing.readbackSeconds;
    }
    return sum;
}

void unguidedRow(const std::string& name, const Arguments& arguments, pg::vk::VulkanContext& context) {
    const pg::Scene scene = loadScene(name, arguments);
    pg::RenderOptions options;
    options.samplesPerPixel = arguments.spp;
    options.threads = arguments.threads;
    std::vector<pg::RecordedRay> rays;
    options.recordedRays = &rays;
    options.maxRecordedRays = size_t(1) << 20;
    const pg::IntegratorSettings settings = pg::resolveIntegratorSettings(scene, options);

    auto start = std::chrono::steady_clock::now();
    pg::CpuRenderBackend cpu(scene, settings, arguments.threads);
    const double cpuSetup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    start = std::chrono::steady_clock::now();
    double cpuTime = pg::vk::processCpuTimeSeconds();
    const pg::RenderResult cpuResult = pg::runRenderSession(scene, options, cpu, start);
    cpuTime = pg::vk::processCpuTimeSeconds() - cpuTime;
    const double cpuSeconds = cpuResult.stats.wallSeconds;

    options.recordedRays = nullptr;
    pg::vk::VulkanBackendOptions backendOptions;
    backendOptions.context = &context;
    start = std::chrono::steady_clock::now();
    pg::vk::VulkanRenderBackend vulkan(scene, settings, backendOptions);
    const double vulkanSetup =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double vulkanTime = pg::vk::processCpuTimeSeconds();
    const pg::RenderResult vulkanResult =
        pg::runRenderSession(scene, options, vulkan, std::chrono::steady_clock::now());
    vulkanTime = pg::vk::processCpuTimeSeconds() - vulkanTime;
    const double vulkanSeconds = sumHost(vulkan.frameTimings(), false);
    const double vulkanDevice = sumDevice(vulkan.frameTimings(), false);

    pg::vk::DeviceRayTracer tracer(context, pg::buildDeviceBvh(scene));
    const pg::vk::DeviceTraceTiming ceiling = tracer.traceTimed(rays, 3);

    const double cpuPaths = double(cpuResult.stats.paths) / cpuSeconds;
    const double vulkanPaths = double(vulkanResult.stats.paths) / vulkanSeconds;
    const double vulkanRays = double(vulkanResult.stats.rays) / vulkanDevice;
    // Per CPU-second of this process (lavapipe runs in it): less sensitive to other processes
    // than wall time; both paths use the same cores.
    const double cpuPathsPerCpuSecond = double(cpuResult.stats.paths) / cpuTime;
    const double vulkanPathsPerCpuSecond = double(vulkanResult.stats.paths) / vulkanTime;
    std::printf("| %s | %.0f k | %.2f M | %.0f k | %.2f M | %.2fx | %.2fx | %.2f M | %.0f%% | %.2f s / %.2f s (scene %.2f, bvh %.2f, pipelines %.2f) |\n",
                shortName(name).c_str(), cpuPaths * 1e-3,
                double(cpuResult.stats.rays) / cpuSeconds * 1e-6, vulkanPaths * 1e-3,
                vulkanRays * 1e-6, vulkanPaths / cpuPaths,
                vulkanPathsPerCpuSecond / cpuPathsPerCpuSecond, ceiling.raysPerSecond() * 1e-6,
                100.0 * vulkanRays / ceiling.raysPerSecond(), cpuSetup, vulkanSetup,
                vulkan.sceneUploadSeconds(), vulkan.bvhSeconds(), vulkan.pipelineSeconds());
    std::fflush(stdout);
}

// The megakernel specialised to the scene's features against the generic one.
void specializationRow(const std::string& name, const Arguments& arguments,
                       pg::vk::VulkanContext& context) {
    const pg::Scene scene = loadScene(name, arguments);
    pg::RenderOptions options;
    options.samplesPerPixel = arguments.spp;
    const pg::IntegratorSettings settings = pg::resolveIntegratorSettings(scene, options);
    double pathsPerSecond[2] = {0, 0}, pipelineSeconds[2] = {0, 0};
    for (int specialized = 0; specialized < 2; ++specialized) {
        pg::vk::VulkanBackendOptions backendOptions;
        backendOptions.context = &context;
        backendOptions.specializeToScene = specialized != 0;
        pg::vk::VulkanRenderBackend vulkan(scene, settings, backendOptions);
        const pg::RenderResult result =
            pg::runRenderSession(scene, options, vulkan, std::chrono::steady_clock::now());
        pathsPerSecond[specialized] = double(result.stats.paths) / sumDevice(vulkan.frameTimings(), false);
        pipelineSeconds[specialized] = vulkan.pipelineSeconds();
    }
    std::printf("| %s | %.0f k | %.0f k | %.2fx | %.2f s | %.2f s |\n", shortName(name).c_str(),
                pathsPerSecond[0] * 1e-3, pathsPerSecond[1] * 1e-3,
                pathsPerSecond[1] / pathsPerSecond[0], pipelineSeconds[0], pipelineSeconds[1]);
    std::fflush(stdout);
}

// Guided rendering with a field of at most 8 lobes per region: the kernels' mixture arrays
// sized to it (capacity 8, or 16 with the BSDF product) against the library's 32.
void capacityRow(const std::string& name, const Arguments& arguments, pg::vk::VulkanContext& context) {
    const pg::Scene scene = loadScene(name, arguments);
    for (const pg::GuidingProduct product : {pg::GuidingProduct::Cosine, pg::GuidingProduct::Bsdf}) {
        pg::RenderOptions options;
        options.samplesPerPixel = arguments.spp;
        options.threads = arguments.threads;
        options.guiding.enabled = true;
        options.guiding.product = product;
        options.guiding.trainingSamplesPerPixel = arguments.trainingSpp;
        options.guiding.field.fit.maxLobes = 8;
        options.guiding.field.fit.initialLobes = 8;
        const pg::IntegratorSettings settings = pg::resolveIntegratorSettings(scene, options);
        double pathsPerSecond[2] = {0, 0}, pipelineSeconds[2] = {0, 0};
        uint32_t capacity[2] = {0, 0};
        double lobes = 0.0;
        for (int sized = 0; sized < 2; ++sized) {
            pg::vk::VulkanBackendOptions backendOptions;
            backendOptions.context = &context;
            backendOptions.guiding = true;
            backendOptions.product = product;
            backendOptions.maxLobes = sized != 0 ? 8 : 32;
            pg::vk::VulkanRenderBackend vulkan(scene, settings, backendOptions);
            const pg::RenderResult result =
                pg::runRenderSession(scene, options, vulkan, std::chrono::steady_clock::now());
            const double renderPaths = double(settings.width) * double(settings.height) * arguments.spp;
            pathsPerSecond[sized] = renderPaths / sumDevice(vulkan.frameTimings(), false);
            pipelineSeconds[sized] = vulkan.pipelineSeconds();
            capacity[sized] = vulkan.mixtureCapacity();
            lobes = result.stats.guiding.averageLobeCount;
        }
        std::printf("| %s | %s | %.1f | %u: %.0f k | %u: %.0f k | %.2fx | %.2f s / %.2f s |\n",
                    shortName(name).c_str(), product == pg::GuidingProduct::Bsdf ? "bsdf" : "cosine",
                    lobes, capacity[0], pathsPerSecond[0] * 1e-3, capacity[1],
                    pathsPerSecond[1] * 1e-3, pathsPerSecond[1] / pathsPerSecond[0],
                    pipelineSeconds[0], pipelineSeconds[1]);
        std::fflush(stdout);
    }
}

void guidedRows(const std::string& name, const Arguments& arguments, pg::vk::VulkanContext& context) {
    const pg::Scene scene = loadScene(name, arguments);
    // The reference: the CPU path, guided, 8x the spp (same training).
    pg::RenderOptions referenceOptions;
    referenceOptions.samplesPerPixel = 8 * arguments.spp;
    referenceOptions.threads = arguments.threads;
    referenceOptions.seed = 977;
    referenceOptions.guiding.enabled = true;
    referenceOptions.guiding.trainingSamplesPerPixel = arguments.trainingSpp;
    const pg::RenderResult reference = [&] {
        pg::CpuRenderBackend cpu(scene, pg::resolveIntegratorSettings(scene, referenceOptions),
                                 arguments.threads);
        return pg::runRenderSession(scene, referenceOptions, cpu, std::chrono::steady_clock::now());
    }();
    for (bool overlap : {false, true}) {
        pg::RenderOptions options;
        options.samplesPerPixel = arguments.spp;
        options.threads = arguments.threads;
        options.guiding.enabled = true;
        options.guiding.trainingSamplesPerPixel = arguments.trainingSpp;
        options.guiding.overlapTraining = overlap;
        const pg::IntegratorSettings settings = pg::resolveIntegratorSettings(scene, options);
        pg::vk::VulkanBackendOptions backendOptions;
        backendOptions.context = &context;
        backendOptions.guiding = true;
        pg::vk::VulkanRenderBackend vulkan(scene, settings, backendOptions);
        const pg::RenderResult result =
            pg::runRenderSession(scene, options, vulkan, std::chrono::steady_clock::now());
        const auto& timings = vulkan.frameTimings();
        const std::vector<double> idle = pg::vk::deviceIdleBeforeFrames(timings);
        std::printf("\n%s, guided training %s (%d spp in iterations of %d, then %d spp):\n\n",
                    shortName(name).c_str(), overlap ? "overlapped" : "in turn",
                    arguments.trainingSpp, options.guiding.samplesPerIteration, arguments.spp);
        std::printf("| frame | passes | device s | record ms | wait ms | readback ms | device idle before, ms | idle / frame |\n");
        std::printf("|---|---|---|---|---|---|---|---|\n");
        double worstShare = 0.0;
        for (size_t i = 0; i < timings.size(); ++i) {
            if (!timings[i].training) continue;
            const double share = timings[i].deviceSeconds > 0.0 ? idle[i] / timings[i].deviceSeconds : 0.0;
            if (i > 0) worstShare = std::max(worstShare, share);
            std::printf("| %zu | %d | %.3f | %.2f | %.2f | %.2f | %.1f | %.1f%% |\n", i,
                        timings[i].passes, timings[i].deviceSeconds, 1e3 * timings[i].recordSeconds,
                        1e3 * timings[i].waitSeconds, 1e3 * timings[i].readbackSeconds,
                        1e3 * idle[i], 100.0 * share);
        }
        const pg::GuidingStats& guiding = result.stats.guiding;
        std::printf("\ntotals: training %.2f s wall, training frames %.2f s on the device, fit "
                    "(Field::update) %.2f s, export+upload %.3f s, device idle %.2f s (%.1f%% of "
                    "the device time; worst frame %.1f%%), %llu samples (%llu dropped), %zu "
                    "regions, %.1f lobes; rendering %.2f s; relMSE %.4f against the CPU path's "
                    "guided %d spp\n",
                    guiding.trainingSeconds, guiding.trainingFrameSeconds, guiding.updateSeconds,
                    guiding.uploadSeconds, guiding.deviceIdleSeconds,
                    guiding.trainingFrameSeconds > 0.0
                        ? 100.0 * guiding.deviceIdleSeconds / guiding.trainingFrameSeconds
                        : 0.0,
                    100.0 * worstShare, (unsigned long long)guiding.trainingSamples,
                    (unsigned long long)guiding.droppedTrainingSamples, guiding.regions,
                    guiding.averageLobeCount, result.stats.renderSeconds,
                    pg::relMse(result.color, reference.color), referenceOptions.samplesPerPixel);
        std::fflush(stdout);
    }
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Arguments arguments = parseArguments(argc, argv);
        pg::vk::VulkanContextOptions contextOptions;
        contextOptions.device = arguments.device;
        pg::vk::VulkanContext context(contextOptions);
        std::printf("bench_vulkan: %dx%d, %d spp, CPU path on %d threads, Vulkan on %s\n\n",
                    arguments.width, arguments.height, arguments.spp, arguments.threads,
                    context.deviceName().c_str());
        if (arguments.unguided) {
            std::printf("| scene | CPU paths/s | CPU rays/s | Vulkan paths/s | Vulkan rays/s (device) | Vulkan / CPU paths (wall) | Vulkan / CPU paths (per CPU-second) | GLSL traversal alone, rays/s | path tracer / traversal | setup CPU / Vulkan |\n");
            std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
            for (const std::string& scene : arguments.scenes) unguidedRow(scene, arguments, context);
        }
        if (arguments.specialization) {
            std::printf("\nWhat specialising the megakernel to the scene saves (unguided, device time):\n\n");
            std::printf("| scene | generic paths/s | specialised paths/s | speed-up | generic pipeline | specialised pipeline |\n");
            std::printf("|---|---|---|---|---|---|\n");
            for (const std::string& scene : arguments.scenes) specializationRow(scene, arguments, context);
        }
        if (arguments.capacity) {
            std::printf("\nWhat sizing the guiding mixture's arrays to the field saves (fit with at most 8 lobes; guided render frames, device time):\n\n");
            std::printf("| scene | product | avg lobes | capacity 32: paths/s | sized: paths/s | speed-up | pipeline creation 32 / sized (either may come from the shader cache) |\n");
            std::printf("|---|---|---|---|---|---|---|\n");
            for (const std::string& scene : arguments.scenes) capacityRow(scene, arguments, context);
        }
        if (arguments.guided)
            for (const std::string& scene : arguments.scenes) guidedRows(scene, arguments, context);
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_vulkan: error: %s\n", error.what());
        return 1;
    }
}
