#include "host/media/homogeneous_medium.h"

namespace pg {

// Written once for both backends (shaders/shared/medium_shared.h).
Rgb mediumTransmittance(const Rgb& sigmaT, float distance) {
    return pg_shared::pgMediumTransmittance(sigmaT, distance);
}

MediumDistanceSample sampleMediumDistance(const Medium& medium, float tMax, float uChannel,
                                          float uDistance) {
    return pg_shared::pgSampleMediumDistance(medium.sigmaS, medium.sigmaT(), tMax, uChannel,
                                             uDistance);
}

}  // namespace pg
