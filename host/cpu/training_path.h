// Turns one camera path into guiding training samples (paper Eq. 9): one sample per vertex
// whose outgoing direction was sampled from a non-delta component (guided or BSDF), holding
// the vertex position x_k, the direction w_k, its pdf of Eq. 3, the distance to the next
// vertex (parallax, Sec. 4.3; +inf when the ray escaped) and the Monte Carlo estimate of the
// incident radiance along w_k:
//
//   L_i(x_k, w_k) = (radiance the path gathered after vertex k) / T_{k+1}
//
// per channel, where T_{k+1} is the path throughput after vertex k's bounce (including Russian
// roulette's 1/(1-q)), and the sample's scalar radiance is the luminance of that RGB estimate.
// The radiance after vertex k is summed backwards along the path from what each segment
// gathered (as openpgl's path segment storage does), not formed as the path's final radiance
// minus what it had gathered before vertex k: that difference cancels when an early vertex
// gathered far more light than the later ones (a float keeps 24 bits).
// No samples are made for NEE directions (Sec. 5: "sample data is only generated for the
// primary light transport paths").
//
// NEE-aware training (Sec. 5, Eq. 36): the emission the path finds at vertex k+1 enters the
// rendered image times the MIS weight w_path. The training sample of vertex k records it times
// a training weight instead (w_path once the NEE burn-in is over, 1 before, or 1 without
// NEE-aware training); the difference Le * (w_train - w_path) is kept per vertex and added
// back when the samples are made. Deeper vertices' emission reaches x_k as indirect light,
// already combined by MIS with NEE at x_{k+1}, and is taken as rendered.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "guiding/training_sample.h"
#include "scenes/scene.h"

namespace pg {

class TrainingPathRecorder {
public:
    // Forgets the previous path (keeps the allocation).
    void beginPath() {
        vertices_.clear();
        pendingNext_ = false;
        segment_ = Rgb(0.0f);
    }

    // The path added `radiance` to its estimate (emission found, a NEE contribution): it counts
    // for every vertex recorded so far.
    void addRadiance(const Rgb& radiance) { segment_ += radiance; }

    // Vertex k sampled non-delta direction `direction` (unit) with density `pdf`; the path now
    // carries `throughputAfter` (T_{k+1}) (and has reported, with addRadiance, everything up to
    // and including vertex k's NEE). Call only once the next ray will be traced.
    void addVertex(const glm::vec3& position, const glm::vec3& direction, float pdf,
                   const Rgb& throughputAfter);

    // The ray of the vertex most recently added by addVertex (if it is still waiting: the
    // previous vertex) reached the next vertex at `distance` (+inf: escaped).
    // `emissionCorrection` is Le * (w_train - w_path) summed over the emitters found there
    // (0 if none, or if training uses the render's weights); `directLight` tells whether any
    // emitter was found (the sample's DirectLight flag).
    void setNextVertex(float distance, const Rgb& emissionCorrection, bool directLight);

    // A vertex was reached by a delta bounce or the path continued without recording: the
    // next emission is not the direct light of a recorded vertex.
    void clearPending() { pendingNext_ = false; }

    // Appends the samples of the finished path to `out`, in vertex order. Vertices whose ray
    // never reached a next vertex (it was not traced) are skipped. Values are as computed: the
    // field refuses and counts invalid ones.
    void finishPath(std::vector<guiding::TrainingSample>& out);

    size_t vertexCount() const { return vertices_.size(); }

private:
    struct Vertex {
        glm::vec3 position{0.0f};
        glm::vec3 direction{0.0f};
        float pdf = 0.0f;
        Rgb throughputAfter{0.0f};
        Rgb gatheredBefore{0.0f};      // what the path gathered between vertex k-1 and vertex k
        Rgb emissionCorrection{0.0f};  // Le * (w_train - w_path), not yet times T_{k+1}
        float distance = 0.0f;         // 0: the next vertex was never reached
        bool directLight = false;
    };
    std::vector<Vertex> vertices_;
    bool pendingNext_ = false;  // the last vertex waits for setNextVertex
    Rgb segment_{0.0f};         // gathered since the last addVertex
};

// The incident radiance estimate of one recorded vertex: per channel
// (radianceAfter + throughputAfter * emissionCorrection) / throughputAfter, 0 where the
// throughput channel is 0, clamped to >= 0 (rounding). Pure; exposed for tests.
Rgb incidentRadianceEstimate(const Rgb& radianceAfter, const Rgb& throughputAfter,
                             const Rgb& emissionCorrection);

}  // namespace pg
