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
                                     float pdf, const Rgb& throughputAfter,
                                     const Rgb& radianceSoFar) {
    Vertex vertex;
    vertex.position = position;
    vertex.direction = direction;
    vertex.pdf = pdf;
    vertex.throughputAfter = throughputAfter;
    vertex.radianceBefore = radianceSoFar;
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

void TrainingPathRecorder::finishPath(const Rgb& finalRadiance,
                                      std::vector<guiding::TrainingSample>& out) {
    for (const Vertex& vertex : vertices_) {
        if (!(vertex.distance > 0.0f)) continue;  // its ray was never traced
        const Rgb after = glm::max(finalRadiance - vertex.radianceBefore, Rgb(0.0f));
        const Rgb estimate =
            incidentRadianceEstimate(after, vertex.throughputAfter, vertex.emissionCorrection);
        guiding::TrainingSample sample;
        sample.position = vertex.position;
        sample.direction = vertex.direction;
        sample.pdf = vertex.pdf;
        sample.radiance = luminance(estimate);
        sample.distance = vertex.distance;
        sample.flags = vertex.directLight ? guiding::TrainingSampleFlags::DirectLight : 0u;
        out.push_back(sample);
    }
    vertices_.clear();
    pendingNext_ = false;
}

}  // namespace pg
