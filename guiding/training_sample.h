// One training sample of the guiding field (the record of ../shared/formats/guiding-samples.md):
// a Monte Carlo estimate of incident radiance at `position` along `direction`, sampled with
// solid-angle density `pdf`. The sample weight of the paper's Eq. 16 is radiance / pdf.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace guiding {

namespace TrainingSampleFlags {
enum : uint32_t {
    DirectLight = 1u << 0,  // radiance comes from an emitter seen at the next vertex
};
}

struct TrainingSample {
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, 1.0f};  // unit, pointing away from position
    float pdf = 1.0f;                       // > 0
    float radiance = 0.0f;                  // >= 0, scalar
    float distance = 0.0f;                  // > 0, +inf for the environment
    uint32_t flags = 0;
};

// Why a sample was refused (counted by the field, never fed into a fit).
enum class SampleRejection : uint32_t {
    None = 0,
    NonFiniteValue,     // NaN/Inf in position, direction, pdf or radiance
    NegativeRadiance,
    NonPositivePdf,
    NonUnitDirection,   // |length - 1| above tolerance
    NonPositiveDistance,
};

// Classifies a sample (pure). Distances of +inf are valid (environment); NaN is not.
SampleRejection classifyTrainingSample(const TrainingSample& sample);

}  // namespace guiding
