// SSE4.1 instantiation (Width 4) of the mixture kernels, and the run-time ISA query.
#include "guiding/vmm_simd.h"

#include "guiding/vmm_simd_ops_sse.h"
#include "guiding/vmm_simd_kernels.h"
#include "guiding/vmm_simd_product_kernels.h"

namespace guiding {

template <>
float mixtureLobePdfsSimd<4>(const VMFMixture& mixture, glm::vec3 direction,
                             float* weightedLobePdf) {
    return mixtureLobePdfsKernel<SseOps>(mixture, direction.x, direction.y, direction.z,
                                         weightedLobePdf);
}

template <>
float mixturePdfSimd<4>(const VMFMixture& mixture, glm::vec3 direction) {
    return mixturePdfKernel<SseOps>(mixture, direction.x, direction.y, direction.z);
}

template <>
void warpMixtureSimd<4>(const VMFMixture& mixture, glm::vec3 referencePoint,
                        glm::vec3 queryPoint, VMFMixture& warped) {
    const WarpOffset offset = makeWarpOffset(referencePoint, queryPoint);
    warpMixtureKernel<SseOps>(mixture, offset.x, offset.y, offset.z, offset.maxAbs, warped);
}

template <>
float mixturePdfWithNormalizationsSimd<4>(const VMFMixture& mixture, const float* normalization,
                                          glm::vec3 direction) {
    return mixturePdfWithNormalizationsKernel<SseOps>(mixture, normalization, direction.x,
                                                   direction.y, direction.z);
}

template <>
void mixtureNormalizationsSimd<4>(const VMFMixture& mixture, float* normalization) {
    mixtureNormalizationsKernel<SseOps>(mixture, normalization);
}

template <>
bool normalizedProductSimd<4>(const VMFMixture& mixture, const ProductFactor* factors,
                              int factorCount, VMFMixture& product,
                              const float* inputNormalization, float* normalization) {
    return normalizedProductKernel<SseOps>(mixture, inputNormalization, factors, factorCount,
                                        product, normalization);
}

template <>
void productLanesSimd<4>(const VMFMixture& mixture, const ProductFactor& factor,
                         ProductLanes& lanes) {
    productLanesKernel<SseOps>(mixture, factor, lanes);
}

bool cpuSupportsAvx2() {
    static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return supported;
}

int preferredSimdWidth() { return cpuSupportsAvx2() ? 8 : 4; }

}  // namespace guiding
