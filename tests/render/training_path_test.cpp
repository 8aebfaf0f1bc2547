// Training samples from camera paths (host/cpu/training_path.h, paper Eq. 9 and Sec. 5): the
// incident radiance estimate L_i(x_k, w_k) = (radiance gathered after vertex k) / T_{k+1} per
// channel, its luminance as the sample's radiance, the NEE-aware correction of the vertex
// before an emitter, distances (+inf for escaped rays), the DirectLight flag, and which
// vertices make no sample. The paths are built by hand; expected values are computed here
// from the definitions, not with the functions under test.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/training_sample.h"
#include "host/sampling.h"
#include "host/cpu/training_path.h"

namespace pg {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
using guiding::TrainingSample;
using guiding::TrainingSampleFlags::DirectLight;

// L_i per channel from the definition: (radiance gathered after the vertex) / T + correction,
// 0 where T == 0.
Rgb expectedIncident(const Rgb& after, const Rgb& throughput, const Rgb& correction) {
    Rgb out(0.0f);
    for (int c = 0; c < 3; ++c) {
        if (throughput[c] > 0.0f) out[c] = after[c] / throughput[c] + correction[c];
    }
    return out;
}

float rec709Luminance(const Rgb& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// A three-vertex path x0 -> x1 -> x2 -> (escapes), with an emitter found at x2 (the next vertex
// of x1), whose NEE-aware correction is `correctionAtX2`.
struct HandBuiltPath {
    glm::vec3 positions[3] = {{0.1f, 0.2f, 0.3f}, {1.0f, -0.5f, 2.0f}, {-0.4f, 0.9f, 0.0f}};
    glm::vec3 directions[3] = {glm::normalize(glm::vec3(1, 0, 1)),
                               glm::normalize(glm::vec3(0, 1, 1)),
                               glm::normalize(glm::vec3(-1, 1, 0))};
    float pdfs[3] = {0.3f, 1.7f, 0.05f};
    Rgb throughputs[3] = {Rgb(0.5f, 0.4f, 0.3f), Rgb(0.2f, 0.1f, 0.05f), Rgb(0.1f, 0.05f, 0.02f)};
    // What the path gathered before x0 (x0's NEE, the camera ray's emission) and after each
    // vertex (until the next one is recorded).
    Rgb gatheredBeforeX0 = Rgb(0.1f, 0.1f, 0.1f);
    Rgb gathered[3] = {Rgb(0.2f, 0.1f, 0.0f), Rgb(0.15f, 0.06f, 0.05f), Rgb(0.05f, 0.04f, 0.05f)};
    float distances[3] = {2.0f, 1.5f, kInfinity};

    // Radiance gathered after vertex k: the sum of the segments from k on.
    Rgb after(int k) const {
        Rgb sum(0.0f);
        for (int j = k; j < 3; ++j) sum += gathered[j];
        return sum;
    }

    std::vector<TrainingSample> record(TrainingPathRecorder& recorder,
                                       const Rgb& correctionAtX2) const {
        recorder.beginPath();
        recorder.addRadiance(gatheredBeforeX0);
        for (int k = 0; k < 3; ++k) {
            recorder.addVertex(positions[k], directions[k], pdfs[k], throughputs[k]);
            const bool emitter = k == 1;
            recorder.setNextVertex(distances[k], emitter ? correctionAtX2 : Rgb(0.0f), emitter);
            recorder.addRadiance(gathered[k]);
        }
        std::vector<TrainingSample> samples;
        recorder.finishPath(samples);
        return samples;
    }
};

TEST(IncidentRadianceEstimate, IsRadianceAfterOverThroughputPlusCorrection) {
    const Rgb estimate =
        incidentRadianceEstimate(Rgb(0.2f, 0.3f, 0.4f), Rgb(0.5f, 0.25f, 2.0f), Rgb(0.1f, 0.0f, -0.1f));
    EXPECT_FLOAT_EQ(estimate.x, 0.2f / 0.5f + 0.1f);
    EXPECT_FLOAT_EQ(estimate.y, 0.3f / 0.25f);
    EXPECT_FLOAT_EQ(estimate.z, 0.4f / 2.0f - 0.1f);
}

TEST(IncidentRadianceEstimate, ZeroOrInvalidThroughputChannelsGiveZeroNotNan) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const Rgb estimate =
        incidentRadianceEstimate(Rgb(0.2f, 0.3f, 0.4f), Rgb(0.0f, nan, -1.0f), Rgb(1.0f));
    EXPECT_EQ(estimate, Rgb(0.0f));
    const Rgb partial =
        incidentRadianceEstimate(Rgb(0.2f, 0.0f, 0.4f), Rgb(0.5f, 0.0f, 0.1f), Rgb(0.0f));
    EXPECT_FLOAT_EQ(partial.x, 0.4f);
    EXPECT_EQ(partial.y, 0.0f);
    EXPECT_FLOAT_EQ(partial.z, 4.0f);
}

TEST(IncidentRadianceEstimate, NegativeResultsFromRoundingAreClampedToZero) {
    // A correction Le (w_train - w_path) can be negative; the estimate never is.
    const Rgb estimate =
        incidentRadianceEstimate(Rgb(0.1f), Rgb(1.0f), Rgb(-0.3f, -0.1f, -1e-9f));
    EXPECT_EQ(estimate.x, 0.0f);
    EXPECT_NEAR(estimate.y, 0.0f, 1e-7f);
    EXPECT_GE(estimate.y, 0.0f);
    EXPECT_GT(estimate.z, 0.0f);
}

TEST(TrainingPathRecorder, OneSamplePerTracedVertexWithItsIncidentRadiance) {
    const HandBuiltPath path;
    TrainingPathRecorder recorder;
    const Rgb correction(0.05f, 0.02f, 0.01f);
    const std::vector<TrainingSample> samples = path.record(recorder, correction);
    ASSERT_EQ(samples.size(), 3u);
    EXPECT_EQ(recorder.vertexCount(), 0u) << "finishPath forgets the path";
    for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE("vertex " + std::to_string(k));
        const TrainingSample& sample = samples[size_t(k)];
        EXPECT_EQ(sample.position, path.positions[k]);
        EXPECT_EQ(sample.direction, path.directions[k]);
        EXPECT_EQ(sample.pdf, path.pdfs[k]);
        EXPECT_EQ(sample.distance, path.distances[k]);
        const Rgb incident =
            expectedIncident(path.after(k), path.throughputs[k], k == 1 ? correction : Rgb(0.0f));
        EXPECT_NEAR(sample.radiance, rec709Luminance(incident), 1e-5f * rec709Luminance(incident));
        EXPECT_GT(sample.radiance, 0.0f);
        EXPECT_EQ(sample.flags, k == 1 ? DirectLight : 0u);
        EXPECT_EQ(guiding::classifyTrainingSample(sample), guiding::SampleRejection::None);
    }
    // The escaped ray's sample: +inf distance (the environment), still valid.
    EXPECT_TRUE(std::isinf(samples[2].distance));
}

TEST(TrainingPathRecorder, NeeAwareCorrectionChangesOnlyTheVertexBeforeTheEmitter) {
    const HandBuiltPath path;
    TrainingPathRecorder recorder;
    const std::vector<TrainingSample> rendered = path.record(recorder, Rgb(0.0f));
    const Rgb correction(0.04f, 0.03f, 0.02f);
    const std::vector<TrainingSample> corrected = path.record(recorder, correction);
    ASSERT_EQ(rendered.size(), 3u);
    ASSERT_EQ(corrected.size(), 3u);
    // x0 and x2 take the emission as rendered: bit-identical samples.
    for (size_t k : {size_t(0), size_t(2)}) {
        EXPECT_EQ(corrected[k].radiance, rendered[k].radiance) << "vertex " << k;
        EXPECT_EQ(corrected[k].pdf, rendered[k].pdf);
        EXPECT_EQ(corrected[k].distance, rendered[k].distance);
        EXPECT_EQ(corrected[k].flags, rendered[k].flags);
    }
    // x1 (whose next vertex x2 is the emitter) gets Le (w_train - w_path), not divided by T.
    EXPECT_NEAR(corrected[1].radiance - rendered[1].radiance, rec709Luminance(correction), 1e-5f);
    EXPECT_EQ(corrected[1].flags, DirectLight);
    EXPECT_EQ(rendered[1].flags, DirectLight) << "the flag says an emitter was found";
}

TEST(TrainingPathRecorder, VerticesWhoseRayWasNeverTracedMakeNoSample) {
    const HandBuiltPath path;
    TrainingPathRecorder recorder;
    recorder.beginPath();
    recorder.addVertex(path.positions[0], path.directions[0], path.pdfs[0], path.throughputs[0]);
    recorder.setNextVertex(3.0f, Rgb(0.0f), false);
    recorder.addRadiance(path.gathered[0]);
    // The last vertex's ray was never traced (e.g. the render was cut): no setNextVertex.
    recorder.addVertex(path.positions[1], path.directions[1], path.pdfs[1], path.throughputs[1]);
    recorder.addRadiance(path.gathered[1]);
    EXPECT_EQ(recorder.vertexCount(), 2u);
    std::vector<TrainingSample> samples;
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_EQ(samples[0].position, path.positions[0]);
    EXPECT_EQ(samples[0].distance, 3.0f);
    // Its radiance still counts what the path gathered after the untraced vertex.
    const Rgb incident = expectedIncident(path.gathered[0] + path.gathered[1],
                                          path.throughputs[0], Rgb(0.0f));
    EXPECT_NEAR(samples[0].radiance, rec709Luminance(incident), 1e-5f);
}

TEST(TrainingPathRecorder, EmissionAfterADeltaBounceIsNotDirectLightOfAnEarlierVertex) {
    const HandBuiltPath path;
    TrainingPathRecorder recorder;
    recorder.beginPath();
    recorder.addVertex(path.positions[0], path.directions[0], path.pdfs[0], path.throughputs[0]);
    recorder.setNextVertex(2.0f, Rgb(0.0f), false);  // x1: a mirror, no sample
    recorder.clearPending();
    recorder.setNextVertex(5.0f, Rgb(1.0f), true);   // the light seen in the mirror: ignored
    recorder.addRadiance(path.gathered[0]);          // (as indirect light of x0, it counts)
    std::vector<TrainingSample> samples;
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_EQ(samples[0].distance, 2.0f);
    EXPECT_EQ(samples[0].flags, 0u);
    const Rgb incident = expectedIncident(path.gathered[0], path.throughputs[0], Rgb(0.0f));
    EXPECT_NEAR(samples[0].radiance, rec709Luminance(incident), 1e-5f);

    // A ray set to the next vertex twice keeps the first (the vertex it actually reached).
    recorder.beginPath();
    recorder.addVertex(path.positions[0], path.directions[0], path.pdfs[0], path.throughputs[0]);
    recorder.setNextVertex(2.0f, Rgb(0.0f), false);
    recorder.setNextVertex(7.0f, Rgb(0.5f), true);
    samples.clear();
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_EQ(samples[0].distance, 2.0f);
    EXPECT_EQ(samples[0].flags, 0u);
}

TEST(TrainingPathRecorder, SetNextVertexWithoutVerticesAndBeginPathForget) {
    TrainingPathRecorder recorder;
    recorder.beginPath();
    recorder.setNextVertex(1.0f, Rgb(1.0f), true);  // camera ray hit: nothing to attach it to
    recorder.addRadiance(Rgb(1.0f));
    std::vector<TrainingSample> samples;
    recorder.finishPath(samples);
    EXPECT_TRUE(samples.empty());

    const HandBuiltPath path;
    recorder.beginPath();
    recorder.addVertex(path.positions[0], path.directions[0], path.pdfs[0], path.throughputs[0]);
    recorder.setNextVertex(1.0f, Rgb(0.0f), false);
    recorder.addRadiance(Rgb(5.0f));
    recorder.beginPath();  // a new camera path: the old vertex and its radiance are gone
    EXPECT_EQ(recorder.vertexCount(), 0u);
    recorder.finishPath(samples);
    EXPECT_TRUE(samples.empty());
    // finishPath appends: earlier samples in the output stay.
    samples.push_back(TrainingSample{});
    recorder.beginPath();
    recorder.addVertex(path.positions[0], path.directions[0], path.pdfs[0], path.throughputs[0]);
    recorder.setNextVertex(1.0f, Rgb(0.0f), false);
    recorder.addRadiance(Rgb(0.5f));
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 2u);
    EXPECT_NEAR(samples[1].radiance,
                rec709Luminance(expectedIncident(Rgb(0.5f), path.throughputs[0], Rgb(0.0f))),
                1e-5f);
}

TEST(TrainingPathRecorder, ZeroThroughputChannelsGiveZeroNotNan) {
    TrainingPathRecorder recorder;
    recorder.beginPath();
    // Only green survives (e.g. after a green wall): red and blue carry nothing.
    const Rgb throughput(0.0f, 0.25f, 0.0f);
    recorder.addRadiance(Rgb(0.2f));
    recorder.addVertex(glm::vec3(0.0f), glm::vec3(0, 0, 1), 0.5f, throughput);
    recorder.setNextVertex(1.0f, Rgb(3.0f, 0.0f, 3.0f), true);
    recorder.addRadiance(Rgb(0.0f, 0.25f, 0.0f));
    std::vector<TrainingSample> samples;
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_TRUE(std::isfinite(samples[0].radiance));
    EXPECT_NEAR(samples[0].radiance, 0.7152f * (0.25f / 0.25f), 1e-5f);
    EXPECT_EQ(guiding::classifyTrainingSample(samples[0]), guiding::SampleRejection::None);

    // All channels black: radiance 0 (a valid zero sample), never NaN.
    recorder.beginPath();
    recorder.addVertex(glm::vec3(0.0f), glm::vec3(0, 0, 1), 0.5f, Rgb(0.0f));
    recorder.setNextVertex(kInfinity, Rgb(0.0f), false);
    samples.clear();
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_EQ(samples[0].radiance, 0.0f);
    EXPECT_EQ(guiding::classifyTrainingSample(samples[0]), guiding::SampleRejection::None);
}

TEST(TrainingPathRecorder, LightGatheredLaterSurvivesABrightFirstVertex) {
    // The first vertex's ray finds a bright light (1e8 times the rest); the second vertex then
    // gathers 1e-3. Formed as final - before, the second vertex's radiance cancels to 0 in
    // float (1e8 has a spacing of 8); summed backwards along the path it is exact.
    TrainingPathRecorder recorder;
    recorder.beginPath();
    recorder.addVertex(glm::vec3(0.0f), glm::vec3(0, 0, 1), 1.0f, Rgb(1.0f));
    recorder.setNextVertex(1.0f, Rgb(0.0f), true);
    recorder.addRadiance(Rgb(1e8f));  // the light the first direction found
    recorder.addVertex(glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(1, 0, 0), 1.0f, Rgb(0.5f));
    recorder.setNextVertex(2.0f, Rgb(0.0f), false);
    recorder.addRadiance(Rgb(1e-3f));  // what the second direction gathered
    std::vector<TrainingSample> samples;
    recorder.finishPath(samples);
    ASSERT_EQ(samples.size(), 2u);
    EXPECT_FLOAT_EQ(samples[1].radiance, 1e-3f / 0.5f);
    EXPECT_FLOAT_EQ(samples[0].radiance, 1e8f);
    EXPECT_EQ(samples[0].flags, DirectLight);
}

}  // namespace
}  // namespace pg
