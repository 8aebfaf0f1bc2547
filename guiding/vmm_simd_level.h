// Which instruction set the library's dispatching kernels use: the mixture pdf and per-lobe
// pdfs, the parallax warp, the cosine and BSDF products (vmm_math.h) and the E-step of the fit
// (fit_estep.h). By default the widest the CPU supports (AVX2+FMA, else SSE4.1), so results
// differ between machines by the documented SIMD-vs-scalar tolerances; setSimdLevel pins it,
// and SimdLevel::Scalar makes every dispatching kernel call its scalar reference (the *Scalar
// functions, expectationStepScalar), bit for bit, the baseline the shaders are held to.
//
// The level is one process-wide setting, read (relaxed atomic) at every dispatch. Set it before
// rendering or fitting starts: changing it while other threads evaluate mixtures is safe but
// gives a run that mixes levels.
#pragma once

#include <string>

namespace guiding {

enum class SimdLevel {
    Scalar,  // the scalar references
    Sse4,    // SSE4.1, 4 lobes per register (the build baseline: every x86-64 CPU it runs on)
    Avx2,    // AVX2 + FMA, 8 lobes per register
};

// The widest level this CPU supports (Avx2 with AVX2 and FMA, else Sse4).
SimdLevel bestSupportedSimdLevel();

// True if this CPU can run `level` (Scalar and Sse4 always; Avx2 with AVX2 and FMA).
bool simdLevelSupported(SimdLevel level);

// Pins the kernels to `level`. Throws std::invalid_argument naming the level and the CPU's best
// level when the CPU lacks it (Avx2 without AVX2/FMA) or the value is not a SimdLevel.
void setSimdLevel(SimdLevel level);

// The level in use (bestSupportedSimdLevel() until setSimdLevel is called).
SimdLevel activeSimdLevel();

// "scalar", "sse4", "avx2".
const char* simdLevelName(SimdLevel level);

// Parses "scalar", "sse4" or "avx2" (exactly, lower case) into *level; returns false (level
// untouched) for anything else.
bool parseSimdLevel(const std::string& text, SimdLevel* level);

}  // namespace guiding
