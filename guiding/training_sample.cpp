#include "guiding/training_sample.h"

#include <cmath>

namespace guiding {

namespace {
// |length - 1| above this marks a direction as non-unit. Float normalisation leaves errors of a
// few 1e-7; 1e-3 accepts directions that went through a float transform and rejects real bugs.
constexpr float kUnitLengthTolerance = 1e-3f;
}  // namespace

SampleRejection classifyTrainingSample(const TrainingSample& sample) {
    const bool finite = std::isfinite(sample.position.x) && std::isfinite(sample.position.y) &&
                        std::isfinite(sample.position.z) && std::isfinite(sample.direction.x) &&
                        std::isfinite(sample.direction.y) && std::isfinite(sample.direction.z) &&
                        std::isfinite(sample.pdf) && std::isfinite(sample.radiance) &&
                        !std::isnan(sample.distance);
    if (!finite) return SampleRejection::NonFiniteValue;
    if (sample.radiance < 0.0f) return SampleRejection::NegativeRadiance;
    if (!(sample.pdf > 0.0f)) return SampleRejection::NonPositivePdf;
    const double lengthSquared = double(sample.direction.x) * sample.direction.x +
                                 double(sample.direction.y) * sample.direction.y +
                                 double(sample.direction.z) * sample.direction.z;
    // |length - 1| > tolerance, on the square (no square root).
    constexpr double kLongest = (1.0 + double(kUnitLengthTolerance)) * (1.0 + double(kUnitLengthTolerance));
    constexpr double kShortest = (1.0 - double(kUnitLengthTolerance)) * (1.0 - double(kUnitLengthTolerance));
    if (lengthSquared > kLongest || lengthSquared < kShortest) {
        return SampleRejection::NonUnitDirection;
    }
    if (!(sample.distance > 0.0f)) return SampleRejection::NonPositiveDistance;  // +inf is valid
    return SampleRejection::None;
}

}  // namespace guiding
