// SIMD kernels of the mixture math (vmm_math.h), with the lane width as a template parameter
// (STYLE.md 5): Width 4 is SSE4.1 (the build baseline, vmm_simd_sse.cpp), Width 8 is AVX2+FMA
// (vmm_simd_avx2.cpp, compiled for that ISA by a target pragma and only to be called when
// cpuSupportsAvx2() is true). The scalar references are the *Scalar functions of vmm_math.h;
// the tests hold the two together within 1e-6 relative.
#pragma once

#include <glm/glm.hpp>

#include "guiding/vmm.h"

namespace guiding {

// Per-lobe pi_k v(w | Theta_k) for all kMaxLobes lanes (0 on padding lanes).
//   weightedLobePdf: kMaxLobes floats, written.  returns their sum.
template <int Width>
float mixtureLobePdfsSimd(const VMFMixture& mixture, glm::vec3 direction,
                          float* weightedLobePdf);

// Sum over lobes of pi_k v(w | Theta_k) (no per-lobe output; lobeCount 0 gives 0 here, the
// dispatching mixturePdf handles the empty mixture).
template <int Width>
float mixturePdfSimd(const VMFMixture& mixture, glm::vec3 direction);

// Eq. 31-32 for every lane, with the semantics of warpMixtureScalar (vmm_math.h). `warped` must
// be a distinct mixture; every lane of it is written (lobeCount copied).
template <int Width>
void warpMixtureSimd(const VMFMixture& mixture, glm::vec3 referencePoint, glm::vec3 queryPoint,
                     VMFMixture& warped);

template <> float mixtureLobePdfsSimd<4>(const VMFMixture&, glm::vec3, float*);
template <> float mixturePdfSimd<4>(const VMFMixture&, glm::vec3);
template <> void warpMixtureSimd<4>(const VMFMixture&, glm::vec3, glm::vec3, VMFMixture&);
template <> float mixtureLobePdfsSimd<8>(const VMFMixture&, glm::vec3, float*);
template <> float mixturePdfSimd<8>(const VMFMixture&, glm::vec3);
template <> void warpMixtureSimd<8>(const VMFMixture&, glm::vec3, glm::vec3, VMFMixture&);

// p - x of Eq. 32 (reference point minus query point) with each component clamped to
// [-FLT_MAX, FLT_MAX], and its largest absolute component: the common input of the scalar and
// SIMD warps (defined once, in vmm_simd_sse.cpp, so every ISA sees the same values).
struct WarpOffset {
    float x, y, z;
    float maxAbs;
};
WarpOffset makeWarpOffset(glm::vec3 referencePoint, glm::vec3 queryPoint);

// True if the running CPU has AVX2 and FMA (checked once with __builtin_cpu_supports).
bool cpuSupportsAvx2();

// Widest lane count usable on this CPU: 8 with AVX2+FMA, else 4.
int preferredSimdWidth();

}  // namespace guiding
