// The backend-neutral schedule (host/render_session.h) driven through a scripted backend: which
// frames it asks for (sample indices, training vs render, the NEE-aware threshold, frame sizes
// capped by the backend), when it hands the field over, cancellation and the time limit, and the
// statistics it derives from the frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "host/render_session.h"
#include "render_test_scenes.h"

namespace pg::test {
namespace {

class ScriptedBackend : public RenderBackend {
public:
    int trainingFrameLimit = 2;
    int renderFrameLimit = 3;
    int cancelAfterFrames = -1;  // set the cancel flag during this frame (0-based)
    std::atomic<bool>* cancelFlag = nullptr;
    double secondsPerFrame = 0.0;
    int width = 4, height = 3;

    std::vector<FrameRequest> requests;
    std::vector<const guiding::Field*> fieldsGiven;
    int renderPasses = 0;
    // The capacity of the sample buffer each training frame started with (recycled or new).
    std::vector<size_t> trainingBufferCapacities;

    std::string kind() const override { return "scripted"; }
    std::string deviceDescription() const override { return "test double"; }
    int cpuThreads() const override { return 0; }
    int maxPassesPerFrame(bool training) const override {
        return training ? trainingFrameLimit : renderFrameLimit;
    }
    void setGuiding(const GuidingSetup& setup) override { fieldsGiven.push_back(setup.field); }

    FrameResult renderFrame(const FrameRequest& request,
                            const std::atomic<bool>* cancel) override {
        requests.push_back(request);
        if (secondsPerFrame > 0.0)
            std::this_thread::sleep_for(std::chrono::duration<double>(secondsPerFrame));
        FrameResult result;
        const bool cancelHere = int(requests.size()) - 1 == cancelAfterFrames;
        // A cancelled frame completes one pass fewer than asked (at least 0).
        result.passesCompleted = cancelHere ? request.passCount - 1 : request.passCount;
        if (cancelHere && cancelFlag != nullptr) cancelFlag->store(true);
        (void)cancel;
        result.counters.rays = uint64_t(result.passesCompleted) * 10;
        result.counters.vertices = uint64_t(result.passesCompleted) * 4;
        result.counters.guidableVertices = 1;
        result.counters.guidedVertices = 1;
        if (request.training) {
            result.trainingSamples = takeTrainingSampleBuffer();
            trainingBufferCapacities.push_back(result.trainingSamples.capacity());
            for (int p = 0; p < result.passesCompleted; ++p) {
                guiding::TrainingSample sample;
                sample.position = glm::vec3(0.1f * float(p), 0.2f, 0.3f);
                sample.direction = glm::vec3(0.0f, 0.0f, 1.0f);
                sample.pdf = 0.25f;
                sample.radiance = 1.0f;
                sample.distance = 1.0f;
                result.trainingSamples.push_back(sample);
            }
            result.droppedTrainingSamples = 1;
        } else {
            renderPasses += result.passesCompleted;
        }
        return result;
    }

    FilmSums readFilm() override {
        FilmSums sums = FilmSums::zero(width, height, false, false, false);
        sums.passes = uint32_t(renderPasses);
        for (ExactSum& sum : sums.color)
            for (int p = 0; p < renderPasses; ++p) pg_shared::pgExactSumAdd(sum, 0.5f);
        return sums;
    }
};

Scene scriptedScene(const ScriptedBackend& backend) {
    Scene scene = makeSmallCornellBox(backend.width, backend.height);
    return scene;
}

// Guided rendering of `samplesPerPixel` after `trainingSamplesPerPixel` of training in
// iterations of `samplesPerIteration`.
RenderOptions guidedOptions(int samplesPerPixel, int trainingSamplesPerPixel,
                            int samplesPerIteration) {
    RenderOptions options;
    options.samplesPerPixel = samplesPerPixel;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = trainingSamplesPerPixel;
    options.guiding.samplesPerIteration = samplesPerIteration;
    return options;
}

TEST(RenderSession, RenderFramesCoverTheSamplesInOrderCappedByTheBackend) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.samplesPerPixel = 7;
    int progressCalls = 0;
    options.onProgress = [&](const RenderProgress& progress) {
        ++progressCalls;
        EXPECT_FALSE(progress.training);
        EXPECT_EQ(progress.passesTotal, 7);
    };
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    ASSERT_EQ(backend.requests.size(), 3u);  // 3 + 3 + 1
    uint32_t next = 0;
    for (const FrameRequest& request : backend.requests) {
        EXPECT_FALSE(request.training);
        EXPECT_FALSE(request.guided);
        EXPECT_EQ(request.firstSampleIndex, next);
        EXPECT_LE(request.passCount, 3);
        next += uint32_t(request.passCount);
    }
    EXPECT_EQ(next, 7u);
    EXPECT_EQ(progressCalls, 3);
    EXPECT_EQ(result.stats.samplesPerPixel, 7);
    EXPECT_EQ(result.stats.paths, 7u * 12u);
    EXPECT_EQ(result.stats.rays, 70u);
    EXPECT_DOUBLE_EQ(result.stats.averagePathLength, 28.0 / 84.0);
    EXPECT_EQ(result.stats.backend, "scripted");
    EXPECT_EQ(result.stats.device, "test double");
    EXPECT_TRUE(backend.fieldsGiven.empty());
}

TEST(RenderSession, TrainingIterationsThenRenderWithDisjointSampleIndices) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    RenderOptions options = guidedOptions(4, 10, 4);  // iterations of 4, 4, 2
    options.guiding.neeBurnInSamplesPerPixel = 5;
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());

    // Training frames: at most 2 passes each and never across an iteration boundary.
    std::vector<FrameRequest> training, rendering;
    for (const FrameRequest& request : backend.requests)
        (request.training ? training : rendering).push_back(request);
    uint32_t next = 0;
    for (const FrameRequest& request : training) {
        EXPECT_TRUE(request.guided);
        EXPECT_EQ(request.firstSampleIndex, next);
        EXPECT_LE(request.passCount, 2);
        const uint32_t last = request.firstSampleIndex + uint32_t(request.passCount) - 1;
        EXPECT_EQ(request.firstSampleIndex / 4, last / 4) << "frame crosses an iteration";
        EXPECT_EQ(request.misWeightedDirectLightFromSampleIndex, 5u);
        next += uint32_t(request.passCount);
    }
    EXPECT_EQ(next, 10u);
    ASSERT_FALSE(rendering.empty());
    EXPECT_EQ(rendering.front().firstSampleIndex, 10u);
    for (const FrameRequest& request : rendering) EXPECT_TRUE(request.guided);

    // The field goes to the backend before training and after each of the 3 updates.
    ASSERT_EQ(backend.fieldsGiven.size(), 4u);
    for (const guiding::Field* field : backend.fieldsGiven) EXPECT_NE(field, nullptr);
    EXPECT_EQ(result.stats.guiding.trainingIterations, 3);
    EXPECT_EQ(result.stats.guiding.trainingPasses, 10);
    EXPECT_EQ(result.stats.guiding.trainingSamples, 10u);
    EXPECT_EQ(result.stats.guiding.droppedTrainingSamples, training.size());
    EXPECT_EQ(result.stats.samplesPerPixel, 4);
    // Guided-vertex counts are those of the render frames only.
    EXPECT_EQ(result.stats.guiding.guidedVertices, rendering.size());
}

TEST(RenderSession, TrainingFramesRefillTheSampleBuffersTheSessionHandsBack) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    // 4 iterations of 2 frames of 2 passes.
    const RenderOptions options = guidedOptions(1, 16, 4);
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_EQ(result.stats.guiding.trainingSamples, 16u);
    // An iteration's first frame hands its buffer to the iteration (no copy) and gets the
    // iteration's old one back for the backend; three buffers circulate (the backend's, the
    // iteration's and the one being fitted), so after the first frames every frame refills a
    // buffer it was given back: none is allocated and freed per frame.
    ASSERT_EQ(backend.trainingBufferCapacities.size(), 8u);
    for (size_t frame = 4; frame < backend.trainingBufferCapacities.size(); ++frame)
        EXPECT_GT(backend.trainingBufferCapacities[frame], 0u) << "frame " << frame;
}

TEST(RenderSession, NeeAwareTrainingOffNeverWeightsDirectLight) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.samplesPerPixel = 1;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 4;
    options.guiding.neeAwareTraining = false;
    runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    for (const FrameRequest& request : backend.requests) {
        if (request.training) {
            EXPECT_EQ(request.misWeightedDirectLightFromSampleIndex, UINT32_MAX);
        }
    }
}

TEST(RenderSession, CancelDuringTrainingSkipsTheUnfinishedUpdateAndRendersNothing) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    std::atomic<bool> cancel{false};
    backend.cancelFlag = &cancel;
    backend.cancelAfterFrames = 3;  // iteration 1 = frames 0, 1; frame 3 is in iteration 2
    RenderOptions options;
    options.samplesPerPixel = 4;
    options.cancel = &cancel;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 8;
    options.guiding.samplesPerIteration = 4;
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_TRUE(result.stats.cancelled);
    EXPECT_EQ(result.stats.guiding.trainingIterations, 1);
    EXPECT_EQ(result.stats.guiding.trainingPasses, 4);
    EXPECT_EQ(backend.fieldsGiven.size(), 2u);
    EXPECT_EQ(backend.requests.size(), 4u);
    EXPECT_EQ(result.stats.samplesPerPixel, 0);
}

TEST(RenderSession, CancelDuringRenderingKeepsWholePasses) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    std::atomic<bool> cancel{false};
    backend.cancelFlag = &cancel;
    backend.cancelAfterFrames = 1;
    RenderOptions options;
    options.samplesPerPixel = 30;
    options.cancel = &cancel;
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_TRUE(result.stats.cancelled);
    EXPECT_EQ(backend.requests.size(), 2u);
    EXPECT_EQ(result.stats.samplesPerPixel, 3 + 2);
}

TEST(RenderSession, TimeLimitStopsAfterTheFrameThatReachedIt) {
    ScriptedBackend backend;
    backend.secondsPerFrame = 0.02;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.timeLimitSeconds = 0.05;  // no spp given: time only
    int lastTotal = -1;
    options.onProgress = [&](const RenderProgress& progress) { lastTotal = progress.passesTotal; };
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_FALSE(result.stats.cancelled);
    EXPECT_GE(backend.requests.size(), 3u);  // 3 x 0.02 s >= 0.05 s
    EXPECT_LE(backend.requests.size(), 6u);  // generous: a loaded machine sleeps longer
    EXPECT_EQ(lastTotal, 0);
    EXPECT_EQ(result.stats.samplesPerPixel, 3 * int(backend.requests.size()));
}

TEST(RenderSession, InvalidOptionsAreRefusedBeforeAnyFrame) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.samplesPerPixel = 0;
    EXPECT_THROW(runRenderSession(scene, options, backend, std::chrono::steady_clock::now()),
                 std::runtime_error);
    options.samplesPerPixel = 1;
    options.guiding.enabled = true;
    options.guiding.samplesPerIteration = 0;
    EXPECT_THROW(runRenderSession(scene, options, backend, std::chrono::steady_clock::now()),
                 std::runtime_error);
    EXPECT_TRUE(backend.requests.empty());
}

// A backend with asynchronous frames: records the order in which the schedule starts frames,
// waits for them and hands over the field.
class AsyncScriptedBackend : public ScriptedBackend {
public:
    std::vector<std::string> events;
    bool supportsAsyncFrames() const override { return true; }
    void beginFrame(const FrameRequest& request, const std::atomic<bool>* cancel) override {
        events.push_back("begin " + std::to_string(request.firstSampleIndex));
        pending_ = renderFrame(request, cancel);
        pending_.deviceSeconds = 0.001;
    }
    FrameResult finishFrame() override {
        events.push_back("finish");
        return std::move(pending_);
    }
    void setGuiding(const GuidingSetup& setup) override {
        events.push_back("field");
        ScriptedBackend::setGuiding(setup);
    }

private:
    FrameResult pending_;
};

TEST(RenderSession, OverlappedTrainingStartsTheNextFrameBeforeTheUpdate) {
    AsyncScriptedBackend backend;
    backend.trainingFrameLimit = 4;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.samplesPerPixel = 1;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 12;  // 3 iterations of one frame each
    options.guiding.samplesPerIteration = 4;
    options.guiding.overlapTraining = true;
    const RenderResult overlapped =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    const std::vector<std::string> expected = {
        "field",   "begin 0", "finish", "begin 4", "field",   "finish", "begin 8",
        "field",   "finish",  "field"};  // render frames go through renderFrame
    EXPECT_EQ(backend.events, expected);
    EXPECT_TRUE(overlapped.stats.guiding.overlapped);
    EXPECT_EQ(overlapped.stats.guiding.trainingIterations, 3);
    EXPECT_DOUBLE_EQ(overlapped.stats.guiding.trainingFrameSeconds, 0.003);

    AsyncScriptedBackend sequential;
    sequential.trainingFrameLimit = 4;
    options.guiding.overlapTraining = false;
    const RenderResult inTurn =
        runRenderSession(scene, options, sequential, std::chrono::steady_clock::now());
    const std::vector<std::string> inTurnExpected = {
        "field",   "begin 0", "finish", "field",  "begin 4", "finish", "field",
        "begin 8", "finish",  "field"};
    EXPECT_EQ(sequential.events, inTurnExpected);
    EXPECT_FALSE(inTurn.stats.guiding.overlapped);
}

TEST(RenderSession, OverlapIsIgnoredByBackendsWithoutAsynchronousFrames) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.samplesPerPixel = 1;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = 8;
    options.guiding.overlapTraining = true;
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_FALSE(result.stats.guiding.overlapped);
    EXPECT_EQ(result.stats.guiding.trainingIterations, 2);
}

// --- Time budgets (render --guide-train-time, --total-time) ---

// Guided options for the scripted backends: the spp budget `trainingSpp`
// (kUnboundedTrainingPasses: none) in iterations of `iterationSpp` passes.
RenderOptions guidedOptions(int trainingSpp, int iterationSpp) {
    RenderOptions options;
    options.guiding.enabled = true;
    options.guiding.trainingSamplesPerPixel = trainingSpp;
    options.guiding.samplesPerIteration = iterationSpp;
    return options;
}

// The training progress reports of one run: passes done and training seconds at each frame.
struct TrainingTrace {
    std::vector<int> passes;
    std::vector<double> seconds;
    std::vector<double> limits;
};

TEST(RenderSession, TrainingTimeBudgetEndsWithTheIterationDuringWhichItRanOut) {
    ScriptedBackend backend;
    backend.secondsPerFrame = 0.01;  // 2 frames per iteration: >= 0.02 s each
    const Scene scene = scriptedScene(backend);
    RenderOptions options = guidedOptions(kUnboundedTrainingPasses, 4);
    options.samplesPerPixel = 2;
    options.guiding.trainingTimeSeconds = 0.05;
    TrainingTrace trace;
    options.onProgress = [&](const RenderProgress& progress) {
        if (!progress.training) return;
        trace.passes.push_back(progress.passesDone);
        trace.seconds.push_back(progress.elapsedSeconds);
        trace.limits.push_back(progress.timeLimitSeconds);
        EXPECT_EQ(progress.passesTotal, 0) << "no spp budget";
    };
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    const GuidingStats& guiding = result.stats.guiding;
    EXPECT_FALSE(result.stats.cancelled);
    EXPECT_EQ(guiding.trainingEnd, TrainingEnd::TimeBudget);
    EXPECT_DOUBLE_EQ(guiding.trainingTimeBudgetSeconds, 0.05);
    EXPECT_EQ(guiding.trainingPassesBudget, kUnboundedTrainingPasses);
    // At least one iteration; whole iterations only; no more than the budget allows (each
    // iteration sleeps >= 0.02 s, so three are past 0.05 s whatever the machine).
    EXPECT_GE(guiding.trainingIterations, 1);
    EXPECT_LE(guiding.trainingIterations, 3);
    EXPECT_EQ(guiding.trainingPasses, 4 * guiding.trainingIterations);
    EXPECT_GE(guiding.trainingSeconds, 0.05);
    // Training went on while the budget lasted: every iteration before the last ended before it.
    ASSERT_EQ(trace.passes.size(), size_t(2 * guiding.trainingIterations));
    for (size_t i = 0; i < trace.passes.size(); ++i) {
        EXPECT_EQ(trace.passes[i], 2 * int(i + 1));
        EXPECT_DOUBLE_EQ(trace.limits[i], 0.05);
        if (trace.passes[i] % 4 == 0 && trace.passes[i] < guiding.trainingPasses) {
            EXPECT_LT(trace.seconds[i], 0.05) << "an iteration began after the budget ran out";
        }
    }
    // Every training frame the backend rendered was used; the image's passes come after them.
    // (NEE-aware training keeps its burn-in: a sample index, whatever ends training.)
    uint32_t next = 0;
    for (const FrameRequest& request : backend.requests) {
        EXPECT_EQ(request.firstSampleIndex, next);
        if (request.training) {
            EXPECT_EQ(request.misWeightedDirectLightFromSampleIndex, 12u);
        }
        next += uint32_t(request.passCount);
    }
    EXPECT_EQ(next, uint32_t(guiding.trainingPasses + 2));
    EXPECT_EQ(result.stats.samplesPerPixel, 2);
    EXPECT_EQ(backend.fieldsGiven.size(), size_t(1 + guiding.trainingIterations));
}

TEST(RenderSession, AnSppBudgetReachedFirstEndsATimedTraining) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    RenderOptions options = guidedOptions(6, 4);  // iterations of 4 and 2
    options.samplesPerPixel = 1;
    options.guiding.trainingTimeSeconds = 100.0;
    int lastTotal = -1;
    double lastLimit = -1.0;
    options.onProgress = [&](const RenderProgress& progress) {
        if (!progress.training) return;
        lastTotal = progress.passesTotal;
        lastLimit = progress.timeLimitSeconds;
    };
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_EQ(result.stats.guiding.trainingEnd, TrainingEnd::SppBudget);
    EXPECT_EQ(result.stats.guiding.trainingPasses, 6);
    EXPECT_EQ(result.stats.guiding.trainingIterations, 2);
    EXPECT_EQ(lastTotal, 6);
    EXPECT_DOUBLE_EQ(lastLimit, 100.0);
}

TEST(RenderSession, OverlappedTrainingBeginsNoFrameAfterTheTimeBudgetRanOut) {
    AsyncScriptedBackend backend;
    backend.trainingFrameLimit = 4;
    backend.secondsPerFrame = 0.02;
    const Scene scene = scriptedScene(backend);
    RenderOptions options = guidedOptions(kUnboundedTrainingPasses, 4);
    options.samplesPerPixel = 1;
    options.guiding.trainingTimeSeconds = 0.03;
    options.guiding.overlapTraining = true;
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    const GuidingStats& guiding = result.stats.guiding;
    EXPECT_TRUE(guiding.overlapped);
    EXPECT_EQ(guiding.trainingEnd, TrainingEnd::TimeBudget);
    EXPECT_GE(guiding.trainingIterations, 1);
    EXPECT_LE(guiding.trainingIterations, 2);  // >= 0.02 s per frame, one frame per iteration
    // Every frame begun was finished and its iteration fitted: begin/finish pairs, one field
    // hand-over per iteration, and the last event is the last iteration's update.
    int begun = 0, finished = 0, fields = 0;
    for (const std::string& event : backend.events) {
        begun += event.rfind("begin", 0) == 0;
        finished += event == "finish";
        fields += event == "field";
    }
    EXPECT_EQ(begun, guiding.trainingIterations);
    EXPECT_EQ(finished, guiding.trainingIterations);
    EXPECT_EQ(fields, 1 + guiding.trainingIterations);
    EXPECT_EQ(backend.events.back(), "field");
    EXPECT_EQ(guiding.trainingPasses, 4 * guiding.trainingIterations);
}

TEST(RenderSession, ATotalTimeBudgetGivesTrainingItsShareAndTheRenderTheRest) {
    ScriptedBackend backend;
    backend.secondsPerFrame = 0.01;
    const Scene scene = scriptedScene(backend);
    RenderOptions options = guidedOptions(kUnboundedTrainingPasses, 2);
    options.totalTimeSeconds = 0.2;  // no spp given: the render runs until the total is up
    options.guiding.trainingShareOfTotalTime = 0.25;
    std::vector<double> renderSeconds;
    double renderLimit = 0.0;
    options.onProgress = [&](const RenderProgress& progress) {
        if (progress.training) return;
        EXPECT_EQ(progress.passesTotal, 0);
        renderSeconds.push_back(progress.elapsedSeconds);
        renderLimit = progress.timeLimitSeconds;
    };
    const auto start = std::chrono::steady_clock::now();
    const RenderResult result = runRenderSession(scene, options, backend, start);
    const RenderStats& stats = result.stats;
    EXPECT_DOUBLE_EQ(stats.totalTimeBudgetSeconds, 0.2);
    // Training's budget: a quarter of what was left when it began (nearly all of it here).
    EXPECT_LE(stats.guiding.trainingTimeBudgetSeconds, 0.05);
    EXPECT_GT(stats.guiding.trainingTimeBudgetSeconds, 0.0);
    EXPECT_EQ(stats.guiding.trainingEnd, TrainingEnd::TimeBudget);
    EXPECT_GE(stats.guiding.trainingIterations, 1);
    EXPECT_GE(stats.guiding.trainingSeconds, stats.guiding.trainingTimeBudgetSeconds);
    // The render got the rest: its limit is what training left of the total, and it ran until
    // the total was reached, stopping after the frame that reached it.
    EXPECT_GE(stats.samplesPerPixel, 1);
    EXPECT_LE(stats.renderTimeBudgetSeconds,
              std::max(0.0, 0.2 - stats.setupSeconds - stats.guiding.trainingSeconds) + 1e-9);
    EXPECT_DOUBLE_EQ(renderLimit, std::max(stats.renderTimeBudgetSeconds, 1e-9));
    EXPECT_GE(stats.wallSeconds, 0.2);
    ASSERT_FALSE(renderSeconds.empty());
    for (size_t i = 0; i + 1 < renderSeconds.size(); ++i)
        EXPECT_LT(renderSeconds[i], stats.renderTimeBudgetSeconds);
    // The phases are disjoint parts of the wall time.
    EXPECT_LE(stats.setupSeconds + stats.guiding.trainingSeconds + stats.renderSeconds,
              stats.wallSeconds + 1e-9);
}

TEST(RenderSession, ATotalTimeBudgetWithoutGuidingRendersTheWholeTime) {
    ScriptedBackend backend;
    backend.secondsPerFrame = 0.01;
    const Scene scene = scriptedScene(backend);
    RenderOptions options;
    options.totalTimeSeconds = 0.05;
    options.samplesPerPixel = 1000000;  // a cap the time runs out long before
    const RenderResult result =
        runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
    EXPECT_EQ(result.stats.guiding.trainingPasses, 0);
    EXPECT_GE(result.stats.wallSeconds, 0.05);
    EXPECT_LE(result.stats.renderTimeBudgetSeconds, 0.05);
    EXPECT_GE(result.stats.renderSeconds, result.stats.renderTimeBudgetSeconds);
    EXPECT_LT(result.stats.samplesPerPixel, 1000000);
    // With a cap that comes first, the cap ends it.
    ScriptedBackend capped;
    options.samplesPerPixel = 4;
    options.totalTimeSeconds = 100.0;
    EXPECT_EQ(runRenderSession(scene, options, capped, std::chrono::steady_clock::now())
                  .stats.samplesPerPixel,
              4);
}

TEST(RenderSession, TimeBudgetsThatContradictEachOtherAreRefused) {
    ScriptedBackend backend;
    const Scene scene = scriptedScene(backend);
    auto message = [&](const RenderOptions& options) -> std::string {
        try {
            runRenderSession(scene, options, backend, std::chrono::steady_clock::now());
        } catch (const std::runtime_error& error) {
            return error.what();
        }
        return "";
    };
    RenderOptions options;
    options.samplesPerPixel = 1;
    options.totalTimeSeconds = 1.0;
    options.timeLimitSeconds = 1.0;
    EXPECT_NE(message(options).find("exclude each other"), std::string::npos);
    options.timeLimitSeconds = 0.0;
    options.guiding.enabled = true;
    options.guiding.trainingTimeSeconds = 1.0;
    EXPECT_NE(message(options).find("a total time budget and a training time budget"),
              std::string::npos);
    options.totalTimeSeconds = 0.0;
    options.guiding.trainingTimeSeconds = 0.0;
    options.guiding.trainingSamplesPerPixel = kUnboundedTrainingPasses;
    EXPECT_NE(message(options).find("need a training time budget"), std::string::npos);
    options.guiding.trainingSamplesPerPixel = 4;
    options.guiding.trainingTimeSeconds = std::nan("");
    EXPECT_NE(message(options).find("training time nan s"), std::string::npos)
        << message(options);
    options.guiding.trainingTimeSeconds = 1.0;
    options.samplesPerPixel = -1;
    options.sampleRangeBegin = 0;
    options.sampleRangeEnd = 2;
    EXPECT_NE(message(options).find("a sample range and a time limit"), std::string::npos);
    options.sampleRangeEnd = -1;
    options.samplesPerPixel = 1;
    options.guiding.trainingTimeSeconds = 0.0;
    options.totalTimeSeconds = 1.0;
    options.guiding.trainingShareOfTotalTime = 1.0;
    EXPECT_NE(message(options).find("training share of the total time 1"), std::string::npos);
    EXPECT_TRUE(backend.requests.empty());
}

}  // namespace
}  // namespace pg::test
