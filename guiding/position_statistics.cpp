#include "guiding/position_statistics.h"

namespace guiding {

void PositionStatistics::add(const glm::vec3& position) {
    if (count_ == 0) pivot_ = glm::dvec3(position);
    // Welford's update on offsets from the pivot.
    ++count_;
    const glm::dvec3 offset = glm::dvec3(position) - pivot_;
    const glm::dvec3 delta = offset - meanOffset_;
    meanOffset_ += delta / static_cast<double>(count_);
    m2_ += delta * (offset - meanOffset_);
    bounds_.extend(position);
}

void PositionStatistics::addBatch(std::span<const glm::vec3> positions) {
    if (positions.empty()) return;
    PositionStatistics batch;
    batch.count_ = positions.size();
    batch.pivot_ = count_ > 0 ? pivot_ : glm::dvec3(positions.front());
    glm::dvec3 sum(0.0);
    for (const glm::vec3& position : positions) {
        sum += glm::dvec3(position) - batch.pivot_;
        batch.bounds_.extend(position);
    }
    batch.meanOffset_ = sum / static_cast<double>(batch.count_);
    glm::dvec3 m2(0.0);
    for (const glm::vec3& position : positions) {
        const glm::dvec3 deviation = glm::dvec3(position) - batch.pivot_ - batch.meanOffset_;
        m2 += deviation * deviation;
    }
    batch.m2_ = m2;
    merge(batch);
}

void PositionStatistics::merge(const PositionStatistics& other) {
    if (other.count_ == 0) return;
    if (count_ == 0) {
        *this = other;
        return;
    }
    // Chan et al.: combine (n_a, mean_a, M2_a) and (n_b, mean_b, M2_b), means relative to our
    // pivot so that the difference of means is computed between small numbers.
    const double countA = static_cast<double>(count_);
    const double countB = static_cast<double>(other.count_);
    const double total = countA + countB;
    const glm::dvec3 otherMeanOffset = (other.pivot_ - pivot_) + other.meanOffset_;
    const glm::dvec3 delta = otherMeanOffset - meanOffset_;
    meanOffset_ += delta * (countB / total);
    m2_ += other.m2_ + delta * delta * (countA * countB / total);
    count_ += other.count_;
    bounds_.extend(other.bounds_);
}

glm::dvec3 PositionStatistics::variance() const {
    if (count_ < 2) return glm::dvec3(0.0);
    return glm::max(m2_ / static_cast<double>(count_), glm::dvec3(0.0));
}

PositionStatistics PositionStatistics::fromState(const State& state) {
    PositionStatistics statistics;
    statistics.count_ = state.count;
    statistics.pivot_ = state.pivot;
    statistics.meanOffset_ = state.meanOffset;
    statistics.m2_ = state.m2;
    statistics.bounds_ = state.bounds;
    return statistics;
}

}  // namespace guiding
