// Command-line parsing of the render tool: every flag, both spellings, and the errors.
#include "host/render_cli.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pg {
namespace {

RenderCommandLine parse(std::vector<std::string> arguments) {
    return parseRenderCommandLine(arguments);
}

// Expects a CommandLineError whose message contains `fragment`.
void expectError(std::vector<std::string> arguments, const std::string& fragment) {
    try {
        parseRenderCommandLine(arguments);
        FAIL() << "no error for arguments ending in '" << arguments.back() << "'";
    } catch (const CommandLineError& error) {
        EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos)
            << "message: " << error.what();
    }
}

TEST(RenderCli, NoArgumentsMeansBuiltInSceneAndSceneSettings) {
    RenderCommandLine line = parse({});
    EXPECT_TRUE(line.scenePath.empty());
    EXPECT_EQ(line.samplesPerPixel, -1);
    EXPECT_EQ(line.timeLimitSeconds, 0.0);
    EXPECT_EQ(line.exrPath, "render.exr");
    EXPECT_TRUE(line.pngPath.empty());
    EXPECT_EQ(line.seed, -1);
    EXPECT_EQ(line.threads, 0);
    EXPECT_EQ(line.maxDepth, -2);
    EXPECT_EQ(line.filmWidth, 0);
    EXPECT_EQ(line.russianRoulette, -1);
    EXPECT_FALSE(line.varianceLayer || line.albedoLayer || line.normalLayer);
    EXPECT_TRUE(line.statsPath.empty());
    EXPECT_TRUE(line.parameters.empty());
    EXPECT_FALSE(line.showHelp);
}

TEST(RenderCli, TheSetupScriptsFlagsAreAccepted) {
    // tools/setup.sh render runs exactly this.
    RenderCommandLine line =
        parse({"--out", "out/cornell-box.exr", "--png", "out/cornell-box.png"});
    EXPECT_EQ(line.exrPath, "out/cornell-box.exr");
    EXPECT_EQ(line.pngPath, "out/cornell-box.png");
    EXPECT_TRUE(line.scenePath.empty());
}

TEST(RenderCli, EveryOptionIsParsed) {
    RenderCommandLine line = parse(
        {"scene.xml", "--spp",  "32",     "--time", "2.5",       "--out",    "a.exr",
         "--png",     "a.png",  "--seed", "7",      "--threads", "2",        "--max-depth",
         "-1",        "--res",  "64x48",  "--rr",   "off",       "--layers", "variance,normal",
         "--stats",   "s.json", "-D",     "spp=4",  "-Dresx=10"});
    EXPECT_EQ(line.scenePath, "scene.xml");
    EXPECT_EQ(line.samplesPerPixel, 32);
    EXPECT_DOUBLE_EQ(line.timeLimitSeconds, 2.5);
    EXPECT_EQ(line.exrPath, "a.exr");
    EXPECT_EQ(line.pngPath, "a.png");
    EXPECT_EQ(line.seed, 7);
    EXPECT_EQ(line.threads, 2);
    EXPECT_EQ(line.maxDepth, -1);
    EXPECT_EQ(line.filmWidth, 64);
    EXPECT_EQ(line.filmHeight, 48);
    EXPECT_EQ(line.russianRoulette, 0);
    EXPECT_TRUE(line.varianceLayer);
    EXPECT_FALSE(line.albedoLayer);
    EXPECT_TRUE(line.normalLayer);
    EXPECT_EQ(line.statsPath, "s.json");
    ASSERT_EQ(line.parameters.size(), 2u);
    EXPECT_EQ(line.parameters.at("spp"), "4");
    EXPECT_EQ(line.parameters.at("resx"), "10");
}

TEST(RenderCli, EqualsFormLaterOccurrencesAndHelp) {
    RenderCommandLine line = parse({"--spp=8", "--spp", "16", "--rr=on", "-D", "a=b=c", "-h"});
    EXPECT_EQ(line.samplesPerPixel, 16);
    EXPECT_EQ(line.russianRoulette, 1);
    EXPECT_EQ(line.parameters.at("a"), "b=c");  // only the first '=' separates
    EXPECT_TRUE(line.showHelp);
    EXPECT_TRUE(parse({"--help"}).showHelp);
    EXPECT_EQ(parse({"-D", "empty="}).parameters.at("empty"), "");
}

TEST(RenderCli, MakeRenderOptionsCarriesEveryField) {
    std::atomic<bool> cancel{false};
    RenderCommandLine line = parse({"--spp", "3", "--time", "1", "--threads", "1", "--seed", "9",
                                    "--max-depth", "4", "--rr", "off", "--layers", "albedo"});
    RenderOptions options = makeRenderOptions(line, &cancel);
    EXPECT_EQ(options.samplesPerPixel, 3);
    EXPECT_DOUBLE_EQ(options.timeLimitSeconds, 1.0);
    EXPECT_EQ(options.threads, 1);
    EXPECT_EQ(options.seed, 9);
    EXPECT_EQ(options.maxDepth, 4);
    EXPECT_EQ(options.russianRoulette, 0);
    EXPECT_FALSE(options.computeVariance);
    EXPECT_TRUE(options.computeAlbedo);
    EXPECT_FALSE(options.computeNormal);
    EXPECT_EQ(options.cancel, &cancel);
}

TEST(RenderCli, BadNumbersAreRejectedWithTheValue) {
    expectError({"--spp", "abc"}, "--spp expects a positive integer, got 'abc'");
    expectError({"--spp", "0"}, "got '0'");
    expectError({"--spp", "-3"}, "got '-3'");
    expectError({"--spp", "12x"}, "got '12x'");
    expectError({"--spp", "99999999999"}, "got '99999999999'");
    expectError({"--time", "0"}, "--time expects a positive number of seconds, got '0'");
    expectError({"--time", "nan"}, "got 'nan'");
    expectError({"--time", "inf"}, "got 'inf'");
    expectError({"--time", "-1"}, "got '-1'");
    expectError({"--seed", "-5"}, "--seed expects a non-negative integer, got '-5'");
    expectError({"--threads", "-1"}, "--threads expects");
    expectError({"--max-depth", "-2"}, "--max-depth expects");
    expectError({"--max-depth", "x"}, "--max-depth expects -1 (unbounded) or a path depth >= 0");
    EXPECT_EQ(parse({"--max-depth", "0"}).maxDepth, 0);
}

TEST(RenderCli, BadResolutionsRejected) {
    expectError({"--res", "256"}, "--res expects WIDTHxHEIGHT");
    expectError({"--res", "0x10"}, "got '0x10'");
    expectError({"--res", "10x"}, "got '10x'");
    expectError({"--res", "x10"}, "got 'x10'");
    expectError({"--res", "10x-4"}, "got '10x-4'");
    expectError({"--res", "100000x10"}, "got '100000x10'");
    RenderCommandLine line = parse({"--res", "3X5"});
    EXPECT_EQ(line.filmWidth, 3);
    EXPECT_EQ(line.filmHeight, 5);
}

TEST(RenderCli, BadWordsAndListsRejected) {
    expectError({"--rr", "yes"}, "--rr expects 'on' or 'off', got 'yes'");
    expectError({"--layers", "depth"}, "unknown layer 'depth'");
    expectError({"--layers", "depth"}, "(known: variance, albedo, normal, m2)");
    expectError({"--layers", "albedo,,normal"}, "unknown layer ''");
    expectError({"--layers", "albedo,"}, "empty layer name");
    expectError({"--layers="}, "empty value");
    expectError({"-D", "novalue"}, "-D expects name=value, got 'novalue'");
    expectError({"-D", "=5"}, "got '=5'");
    expectError({"-D"}, "-D needs name=value");
    expectError({"--out="}, "--out expects a file name");
}

TEST(RenderCli, StructuralErrors) {
    expectError({"--bogus"}, "unknown option '--bogus'");
    expectError({"--bogus=3"}, "unknown option '--bogus'");
    expectError({"-x"}, "unknown option '-x'");
    expectError({"--spp"}, "--spp needs a value");
    expectError({"a.xml", "b.xml"}, "more than one scene file given: 'a.xml' and 'b.xml'");
    expectError({""}, "empty scene file name");
}

TEST(RenderCli, UsageMentionsEveryOption) {
    std::string usage = renderUsage("render");
    for (const char* option :
         {"--spp", "--time", "--out", "--png", "--seed", "--threads", "--max-depth", "--res",
          "--rr", "--layers", "--stats", "-D", "--help"}) {
        EXPECT_NE(usage.find(option), std::string::npos) << option;
    }
    EXPECT_EQ(usage.rfind("usage: render", 0), 0u);
}

}  // namespace
}  // namespace pg

namespace pg {
namespace {

TEST(RenderCli, BackendAndDevice) {
    EXPECT_EQ(parse({}).backend, RenderBackendKind::Auto);
    EXPECT_TRUE(parse({}).device.empty());
    RenderCommandLine line = parse({"--backend", "cpu", "--device=llvm"});
    EXPECT_EQ(line.backend, RenderBackendKind::Cpu);
    EXPECT_EQ(line.device, "llvm");
    EXPECT_EQ(parse({"--backend=vulkan", "--device", "1"}).backend, RenderBackendKind::Vulkan);
    EXPECT_EQ(parse({"--backend", "vulkan", "--backend", "auto"}).backend,
              RenderBackendKind::Auto);
    const RenderOptions options = makeRenderOptions(line, nullptr);
    EXPECT_EQ(options.backend, RenderBackendKind::Cpu);
    EXPECT_EQ(options.device, "llvm");
    expectError({"--backend", "gpu"}, "--backend expects auto, vulkan or cpu, got 'gpu'");
    expectError({"--device="}, "--device expects a device index or a part of its name");
    EXPECT_NE(renderUsage("render").find("--backend"), std::string::npos);
    EXPECT_NE(renderUsage("render").find("--device"), std::string::npos);
}

TEST(RenderCli, SimdLevel) {
    EXPECT_FALSE(parse({}).simd.has_value());
    EXPECT_EQ(parse({"--simd", "scalar"}).simd, guiding::SimdLevel::Scalar);
    EXPECT_EQ(parse({"--simd=sse4"}).simd, guiding::SimdLevel::Sse4);
    EXPECT_EQ(parse({"--simd", "avx2"}).simd, guiding::SimdLevel::Avx2);
    EXPECT_EQ(makeRenderOptions(parse({"--simd", "scalar"}), nullptr).simd,
              guiding::SimdLevel::Scalar);
    expectError({"--simd", "avx512"}, "--simd expects scalar, sse4 or avx2, got 'avx512'");
    EXPECT_NE(renderUsage("render").find("--simd"), std::string::npos);
}

}  // namespace
}  // namespace pg
