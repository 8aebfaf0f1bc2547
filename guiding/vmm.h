// Parallax-aware von Mises-Fisher mixture (Sec. 3.1 and 4.3): up to kMaxLobes lobes in
// structure-of-arrays form so that SIMD kernels process 4 (SSE) or 8 (AVX) lobes per register.
// Lanes at or beyond lobeCount are padding: weight 0, kappa 0, mean (0,0,1), distance +inf.
// This is the contract between the mixture/fitting code and the field; members may be added.
#pragma once

#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

namespace guiding {

constexpr int kMaxLobes = 32;

struct alignas(64) VMFMixture {
    float weight[kMaxLobes];    // pi_k, sum to 1 over the active lobes
    float kappa[kMaxLobes];     // concentration, >= 0
    float meanX[kMaxLobes];     // mu_k (unit) at the reference point
    float meanY[kMaxLobes];
    float meanZ[kMaxLobes];
    float distance[kMaxLobes];  // d_k of Eq. 34 (harmonic-mean distance), +inf: no parallax
    int32_t lobeCount = 0;

    // Every lane starts as padding (weight 0, kappa 0, mean (0,0,1), distance +inf), so a
    // default-constructed mixture is empty and safe to hand to the SIMD kernels.
    VMFMixture() {
        for (int lane = 0; lane < kMaxLobes; ++lane) {
            weight[lane] = 0.0f;
            kappa[lane] = 0.0f;
            meanX[lane] = 0.0f;
            meanY[lane] = 0.0f;
            meanZ[lane] = 1.0f;
            distance[lane] = std::numeric_limits<float>::infinity();
        }
    }
};

}  // namespace guiding
