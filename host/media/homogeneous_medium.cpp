#include "host/media/homogeneous_medium.h"

#include "shaders/shared/medium_shared.h"

namespace pg {

// Written once for both backends (shaders/shared/medium_shared.h).
Rgb mediumTransmittance(const Rgb& sigmaT, float distance) {
    return pg_shared::pgMediumTransmittance(sigmaT, distance);
}

MediumDistanceSample sampleMediumDistance(const Medium& medium, float tMax, float uChannel,
                                          float uDistance) {
    const pg_shared::PgMediumDistanceSample shared = pg_shared::pgSampleMediumDistance(
        medium.sigmaS, medium.sigmaT(), tMax, uChannel, uDistance);
    MediumDistanceSample sample;
    sample.scattered = shared.scattered;
    sample.distance = shared.distance;
    sample.weight = shared.weight;
    return sample;
}

}  // namespace pg
