// The path-guiding options of the render tool (host/render_cli.h): --guiding on|off and every
// --guide-* option into RenderCommandLine::guiding and on to RenderOptions, the range errors
// (each naming the option and the value), and the error for a --guide-* option while guiding
// stays off. Accepted boundary values must also pass the renderer's own validation.
#include "host/render_cli.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "host/guiding_options.h"
#include "host/render_command.h"

namespace pg {
namespace {

RenderCommandLine parse(const std::vector<std::string>& arguments) {
    return parseRenderCommandLine(arguments);
}

// Expects a CommandLineError whose message contains every fragment.
void expectError(const std::vector<std::string>& arguments,
                 const std::vector<std::string>& fragments) {
    try {
        parseRenderCommandLine(arguments);
        ADD_FAILURE() << "no error for arguments ending in '" << arguments.back() << "'";
    } catch (const CommandLineError& error) {
        const std::string message = error.what();
        for (const std::string& fragment : fragments) {
            EXPECT_NE(message.find(fragment), std::string::npos)
                << "message '" << message << "' lacks '" << fragment << "'";
        }
    }
}

// `--guiding on OPTION VALUE`: a guiding option given with guiding on.
RenderCommandLine parseGuided(const std::string& option, const std::string& value) {
    return parse({"--guiding", "on", option, value});
}
void expectGuidedError(const std::string& option, const std::string& value,
                       const std::string& expectation) {
    expectError({"--guiding", "on", option, value},
                {option + " expects " + expectation, "got '" + value + "'"});
}

TEST(RenderCliGuiding, OffByDefaultWithTheLibraryDefaults) {
    const RenderCommandLine line = parse({});
    const GuidingOptions defaults;
    EXPECT_FALSE(line.guiding.enabled);
    EXPECT_TRUE(line.guidingOptionGiven.empty());
    EXPECT_EQ(line.guiding.trainingSamplesPerPixel, defaults.trainingSamplesPerPixel);
    EXPECT_EQ(line.guiding.samplesPerIteration, defaults.samplesPerIteration);
    EXPECT_EQ(line.guiding.bsdfSelectionProbability, defaults.bsdfSelectionProbability);
    EXPECT_EQ(line.guiding.product, defaults.product);
    EXPECT_EQ(line.guiding.neeAwareTraining, defaults.neeAwareTraining);
    EXPECT_EQ(line.guiding.neeBurnInSamplesPerPixel, defaults.neeBurnInSamplesPerPixel);
    EXPECT_EQ(line.guiding.field.splitSampleThreshold, defaults.field.splitSampleThreshold);
    EXPECT_EQ(line.guiding.field.fit.maxLobes, defaults.field.fit.maxLobes);
    EXPECT_FALSE(makeRenderOptions(line, nullptr).guiding.enabled);
}

TEST(RenderCliGuiding, GuidingOnAndOffBothSpellings) {
    EXPECT_TRUE(parse({"--guiding", "on"}).guiding.enabled);
    EXPECT_TRUE(parse({"--guiding=on"}).guiding.enabled);
    EXPECT_FALSE(parse({"--guiding", "off"}).guiding.enabled);
    EXPECT_FALSE(parse({"--guiding", "on", "--guiding=off"}).guiding.enabled);  // last wins
    EXPECT_TRUE(makeRenderOptions(parse({"--guiding", "on"}), nullptr).guiding.enabled);
    expectError({"--guiding", "yes"}, {"--guiding expects 'on' or 'off', got 'yes'"});
    expectError({"--guiding"}, {"--guiding needs a value"});
}

TEST(RenderCliGuiding, EveryGuideOptionIsParsedAndPassedToTheRenderer) {
    const RenderCommandLine line = parse(
        {"--guiding", "on", "--guide-train-spp", "24", "--guide-iteration-spp", "3",
         "--guide-bsdf-prob", "0.3", "--guide-product", "bsdf", "--guide-nee-aware", "off",
         "--guide-burn-in", "6", "--guide-max-lobes", "8", "--guide-split", "0.7",
         "--guide-split-significance", "3.5", "--guide-weight-prior", "0.002",
         "--guide-em-steps", "3", "--guide-merge", "0.01", "--guide-tree-threshold", "5000",
         "--guide-scheme", "exponential", "--guide-parallax", "off", "--guide-splatting=off"});
    for (const GuidingOptions& guiding :
         {line.guiding, makeRenderOptions(line, nullptr).guiding}) {
        EXPECT_TRUE(guiding.enabled);
        EXPECT_EQ(guiding.trainingSamplesPerPixel, 24);
        EXPECT_EQ(guiding.samplesPerIteration, 3);
        EXPECT_FLOAT_EQ(guiding.bsdfSelectionProbability, 0.3f);
        EXPECT_FLOAT_EQ(guiding.resolvedBsdfSelectionProbability(), 0.3f);
        EXPECT_EQ(guiding.product, GuidingProduct::Bsdf);
        EXPECT_FALSE(guiding.neeAwareTraining);
        EXPECT_EQ(guiding.neeBurnInSamplesPerPixel, 6);
        EXPECT_EQ(guiding.field.fit.maxLobes, 8);
        EXPECT_LE(guiding.field.fit.initialLobes, 8) << "initial lobes may not exceed the max";
        EXPECT_FLOAT_EQ(guiding.field.fit.splitThreshold, 0.7f);
        EXPECT_FLOAT_EQ(guiding.field.fit.splitSignificance, 3.5f);
        EXPECT_FLOAT_EQ(guiding.field.fit.weightPrior, 0.002f);
        EXPECT_EQ(guiding.field.fit.incrementalEmSteps, 3);
        EXPECT_FLOAT_EQ(guiding.field.fit.mergeThreshold, 0.01f);
        EXPECT_EQ(guiding.field.splitSampleThreshold, 5000u);
        EXPECT_EQ(guiding.field.scheme, guiding::TrainingScheme::Exponential);
        EXPECT_FALSE(guiding.field.fit.parallax);
        EXPECT_FALSE(guiding.field.spatialSplatting);
        EXPECT_EQ(validateGuidingOptions(guiding), "");
    }
}

TEST(RenderCliGuiding, WordValuesAndOverrides) {
    EXPECT_EQ(parseGuided("--guide-product", "radiance").guiding.product,
              GuidingProduct::Radiance);
    EXPECT_EQ(parseGuided("--guide-product", "cosine").guiding.product, GuidingProduct::Cosine);
    EXPECT_EQ(parseGuided("--guide-product", "bsdf").guiding.product, GuidingProduct::Bsdf);
    EXPECT_EQ(parseGuided("--guide-scheme", "incremental").guiding.field.scheme,
              guiding::TrainingScheme::Incremental);
    EXPECT_TRUE(parseGuided("--guide-nee-aware", "on").guiding.neeAwareTraining);
    EXPECT_TRUE(parseGuided("--guide-parallax", "on").guiding.field.fit.parallax);
    EXPECT_TRUE(parseGuided("--guide-splatting", "on").guiding.field.spatialSplatting);
    EXPECT_TRUE(parseGuided("--guide-overlap", "on").guiding.overlapTraining);
    EXPECT_FALSE(parseGuided("--guide-overlap", "off").guiding.overlapTraining);
    EXPECT_FALSE(parse({"--guiding", "on"}).guiding.overlapTraining);
    // The default alpha follows the product (Sec. 5): 0.25 for bsdf, 0.5 otherwise.
    EXPECT_FLOAT_EQ(
        parseGuided("--guide-product", "bsdf").guiding.resolvedBsdfSelectionProbability(), 0.25f);
    EXPECT_FLOAT_EQ(
        parseGuided("--guide-product", "radiance").guiding.resolvedBsdfSelectionProbability(),
        0.5f);
    // A later occurrence overrides an earlier one; the order relative to --guiding is free.
    const RenderCommandLine line = parse({"--guide-train-spp=4", "--guide-train-spp", "9",
                                          "--guiding", "on"});
    EXPECT_EQ(line.guiding.trainingSamplesPerPixel, 9);
    EXPECT_TRUE(line.guiding.enabled);
    // Max lobes above the initial count keeps the initial count.
    const GuidingOptions defaults;
    EXPECT_EQ(parseGuided("--guide-max-lobes", "32").guiding.field.fit.initialLobes,
              defaults.field.fit.initialLobes);
    EXPECT_EQ(parseGuided("--guide-max-lobes", "1").guiding.field.fit.initialLobes, 1);
}

TEST(RenderCliGuiding, LaterMaxLobesOverridesAnEarlierOneCompletely) {
    // render_cli.h: "A later occurrence of the same option overrides an earlier one". The
    // initial lobe count that --guide-max-lobes lowers must therefore not keep an earlier
    // occurrence's value: "--guide-max-lobes 8 --guide-max-lobes 32" is "--guide-max-lobes 32".
    const RenderCommandLine once = parseGuided("--guide-max-lobes", "32");
    const RenderCommandLine twice =
        parse({"--guiding", "on", "--guide-max-lobes", "8", "--guide-max-lobes", "32"});
    EXPECT_EQ(twice.guiding.field.fit.maxLobes, 32);
    EXPECT_EQ(twice.guiding.field.fit.initialLobes, once.guiding.field.fit.initialLobes)
        << "the first --guide-max-lobes 8 left initialLobes at 8";
}

TEST(RenderCliGuiding, BoundaryValuesAreAcceptedAndValid) {
    struct Case {
        const char* option;
        const char* value;
    };
    const Case cases[] = {{"--guide-train-spp", "0"},        {"--guide-iteration-spp", "1"},
                          {"--guide-bsdf-prob", "0.001"},    {"--guide-bsdf-prob", "1"},
                          {"--guide-burn-in", "0"},          {"--guide-max-lobes", "1"},
                          {"--guide-max-lobes", "32"},       {"--guide-split", "1e-6"},
                          {"--guide-merge", "0"},            {"--guide-tree-threshold", "1"},
                          {"--guide-split-significance", "0"}, {"--guide-weight-prior", "0"},
                          {"--guide-weight-prior", "1"},     {"--guide-em-steps", "0"},
                          {"--guide-em-steps", "100"}};
    for (const Case& c : cases) {
        const RenderCommandLine line = parseGuided(c.option, c.value);
        EXPECT_EQ(validateGuidingOptions(line.guiding), "") << c.option << " " << c.value;
    }
    EXPECT_EQ(parseGuided("--guide-train-spp", "0").guiding.trainingSamplesPerPixel, 0);
    EXPECT_FLOAT_EQ(parseGuided("--guide-bsdf-prob", "1").guiding.bsdfSelectionProbability, 1.0f);
    EXPECT_EQ(parseGuided("--guide-tree-threshold", "9223372036854775807")
                  .guiding.field.splitSampleThreshold,
              9223372036854775807ull);
}

TEST(RenderCliGuiding, OutOfRangeValuesAreRejectedWithOptionAndValue) {
    expectGuidedError("--guide-train-spp", "-1", "a non-negative integer");
    expectGuidedError("--guide-train-spp", "abc", "a non-negative integer");
    expectGuidedError("--guide-train-spp", "99999999999", "a non-negative integer");
    expectGuidedError("--guide-iteration-spp", "0", "a positive integer");
    expectGuidedError("--guide-iteration-spp", "2.5", "a positive integer");
    for (const char* alpha : {"0", "0.0005", "1.5", "-0.5", "nan", "inf", "x", "0.5x", ""}) {
        expectGuidedError("--guide-bsdf-prob", alpha, "a probability in [0.001, 1]");
    }
    expectGuidedError("--guide-product", "glossy", "radiance, cosine or bsdf");
    expectGuidedError("--guide-product", "Cosine", "radiance, cosine or bsdf");
    expectGuidedError("--guide-nee-aware", "yes", "'on' or 'off'");
    expectGuidedError("--guide-burn-in", "-2", "a non-negative integer");
    expectGuidedError("--guide-max-lobes", "0", "an integer in 1..32");
    expectGuidedError("--guide-max-lobes", "33", "an integer in 1..32");
    expectGuidedError("--guide-split", "0", "a positive number");
    expectGuidedError("--guide-split", "-1", "a positive number");
    expectGuidedError("--guide-split", "inf", "a positive number");
    expectGuidedError("--guide-split", "1e-9", "a positive number");
    expectGuidedError("--guide-split-significance", "-1", "a number in 0..1000");
    expectGuidedError("--guide-split-significance", "nan", "a number in 0..1000");
    expectGuidedError("--guide-weight-prior", "-0.01", "a number in 0..1");
    expectGuidedError("--guide-weight-prior", "2", "a number in 0..1");
    expectGuidedError("--guide-em-steps", "-1", "an integer in 0..100");
    expectGuidedError("--guide-em-steps", "101", "an integer in 0..100");
    expectGuidedError("--guide-em-steps", "1.5", "an integer in 0..100");
    expectGuidedError("--guide-merge", "-0.1", "a number >= 0");
    expectGuidedError("--guide-merge", "nan", "a number >= 0");
    expectGuidedError("--guide-tree-threshold", "0", "a positive integer");
    expectGuidedError("--guide-tree-threshold", "-5", "a positive integer");
    expectGuidedError("--guide-scheme", "batch", "incremental or exponential");
    expectGuidedError("--guide-parallax", "1", "'on' or 'off'");
    expectGuidedError("--guide-splatting", "true", "'on' or 'off'");
    expectGuidedError("--guide-overlap", "yes", "'on' or 'off'");
    // A missing value and an unknown --guide-* name.
    expectError({"--guiding", "on", "--guide-train-spp"}, {"--guide-train-spp needs a value"});
    expectError({"--guiding", "on", "--guide-lobes", "4"}, {"unknown option '--guide-lobes'"});
}

TEST(RenderCliGuiding, GuideOptionsWithoutGuidingOnAreAnError) {
    const char* const options[][2] = {
        {"--guide-train-spp", "8"},      {"--guide-iteration-spp", "2"},
        {"--guide-bsdf-prob", "0.5"},    {"--guide-product", "radiance"},
        {"--guide-nee-aware", "off"},    {"--guide-burn-in", "2"},
        {"--guide-max-lobes", "4"},      {"--guide-split", "0.4"},
        {"--guide-merge", "0.02"},       {"--guide-tree-threshold", "100"},
        {"--guide-scheme", "incremental"}, {"--guide-parallax", "on"},
        {"--guide-splatting", "on"},     {"--guide-overlap", "on"},
        {"--guide-train-time", "2"},     {"--guide-split-significance", "1"},
        {"--guide-weight-prior", "0.01"}, {"--guide-em-steps", "2"}};
    for (const auto& option : options) {
        const std::string name = option[0];
        expectError({name, option[1]}, {name, "has no effect without --guiding on"});
        expectError({"--guiding", "off", name, option[1]},
                    {name, "has no effect without --guiding on"});
        expectError({"--guiding", "on", name, option[1], "--guiding", "off"},
                    {name, "without --guiding on"});
        EXPECT_NO_THROW(parse({name, option[1], "--guiding", "on"})) << name;
    }
}

TEST(RenderCliGuiding, GuidedRenderRunsEndToEndAndSummarisesTheTraining) {
    namespace fs = std::filesystem;
    const fs::path folder = fs::path(PG_BINARY_DIR) / "frontend_test_output" / "guided_cli";
    fs::remove_all(folder);
    fs::create_directories(folder);
    const std::string exr = (folder / "guided.exr").string();
    const RenderCommandLine line =
        parse({"--res", "12x12", "--spp", "2", "--threads", "2", "--max-depth", "4", "--out",
               exr, "--guiding", "on", "--guide-train-spp", "6", "--guide-iteration-spp", "4",
               "--guide-tree-threshold", "200", "--backend", "cpu"});
    std::ostringstream out, messages;
    RenderCommandIo io;
    io.out = &out;
    io.messages = &messages;
    EXPECT_EQ(runRenderCommand(line, io), kExitSuccess) << messages.str();
    EXPECT_TRUE(fs::exists(exr));
    const std::string summary = out.str();
    EXPECT_NE(summary.find("guiding: 6 training spp in 2 iterations"), std::string::npos)
        << summary;
    EXPECT_NE(summary.find("of render vertices guided"), std::string::npos) << summary;
    fs::remove_all(folder);
}

TEST(RenderCliGuiding, UsageListsEveryGuidingOption) {
    const std::string usage = renderUsage("render");
    for (const char* option :
         {"--guiding on|off", "--guide-train-spp", "--guide-iteration-spp", "--guide-bsdf-prob",
          "--guide-product", "--guide-nee-aware", "--guide-burn-in", "--guide-max-lobes",
          "--guide-split", "--guide-merge", "--guide-tree-threshold", "--guide-scheme",
          "--guide-parallax", "--guide-splatting", "--guide-overlap", "--guide-train-time",
          "--guide-train-share", "--guide-split-significance", "--guide-weight-prior",
          "--guide-em-steps"}) {
        EXPECT_NE(usage.find(option), std::string::npos) << option;
    }
}

}  // namespace
}  // namespace pg
