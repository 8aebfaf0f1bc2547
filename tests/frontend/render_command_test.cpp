// End to end through the render tool's own code path (parse -> runRenderCommand): tiny renders
// of the built-in Cornell box that write EXR, PNG and JSON; cancellation and SIGINT write whole
// passes; --time stops; bad input fails with a clear message before any rendering.
#include "host/render_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/json_checker.h"
#include "frontend/render_command_runner.h"
#include "host/interrupt.h"
#include "host/render_cli.h"
#include "scenes/io/image_io.h"

namespace pg {
namespace {

namespace fs = std::filesystem;

using test::CommandOutcome;

class RenderCommandTest : public test::OutputFolderTest {
protected:
    RenderCommandTest() : OutputFolderTest("frontend_test_output") {}

    // Runs the command line; `setup` may add hooks (cancel flag, progress observer) to io.
    CommandOutcome run(const std::vector<std::string>& arguments,
                       const std::function<void(RenderCommandIo&)>& setup = {}) {
        return test::runRenderArguments(arguments, setup);
    }

    std::map<std::string, test::JsonMember> readStats(const std::string& path) {
        std::ifstream stream(path);
        std::stringstream text;
        text << stream.rdbuf();
        return test::JsonChecker::parseObject(text.str());
    }

    // A tiny, quick version of the default scene, on the CPU path (the Vulkan path's own tests
    // are in tests/vulkan/; RenderCommandTest.DefaultBackendIsVulkanWhereADeviceExists below).
    std::vector<std::string> tinyRender(const std::string& exrName) {
        return {"--res",       "16x12", "--threads",      "2",        "--max-depth",
                "4",           "--out", file(exrName),    "--backend", "cpu"};
    }

};

TEST_F(RenderCommandTest, WritesExrPngAndStatsAndPrintsTheSummary) {
    std::vector<std::string> arguments = tinyRender("image.exr");
    arguments.insert(arguments.end(), {"--spp", "2", "--png", file("image.png"), "--stats",
                                       file("stats.json"), "--layers", "variance,albedo,normal"});
    CommandOutcome outcome = run(arguments);
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;

    Image image = readImage(file("image.exr"));
    EXPECT_EQ(image.width, 16);
    EXPECT_EQ(image.height, 12);
    double sum = 0.0;
    for (float value : image.rgb) {
        ASSERT_TRUE(std::isfinite(value));
        EXPECT_GE(value, 0.0f);
        sum += value;
    }
    EXPECT_GT(sum, 0.0);  // the light and lit walls are visible
    std::vector<ExrLayer> layers = readExrLayers(file("image.exr"));
    ASSERT_EQ(layers.size(), 3u);  // sorted by name
    EXPECT_EQ(layers[0].name, "albedo");
    EXPECT_EQ(layers[1].name, "normal");
    EXPECT_EQ(layers[2].name, "variance");
    for (const ExrLayer& layer : layers) {
        EXPECT_EQ(layer.channels, 3) << layer.name;
        EXPECT_EQ(layer.values.size(), size_t(3 * 16 * 12)) << layer.name;
    }
    EXPECT_GT(fs::file_size(file("image.png")), 0u);

    auto stats = readStats(file("stats.json"));
    EXPECT_EQ(stats.at("spp").text, "2");
    EXPECT_EQ(stats.at("width").text, "16");
    EXPECT_EQ(stats.at("height").text, "12");
    EXPECT_EQ(stats.at("max_depth").text, "4");
    EXPECT_EQ(stats.at("cancelled").text, "false");
    EXPECT_EQ(stats.at("paths").text, std::to_string(16 * 12 * 2));
    EXPECT_GT(std::stod(stats.at("rays_per_second").text), 0.0);

    // One line: resolution, spp, time, paths/s, rays/s, output files.
    EXPECT_EQ(std::count(outcome.out.begin(), outcome.out.end(), '\n'), 1) << outcome.out;
    EXPECT_EQ(outcome.out.rfind("render: 16x12, 2 spp, ", 0), 0u) << outcome.out;
    for (const char* part : {"paths/s", "rays/s", "image.exr", "image.png", "stats.json"}) {
        EXPECT_NE(outcome.out.find(part), std::string::npos) << part << " in " << outcome.out;
    }
}

// The second moment of the samples (--layers m2, and a scene whose integrator is Mitsuba 3's
// `moment`): per pixel and channel the mean of the squared samples, which is mean^2 + (n - 1)
// times the variance of the mean, from the same exact sums.
TEST_F(RenderCommandTest, SecondMomentLayerFromTheFlagAndFromAMomentIntegrator) {
    std::vector<std::string> arguments = tinyRender("moment.exr");
    arguments.insert(arguments.end(), {"--spp", "8", "--layers", "m2,variance"});
    CommandOutcome outcome = run(arguments);
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    const Image image = readImage(file("moment.exr"));
    std::vector<ExrLayer> layers = readExrLayers(file("moment.exr"));
    ASSERT_EQ(layers.size(), 2u);
    EXPECT_EQ(layers[0].name, "m2");
    EXPECT_EQ(layers[1].name, "variance");
    const std::vector<float>& m2 = layers[0].values;
    const std::vector<float>& variance = layers[1].values;
    ASSERT_EQ(m2.size(), image.rgb.size());
    size_t varying = 0;
    for (size_t i = 0; i < m2.size(); ++i) {
        const double mean = image.rgb[i];
        const double expected = mean * mean + 7.0 * double(variance[i]);
        ASSERT_NEAR(m2[i], expected, 1e-5 * expected + 1e-12) << "value " << i;
        ASSERT_GE(m2[i], float(mean * mean) * (1.0f - 1e-6f)) << "value " << i;
        if (variance[i] > 0.0f) ++varying;
    }
    EXPECT_GT(varying, m2.size() / 4);

    // A Mitsuba 3 scene with <integrator type="moment"> around a path integrator.
    const std::string scenePath = file("moment_scene.xml");
    std::ofstream(scenePath) << "<scene version=\"3.0.0\">\n"
                                "<integrator type=\"moment\"><integrator type=\"path\">"
                                "<integer name=\"max_depth\" value=\"3\"/></integrator></integrator>\n"
                                "<sensor type=\"perspective\"><film type=\"hdrfilm\"><integer "
                                "name=\"width\" value=\"8\"/><integer name=\"height\" "
                                "value=\"6\"/></film></sensor>\n"
                                "<shape type=\"sphere\"><bsdf type=\"diffuse\"/></shape>\n"
                                "<emitter type=\"constant\"/>\n"
                                "</scene>\n";
    outcome = run({scenePath, "--spp", "4", "--backend", "cpu", "--out", file("moment_scene.exr")});
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    layers = readExrLayers(file("moment_scene.exr"));
    ASSERT_EQ(layers.size(), 1u);
    EXPECT_EQ(layers[0].name, "m2");
    EXPECT_EQ(layers[0].values.size(), size_t(3 * 8 * 6));
}

// Cancelling after a pass leaves an image made of whole passes: bit-identical to a render
// asked for exactly that many samples per pixel.
TEST_F(RenderCommandTest, CancelWritesTheCompletedPassesOnly) {
    std::atomic<bool> cancel{false};
    std::vector<std::string> arguments = tinyRender("cancelled.exr");
    arguments.insert(arguments.end(), {"--spp", "50", "--stats", file("cancelled.json")});
    CommandOutcome cancelled = run(arguments, [&](RenderCommandIo& io) {
        io.cancel = &cancel;
        io.onProgress = [&](const RenderProgress& progress) {
            if (progress.passesDone == 2) cancel = true;
        };
    });
    ASSERT_EQ(cancelled.status, kExitInterrupted) << cancelled.messages;
    EXPECT_NE(cancelled.out.find("(interrupted)"), std::string::npos);
    auto stats = readStats(file("cancelled.json"));
    EXPECT_EQ(stats.at("cancelled").text, "true");
    int passes = std::stoi(stats.at("spp").text);
    EXPECT_GE(passes, 2);
    EXPECT_LT(passes, 50);

    std::vector<std::string> reference = tinyRender("reference.exr");
    reference.insert(reference.end(), {"--spp", std::to_string(passes)});
    ASSERT_EQ(run(reference).status, kExitSuccess);
    Image partial = readImage(file("cancelled.exr"));
    Image whole = readImage(file("reference.exr"));
    ASSERT_EQ(partial.rgb.size(), whole.rgb.size());
    EXPECT_EQ(partial.rgb, whole.rgb);
}

// A real SIGINT through the installed handler stops the render and the image is written.
TEST_F(RenderCommandTest, SigintStopsAndWritesWhatItHas) {
    ScopedInterruptHandler handler;
    std::vector<std::string> arguments = tinyRender("interrupted.exr");
    arguments.insert(arguments.end(), {"--spp", "50", "--stats", file("interrupted.json")});
    CommandOutcome outcome = run(arguments, [&](RenderCommandIo& io) {
        io.cancel = handler.cancelFlag();
        io.onProgress = [](const RenderProgress& progress) {
            if (progress.passesDone == 1) std::raise(SIGINT);
        };
    });
    EXPECT_TRUE(handler.interrupted());
    ASSERT_EQ(outcome.status, kExitInterrupted) << outcome.messages;
    auto stats = readStats(file("interrupted.json"));
    EXPECT_LT(std::stoi(stats.at("spp").text), 50);
    EXPECT_GE(std::stoi(stats.at("spp").text), 1);
    Image image = readImage(file("interrupted.exr"));
    EXPECT_EQ(image.width, 16);
}

TEST_F(RenderCommandTest, CancelledBeforeTheFirstPassWritesNothing) {
    std::atomic<bool> cancel{true};
    CommandOutcome outcome =
        run(tinyRender("never.exr"), [&](RenderCommandIo& io) { io.cancel = &cancel; });
    EXPECT_EQ(outcome.status, kExitInterrupted);
    EXPECT_NE(outcome.messages.find("before the first pass"), std::string::npos)
        << outcome.messages;
    EXPECT_FALSE(fs::exists(file("never.exr")));
}

// --time without --spp renders until the time is up (well past the scene's 64 spp at this
// size) and stops after the pass during which it elapsed.
TEST_F(RenderCommandTest, TimeLimitStopsTheRender) {
    std::vector<std::string> arguments = tinyRender("timed.exr");
    arguments.insert(arguments.end(), {"--time", "0.4", "--stats", file("timed.json")});
    CommandOutcome outcome = run(arguments);
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    auto stats = readStats(file("timed.json"));
    double wall = std::stod(stats.at("wall_seconds").text);
    EXPECT_GE(wall, 0.4);  // (no upper bound: a timed assertion on a shared machine)
    EXPECT_GE(std::stoi(stats.at("spp").text), 1);
    EXPECT_TRUE(fs::exists(file("timed.exr")));
}

TEST_F(RenderCommandTest, BadInputFailsWithAClearMessage) {
    struct Case {
        std::vector<std::string> arguments;
        std::string expectedMessage;
    };
    const std::string missingScene = file("no-such-scene.xml");
    std::vector<Case> cases = {
        {{missingScene, "--out", file("a.exr")}, "'" + missingScene + "' does not exist"},
        {{folder_.string(), "--out", file("a.exr")}, "is not a regular file"},
        {{"--out", file("missing-folder/a.exr")},
         "the folder '" + file("missing-folder") + "' does not exist"},
        {{"--out", file("a.png")}, "--out '" + file("a.png") + "': the file name must end in .exr"},
        {{"--out", file("a.exr"), "--png", file("a.jpg")}, "must end in .png"},
        {{"--out", file("a.exr"), "--stats", file("missing/s.json")}, "does not exist"},
        {{"--out", file("a.exr"), "-D", "spp=4"}, "needs a scene file"},
    };
    for (const Case& c : cases) {
        CommandOutcome outcome = run(c.arguments);
        EXPECT_EQ(outcome.status, kExitFailure) << c.expectedMessage;
        EXPECT_EQ(outcome.messages.rfind("render: error: ", 0), 0u) << outcome.messages;
        EXPECT_NE(outcome.messages.find(c.expectedMessage), std::string::npos)
            << "expected '" << c.expectedMessage << "' in: " << outcome.messages;
        EXPECT_FALSE(fs::exists(file("a.exr")));
    }
}

TEST_F(RenderCommandTest, BrokenSceneFileIsAnErrorNamingTheFile) {
    std::string scene = file("broken.xml");
    std::ofstream(scene) << "<scene version=\"3.0.0\">\n  <shape type=\"obj\">\n</scene>\n";
    CommandOutcome outcome = run({scene, "--out", file("a.exr")});
    EXPECT_EQ(outcome.status, kExitFailure);
    EXPECT_NE(outcome.messages.find("broken.xml"), std::string::npos) << outcome.messages;
    EXPECT_FALSE(fs::exists(file("a.exr")));
}

// A shared scene through the Mitsuba loader with -D overrides; the loader's warnings (here:
// the scene asks for a custom integrator) are printed before the summary.
TEST_F(RenderCommandTest, RendersASharedSceneWithOverrides) {
    std::string scene = std::string(PG_SHARED_DIR) + "/scenes/cornell-box/scene.xml";
    CommandOutcome outcome =
        run({scene, "-D", "resx=12", "-D", "resy=8", "-D", "max_depth=3", "--spp", "1", "--out",
             file("shared.exr"), "--stats", file("shared.json"), "--backend", "cpu"});
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    EXPECT_NE(outcome.messages.find("render: warning: "), std::string::npos) << outcome.messages;
    Image image = readImage(file("shared.exr"));
    EXPECT_EQ(image.width, 12);
    EXPECT_EQ(image.height, 8);
    auto stats = readStats(file("shared.json"));
    EXPECT_EQ(stats.at("max_depth").text, "3");
    EXPECT_NE(stats.at("scene").text.find("cornell-box/scene.xml"), std::string::npos);
}

}  // namespace
}  // namespace pg
