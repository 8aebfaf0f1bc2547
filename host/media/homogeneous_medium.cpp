#include "host/media/homogeneous_medium.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pg {

Rgb mediumTransmittance(const Rgb& sigmaT, float distance) {
    Rgb result(1.0f);
    for (int c = 0; c < 3; ++c) {
        if (sigmaT[c] > 0.0f) result[c] = std::isinf(distance) ? 0.0f : std::exp(-sigmaT[c] * distance);
    }
    return result;
}

MediumDistanceSample sampleMediumDistance(const Medium& medium, float tMax, float uChannel,
                                          float uDistance) {
    MediumDistanceSample sample;
    const Rgb sigmaT = medium.sigmaT();
    const bool scatters = std::max({medium.sigmaS.x, medium.sigmaS.y, medium.sigmaS.z}) > 0.0f;
    if (!scatters) {  // pure absorber: the analytic transmittance, no event to sample
        sample.distance = tMax;
        sample.weight = mediumTransmittance(sigmaT, tMax);
        return sample;
    }
    const int channel = std::min(int(uChannel * 3.0f), 2);
    const float distance = sigmaT[channel] > 0.0f
                               ? -std::log1p(-uDistance) / sigmaT[channel]
                               : std::numeric_limits<float>::infinity();
    if (distance < tMax) {
        const Rgb transmittance = mediumTransmittance(sigmaT, distance);
        const float density = (sigmaT.x * transmittance.x + sigmaT.y * transmittance.y +
                               sigmaT.z * transmittance.z) / 3.0f;
        sample.scattered = true;
        sample.distance = distance;
        sample.weight = density > 0.0f ? medium.sigmaS * transmittance / density : Rgb(0.0f);
        return sample;
    }
    const Rgb transmittance = mediumTransmittance(sigmaT, tMax);
    const float probability = (transmittance.x + transmittance.y + transmittance.z) / 3.0f;
    sample.distance = tMax;
    sample.weight = probability > 0.0f ? transmittance / probability : Rgb(0.0f);
    return sample;
}

}  // namespace pg
