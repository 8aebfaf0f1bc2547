// Rendering in pieces through the render tool's own code path (issue #12): --save-field,
// --load-field, --sample-range and the merge (host/film_shard_merge.h, tools/merge.cpp's
// core). The merge of shards of unequal size, in any order, is bit for bit the single render;
// fields and shards of another scene, other settings, seeds or fields are refused by name.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "guiding/field_io.h"
#include "guiding/sample_files.h"
#include "host/film_shard_file.h"
#include "host/film_shard_merge.h"
#include "host/render_cli.h"
#include "frontend/render_command_runner.h"
#include "host/render_command.h"
#include "host/render_fingerprint.h"
#include "scenes/io/image_io.h"

namespace pg {
namespace {

namespace fs = std::filesystem;

using Outcome = test::CommandOutcome;

class RenderShardsTest : public test::OutputFolderTest {
protected:
    RenderShardsTest() : OutputFolderTest("shard_test_output") {}

    Outcome run(const std::vector<std::string>& arguments) {
        return test::runRenderArguments(arguments);
    }

    // The built-in Cornell box, tiny, on the CPU path, with every layer.
    std::vector<std::string> base(const std::string& exr, int threads = 2) const {
        return {"--res",    "16x12", "--threads", std::to_string(threads), "--max-depth", "4",
                "--seed",   "3",     "--layers",  "variance,albedo,normal", "--backend",  "cpu",
                "--out",    file(exr)};
    }
    // Training only, into field.pgf, with base()'s render settings (no image, no layers).
    std::vector<std::string> trainOnly() const {
        return {"--res",  "16x12", "--threads", "2",           "--max-depth",        "4",
                "--seed", "3",     "--backend", "cpu",         "--spp",              "0",
                "--save-field", file("field.pgf")};
    }
    static std::vector<std::string> guided() {
        return {"--guiding", "on", "--guide-train-spp", "8", "--guide-iteration-spp", "4"};
    }
    static std::vector<std::string> plus(std::vector<std::string> a,
                                         const std::vector<std::string>& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
    }

    // Every float of R, G, B and the layers of two EXRs, bit for bit.
    static void expectSameBits(const std::string& a, const std::string& b) {
        const Image imageA = readImage(a), imageB = readImage(b);
        ASSERT_EQ(imageA.rgb.size(), imageB.rgb.size());
        EXPECT_EQ(std::memcmp(imageA.rgb.data(), imageB.rgb.data(), imageA.rgb.size() * 4), 0);
        const auto layersA = readExrLayers(a), layersB = readExrLayers(b);
        ASSERT_EQ(layersA.size(), 3u) << a;
        ASSERT_EQ(layersB.size(), 3u) << b;
        for (size_t i = 0; i < layersA.size(); ++i) {
            EXPECT_EQ(layersA[i].name, layersB[i].name);
            ASSERT_EQ(layersA[i].values.size(), layersB[i].values.size());
            EXPECT_EQ(std::memcmp(layersA[i].values.data(), layersB[i].values.data(),
                                  layersA[i].values.size() * 4),
                      0)
                << layersA[i].name;
        }
    }

    FilmShard mergeFiles(const std::vector<std::string>& names) {
        std::vector<NamedFilmShard> shards;
        for (const std::string& name : names) shards.push_back({name, readFilmShard(file(name))});
        return mergeFilmShards(std::move(shards));
    }

    // The message of the std::runtime_error `action` throws ("" when it throws none).
    static std::string errorOf(const std::function<void()>& action) {
        try {
            action();
        } catch (const std::runtime_error& error) {
            return error.what();
        }
        return "";
    }

    static std::string mergeError(std::vector<NamedFilmShard> shards) {
        return errorOf([&] { mergeFilmShards(std::move(shards)); });
    }

};

TEST_F(RenderShardsTest, UnguidedShardsOfUnequalSizeMergeIntoTheSingleRenderInAnyOrder) {
    ASSERT_EQ(run(plus(base("single.exr"), {"--spp", "9"})).status, kExitSuccess);
    // Shards on other thread counts: the image does not depend on them.
    ASSERT_EQ(run(plus(base("a.exr", 1), {"--sample-range", "0:2"})).status, kExitSuccess);
    ASSERT_EQ(run(plus(base("b.exr", 2), {"--sample-range", "2:7"})).status, kExitSuccess);
    ASSERT_EQ(run(plus(base("c.exr", 3), {"--sample-range", "7:9"})).status, kExitSuccess);
    for (const std::vector<std::string>& order :
         {std::vector<std::string>{"c.exr", "a.exr", "b.exr"},
          std::vector<std::string>{"b.exr", "c.exr", "a.exr"}}) {
        const FilmShard merged = mergeFiles(order);
        EXPECT_EQ(merged.sampleRangeBegin, 0);
        EXPECT_EQ(merged.sampleRangeEnd, 9);
        writeFilmShard(file("merged.exr"), merged);
        expectSameBits(file("merged.exr"), file("single.exr"));
    }
    // The merge program's streaming path (headers first, one shard's sums at a time).
    std::vector<std::string> paths = {file("b.exr"), file("a.exr"), file("c.exr")};
    writeFilmShard(file("streamed.exr"), mergeFilmShardFiles(paths));
    expectSameBits(file("streamed.exr"), file("single.exr"));
    // A merged file is a shard again: (a + b) + c is the same image.
    writeFilmShard(file("ab.exr"), mergeFiles({"a.exr", "b.exr"}));
    writeFilmShard(file("abc.exr"), mergeFiles({"ab.exr", "c.exr"}));
    expectSameBits(file("abc.exr"), file("single.exr"));
    // The shard records its range, spp and identity.
    const FilmShard b = readFilmShard(file("b.exr"));
    EXPECT_EQ(b.sampleRangeBegin, 2);
    EXPECT_EQ(b.sampleRangeEnd, 7);
    EXPECT_EQ(b.sums.passes, 5u);
    EXPECT_EQ(b.identity.at("setting.seed"), "3");
    EXPECT_EQ(b.identity.at("setting.film"), "16x12");
    EXPECT_EQ(b.identity.at("field"), "none");
    EXPECT_EQ(b.identity.at("backend"), "cpu");
    EXPECT_FALSE(b.identity.at("simd").empty());
    EXPECT_EQ(b.identity.at("scene").size(), 16u);
}

TEST_F(RenderShardsTest, GuidedShardsWithTheSavedFieldMergeIntoTheRunThatTrainedIt) {
    // One run trains, saves the field and renders 6 spp; shards rendered with the saved field
    // merge into exactly its image.
    const Outcome trained = run(plus(plus(base("single.exr"), guided()),
                                     {"--spp", "6", "--save-field", file("field.pgf")}));
    ASSERT_EQ(trained.status, kExitSuccess) << trained.messages;
    ASSERT_TRUE(fs::exists(file("field.pgf")));
    const std::vector<std::string> shard = plus(guided(), {"--load-field", file("field.pgf")});
    ASSERT_EQ(run(plus(plus(base("s0.exr"), shard), {"--sample-range", "0:1"})).status, 0);
    ASSERT_EQ(run(plus(plus(base("s1.exr", 1), shard), {"--sample-range", "1:5"})).status, 0);
    const Outcome last = run(plus(plus(base("s2.exr"), shard), {"--sample-range", "5:6"}));
    ASSERT_EQ(last.status, kExitSuccess) << last.messages;
    EXPECT_NE(last.out.find("field loaded from"), std::string::npos) << last.out;
    writeFilmShard(file("merged.exr"), mergeFiles({"s2.exr", "s0.exr", "s1.exr"}));
    expectSameBits(file("merged.exr"), file("single.exr"));
    // And --load-field with --spp renders the same image as the training run.
    ASSERT_EQ(run(plus(plus(base("loaded.exr"), shard), {"--spp", "6"})).status, 0);
    expectSameBits(file("loaded.exr"), file("single.exr"));
}

// --save-training-samples writes each iteration's samples as one batch of a .pgs file; fed to a
// field of the same configuration (what pg_train does), they train the very field the render
// saved, bit for bit.
TEST_F(RenderShardsTest, SavedTrainingSamplesRetrainTheSavedField) {
    const Outcome outcome = run(plus(plus(trainOnly(), guided()),
                                     {"--save-training-samples", file("samples.pgs")}));
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    EXPECT_NE(outcome.out.find("training samples in 2 batches"), std::string::npos) << outcome.out;
    EXPECT_FALSE(fs::exists(file("samples.pgs.records")));
    const guiding::TrainingSampleFile samples = guiding::readTrainingSampleFile(file("samples.pgs"));
    ASSERT_EQ(samples.batches.size(), 2u);  // 8 training spp, 4 per iteration
    EXPECT_GT(samples.batches[0].size(), 16u * 12u);
    const guiding::Field saved = guiding::loadField(file("field.pgf"), 1);
    guiding::FieldConfig config = saved.config();
    config.threads = 1;
    guiding::Field retrained(saved.sceneBounds(), config);
    for (const auto& batch : samples.batches) {
        retrained.addSamples(batch);
        retrained.update();
    }
    EXPECT_EQ(guiding::serializeField(retrained), guiding::serializeField(saved));
    // Only with training, and not with a loaded field.
    EXPECT_THROW(parseRenderCommandLine({"--save-training-samples", "s.pgs"}), CommandLineError);
    EXPECT_THROW(parseRenderCommandLine({"--guiding", "on", "--save-training-samples", "s.pgs",
                                         "--load-field", "f.pgf"}),
                 CommandLineError);
    // It allows --spp 0 (train only) on its own.
    EXPECT_EQ(parseRenderCommandLine({"--guiding", "on", "--spp", "0", "--save-training-samples",
                                      "s.pgs"})
                  .samplesPerPixel,
              0);
}

TEST_F(RenderShardsTest, TrainOnlyWritesTheFieldAndNoImage) {
    const Outcome outcome = run(plus(plus(trainOnly(), guided()), {"--out", file("none.exr")}));
    ASSERT_EQ(outcome.status, kExitSuccess) << outcome.messages;
    EXPECT_NE(outcome.out.find("trained the field"), std::string::npos) << outcome.out;
    EXPECT_FALSE(fs::exists(file("none.exr")));
    std::string provenance;
    guiding::loadField(file("field.pgf"), -1, &provenance);
    EXPECT_NE(provenance.find("training_passes=8\n"), std::string::npos) << provenance;
    EXPECT_NE(provenance.find("setting.guide_train_spp=8\n"), std::string::npos) << provenance;
    EXPECT_NE(provenance.find("setting.film=16x12\n"), std::string::npos) << provenance;
}

// A field saved by a build that predates a setting was trained with that setting's old
// behaviour: its provenance matches a render that asks for it, not one with today's default.
TEST(FieldProvenance, SettingsAddedLaterCountAsWhatOlderBuildsDid) {
    const Provenance saved = {{"scene", "abc"}, {"setting.guide_max_lobes", "32"}};
    Provenance current = saved;
    current["setting.guide_prune_share"] = "0";
    current["setting.guide_incremental_em_steps"] = "0";
    current["setting.guide_split_significance"] = "0";
    EXPECT_EQ(provenanceMismatch(saved, current, "old.pgf"), "");
    current["setting.guide_prune_share"] = "0.00499999989";
    EXPECT_NE(provenanceMismatch(saved, current, "old.pgf")
                  .find("guide_prune_share 0 (this render: 0.00499999989)"),
              std::string::npos);
    // Any other missing setting is named as missing.
    current = saved;
    current["setting.guide_splatting"] = "on";
    EXPECT_NE(provenanceMismatch(saved, current, "old.pgf").find("guide_splatting (none)"),
              std::string::npos);
}

TEST_F(RenderShardsTest, AFieldOfAnotherSceneOrOtherSettingsIsRefused) {
    ASSERT_EQ(run(plus(trainOnly(), guided())).status, kExitSuccess);
    const std::vector<std::string> load = {"--load-field", file("field.pgf"), "--spp", "2"};
    // Other guiding settings: named with both values.
    Outcome outcome = run(plus(plus(plus(base("x.exr"), guided()), {"--guide-max-lobes", "8"}),
                               load));
    EXPECT_EQ(outcome.status, kExitFailure);
    EXPECT_NE(outcome.messages.find("trained with other settings: guide_initial_lobes 16 (this "
                                    "render: 8), guide_max_lobes 32 (this render: 8)"),
              std::string::npos)
        << outcome.messages;
    // The split test's significance is a setting of its own.
    outcome = run(plus(plus(plus(base("x.exr"), guided()), {"--guide-split-significance", "0"}),
                       load));
    EXPECT_NE(outcome.messages.find("guide_split_significance 2 (this render: 0)"),
              std::string::npos)
        << outcome.messages;
    // Another seed.
    outcome = run(plus(plus(plus(base("x.exr"), guided()), {"--seed", "4"}), load));
    EXPECT_NE(outcome.messages.find("seed 3 (this render: 4)"), std::string::npos)
        << outcome.messages;
    // Another scene: a shipped scene file instead of the built-in box.
    const std::string otherScene =
        std::string(PG_SOURCE_DIR) + "/scenes/guiding/box_light_facing_ceiling.xml";
    outcome = run(plus(plus(plus({otherScene}, base("x.exr")), guided()), load));
    EXPECT_EQ(outcome.status, kExitFailure);
    EXPECT_NE(outcome.messages.find("was trained for another scene"), std::string::npos)
        << outcome.messages;
    EXPECT_NE(outcome.messages.find("box_light_facing_ceiling.xml"), std::string::npos)
        << outcome.messages;
    EXPECT_FALSE(fs::exists(file("x.exr")));
}

TEST_F(RenderShardsTest, TheSceneFingerprintCoversIncludedFiles) {
    const auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(file(name)) << text;
        return file(name);
    };
    Scene scene;
    scene.sourcePath = write("main.xml", "<scene version=\"3.0.0\"/>");
    scene.sourceFiles = {write("part.xml", "<bsdf type=\"diffuse\"/>")};
    const std::string before = sceneFingerprint(scene, {});
    write("part.xml", "<bsdf type=\"conductor\"/>");
    EXPECT_NE(sceneFingerprint(scene, {}), before);
    EXPECT_NE(sceneFingerprint(scene, {{"x", "1"}}), sceneFingerprint(scene, {}));
    fs::remove(file("part.xml"));
    const std::string error = errorOf([&] { sceneFingerprint(scene, {}); });
    EXPECT_NE(error.find("part.xml"), std::string::npos) << error;
}

TEST_F(RenderShardsTest, MergeRefusesOverlapsGapsAndShardsOfOtherRenders) {
    ASSERT_EQ(run(plus(base("a.exr"), {"--sample-range", "0:2"})).status, 0);
    ASSERT_EQ(run(plus(base("b.exr"), {"--sample-range", "1:3"})).status, 0);
    ASSERT_EQ(run(plus(base("c.exr"), {"--sample-range", "4:5"})).status, 0);
    ASSERT_EQ(run(plus(plus(base("d.exr"), {"--seed", "9"}), {"--sample-range", "2:4"})).status,
              0);
    auto shard = [&](const std::string& name) {
        return NamedFilmShard{name, readFilmShard(file(name))};
    };
    EXPECT_EQ(mergeError({shard("b.exr"), shard("a.exr")}),
              "overlapping sample ranges: a.exr (0:2) and b.exr (1:3)");
    EXPECT_EQ(mergeError({shard("c.exr"), shard("a.exr")}),
              "gap in the sample ranges: samples 2..3 are in no shard (between a.exr (0:2) and "
              "c.exr (4:5))");
    EXPECT_NE(mergeError({shard("a.exr"), shard("d.exr")}).find("d.exr and a.exr are shards of "
                                                                "different renders: setting.seed "
                                                                "9 vs 3"),
              std::string::npos);
    // Samples computed by another backend (or SIMD level) are other numbers: refused.
    NamedFilmShard otherBackend = shard("b.exr");
    otherBackend.shard.identity["backend"] = "vulkan: llvmpipe";
    otherBackend.shard.sampleRangeBegin = 2;
    otherBackend.shard.sampleRangeEnd = 4;
    EXPECT_NE(mergeError({shard("a.exr"), otherBackend}).find("backend vulkan: llvmpipe vs cpu"),
              std::string::npos);
    NamedFilmShard otherField = shard("c.exr");
    otherField.shard.identity["field"] = "0123456789abcdef";
    otherField.shard.sampleRangeBegin = 2;
    otherField.shard.sampleRangeEnd = 3;
    otherField.shard.sums.passes = 1;
    EXPECT_NE(mergeError({shard("a.exr"), otherField}).find("another guiding field"),
              std::string::npos);
    // Other layers: a shard without the variance layer does not fit.
    ASSERT_EQ(run({"--res", "16x12", "--threads", "2", "--max-depth", "4", "--seed", "3",
                   "--backend", "cpu", "--out", file("e.exr"), "--sample-range", "2:3"})
                  .status,
              0);
    EXPECT_NE(mergeError({shard("a.exr"), shard("e.exr")}).find("e.exr"), std::string::npos);
    // Different layers are named.
    const std::string layersError =
        errorOf([&] { mergeFilmShardFiles({file("a.exr"), file("e.exr")}); });
    EXPECT_NE(layersError.find("keep different layers: color vs color,squares,albedo,normal"),
              std::string::npos)
        << layersError;
    // A sum whose window lies outside its grid is a corrupt file, named.
    FilmShard corrupt = readFilmShard(file("a.exr"));
    corrupt.sums.color[5].base = 100;
    writeFilmShard(file("corrupt.exr"), corrupt);
    const std::string corruptError = errorOf([&] { readFilmShard(file("corrupt.exr")); });
    EXPECT_NE(corruptError.find("corrupt.exr: pgsum.color of pixel 1 has window base 100"),
              std::string::npos)
        << corruptError;
    // A plain render's EXR is not a shard.
    ASSERT_EQ(run(plus(base("plain.exr"), {"--spp", "1"})).status, 0);
    const std::string plainError = errorOf([&] { readFilmShard(file("plain.exr")); });
    EXPECT_NE(plainError.find("not a shard"), std::string::npos) << plainError;
}

TEST_F(RenderShardsTest, CommandLineRefusesContradictions) {
    auto error = [](std::vector<std::string> arguments) -> std::string {
        try {
            parseRenderCommandLine(arguments);
        } catch (const CommandLineError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(error({"--sample-range", "5:5"}).find("0 <= A < B"), std::string::npos);
    EXPECT_NE(error({"--sample-range", "2"}).find("A:B"), std::string::npos);
    EXPECT_NE(error({"--sample-range", "0:4", "--spp", "4"}).find("exclude"), std::string::npos);
    EXPECT_NE(error({"--sample-range", "0:4", "--time", "3"}).find("exclude"), std::string::npos);
    EXPECT_NE(error({"--load-field", "f.pgf"}).find("needs --guiding on"), std::string::npos);
    EXPECT_NE(error({"--spp", "0"}).find("0 only with --save-field"), std::string::npos);
    EXPECT_NE(error({"--guiding", "on", "--save-field", "f.pgf", "--spp", "0", "--png", "a.png"})
                  .find("--png has nothing to write"),
              std::string::npos);
    EXPECT_NE(error({"--guiding", "on", "--sample-range", "0:4"}).find("needs --load-field"),
              std::string::npos);
    EXPECT_NE(error({"--guiding", "on", "--save-field", "a.pgf", "--load-field", "b.pgf"})
                  .find("exclude"),
              std::string::npos);
    const RenderCommandLine ok =
        parseRenderCommandLine({"--guiding", "on", "--load-field", "f.pgf", "--sample-range",
                                "3:10"});
    EXPECT_EQ(ok.sampleRangeBegin, 3);
    EXPECT_EQ(ok.sampleRangeEnd, 10);
    const RenderOptions options = makeRenderOptions(ok, nullptr);
    EXPECT_EQ(options.sampleRangeBegin, 3);
    EXPECT_EQ(options.sampleRangeEnd, 10);
}

}  // namespace
}  // namespace pg
