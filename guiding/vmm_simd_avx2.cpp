// AVX2 + FMA instantiation (Width 8) of the mixture kernels. Every header with inline code is
// included *before* the target pragma, so only the kernels below (internal linkage) are
// compiled for AVX2; callers must check cpuSupportsAvx2() first.
#include "guiding/vmf_lobe.h"
#include "guiding/vmm.h"
#include "guiding/vmm_simd.h"
#include "guiding/simd_target.h"

PG_BEGIN_AVX2_REGION

#include "guiding/vmm_simd_ops_avx2.h"
#include "guiding/vmm_simd_kernels.h"
#include "guiding/vmm_simd_product_kernels.h"

namespace guiding {

template <>
float mixtureLobePdfsSimd<8>(const VMFMixture& mixture, glm::vec3 direction,
                             float* weightedLobePdf) {
    return mixtureLobePdfsKernel<Avx2Ops>(mixture, direction.x, direction.y, direction.z,
                                          weightedLobePdf);
}

template <>
float mixturePdfSimd<8>(const VMFMixture& mixture, glm::vec3 direction) {
    return mixturePdfKernel<Avx2Ops>(mixture, direction.x, direction.y, direction.z);
}

template <>
void warpMixtureSimd<8>(const VMFMixture& mixture, glm::vec3 referencePoint,
                        glm::vec3 queryPoint, VMFMixture& warped) {
    const WarpOffset offset = makeWarpOffset(referencePoint, queryPoint);
    warpMixtureKernel<Avx2Ops>(mixture, offset.x, offset.y, offset.z, offset.maxAbs, warped);
}

template <>
float mixturePdfWithNormalizationsSimd<8>(const VMFMixture& mixture, const float* normalization,
                                          glm::vec3 direction) {
    return mixturePdfWithNormalizationsKernel<Avx2Ops>(mixture, normalization, direction.x,
                                                   direction.y, direction.z);
}

template <>
void mixtureNormalizationsSimd<8>(const VMFMixture& mixture, float* normalization) {
    mixtureNormalizationsKernel<Avx2Ops>(mixture, normalization);
}

template <>
bool normalizedProductSimd<8>(const VMFMixture& mixture, const ProductFactor* factors,
                              int factorCount, VMFMixture& product,
                              const float* inputNormalization, float* normalization) {
    return normalizedProductKernel<Avx2Ops>(mixture, inputNormalization, factors, factorCount,
                                        product, normalization);
}

template <>
void productLanesSimd<8>(const VMFMixture& mixture, const ProductFactor& factor,
                         ProductLanes& lanes) {
    productLanesKernel<Avx2Ops>(mixture, factor, lanes);
}

}  // namespace guiding

PG_END_AVX2_REGION
