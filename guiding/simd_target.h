// Compiling a region of a translation unit for AVX2 + FMA, for GCC (target pragma) and clang
// (attribute push; clang ignores the GCC pragma). Put every #include *before*
// PG_BEGIN_AVX2_REGION so that no inline function of a shared header is emitted with AVX2
// instructions, and call the region's functions only after a run-time CPU check.
//
// The functions that code outside the region calls must not take or return a 256-bit vector,
// nor tail-call a region function that does unless it is inlined: GCC ends such functions
// without vzeroupper, and returning to the SSE code with the upper halves of the ymm registers
// dirty made a whole guided render pass 17% slower (measured: a product kernel that tail-called
// a helper taking the weight sum as a __m256d; perf charged the time to unrelated code).
#pragma once

#if defined(__clang__)
#define PG_BEGIN_AVX2_REGION \
    _Pragma("clang attribute push(__attribute__((target(\"avx2,fma\"))), apply_to = function)")
#define PG_END_AVX2_REGION _Pragma("clang attribute pop")
#else
#define PG_BEGIN_AVX2_REGION _Pragma("GCC push_options") _Pragma("GCC target(\"avx2,fma\")")
#define PG_END_AVX2_REGION _Pragma("GCC pop_options")
#endif
