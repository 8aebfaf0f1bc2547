#include "host/cpu/training_path.h"

#include <algorithm>
#include <cmath>

#include "host/sampling.h"

namespace pg {

Rgb incidentRadianceEstimate(const Rgb& radianceAfter, const Rgb& throughputAfter,
                             const Rgb& emissionCorrection) {
    Rgb estimate(0.0f);
    for (int c = 0; c < 3; ++c) {
        const float t = throughputAfter[c];
        if (!(t > 0.0f)) continue;
        estimate[c] = std::max(radianceAfter[c] / t + emissionCorrection[c], 0.0f);
    }
    return estimate;
}

void TrainingPathRecorder::addVertex(const glm::vec3& position, const glm::vec3& direction,
                                     float pdf, const Rgb& throughputAfter) {
    Vertex vertex;
    vertex.position = position;
    vertex.direction = direction;
    vertex.pdf = pdf;
    vertex.throughputAfter = throughputAfter;
    vertex.gatheredBefore = segment_;
    segment_ = Rgb(0.0f);
    vertices_.push_back(vertex);
    pendingNext_ = true;
}

void TrainingPathRecorder::setNextVertex(float distance, const Rgb& emissionCorrection,
                                         bool directLight) {
    if (!pendingNext_ || vertices_.empty()) return;
    Vertex& vertex = vertices_.back();
    vertex.distance = distance;
    vertex.emissionCorrection = emissionCorrection;
    vertex.directLight = directLight;
    pendingNext_ = false;
}

void TrainingPathRecorder::finishPath(std::vector<guiding::TrainingSample>& out) {
    // The radiance after vertex k, summed from the end of the path: what the last recorded
    // vertex's segment gathered, plus each earlier segment on the way back.
    const size_t first = out.size();
    size_t made = 0;
    for (const Vertex& vertex : vertices_) made += vertex.distance > 0.0f ? 1 : 0;
    out.resize(first + made);
    Rgb after = segment_;
    size_t slot = first + made;
    for (size_t k = vertices_.size(); k-- > 0;) {
        const Vertex& vertex = vertices_[k];
        if (vertex.distance > 0.0f) {  // else its ray was never traced: no sample
            const Rgb estimate =
                incidentRadianceEstimate(after, vertex.throughputAfter, vertex.emissionCorrection);
            guiding::TrainingSample& sample = out[--slot];
            sample.position = vertex.position;
            sample.direction = vertex.direction;
            sample.pdf = vertex.pdf;
            sample.radiance = luminance(estimate);
            sample.distance = vertex.distance;
            sample.flags = vertex.directLight ? guiding::TrainingSampleFlags::DirectLight : 0u;
        }
        after += vertex.gatheredBefore;
    }
    vertices_.clear();
    pendingNext_ = false;
    segment_ = Rgb(0.0f);
}

}  // namespace pg
