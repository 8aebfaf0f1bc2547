// Exact, order-independent sums of floats for the film, written once for both backends: the
// value of a pixel is the same bit for bit whatever order its samples were added in, and two
// partial sums merge into exactly the sum of all their samples. That is what lets a render be
// split into sample ranges on many machines and merged into the very image a single process
// renders (tools/merge.cpp, host/film_shard_file.h), and it is more accurate than a running
// double mean besides.
//
// How (the carry-free binned accumulation of Demmel & Nguyen's reproducible summation, on an
// integer grid): every finite float is an integer m < 2^24 times 2^(E - 150), so it is an exact
// integer on a fixed-point grid whose least bit is 2^-149 (the smallest subnormal). The grid is
// cut into 32-bit digits at fixed positions. A sum keeps a window of three digits, the highest
// one any sample has reached and the two below (digits 0-2 until a sample reaches digit 3),
// each as a 64-bit two's-complement
// counter of the 32-bit pieces samples put into that digit; counters never carry into one
// another, so a digit's counter is the plain integer sum of its pieces (signed: 2^31 of them
// fit; a film holds at most INT_MAX passes, the renderer's sample counts being ints).
// Pieces below the window are dropped. Because the window only moves up and a digit inside the
// final window was inside it ever since any sample reached it, the final state is a function
// of the set of samples only: each digit of the final window holds the sum of every sample's
// piece in that digit. What is dropped is below 2^-64 of the largest sample, per sample.
//
// Squares (the variance's second moment) use the same window on their own grid: m^2 < 2^48
// times 2^(2E - 300), least bit 2^-298.
//
// Only uint operations, so the shader needs no 64-bit integers. Callers add finite values only
// (the integrators zero NaN/Inf samples and count them before they reach the film).
#ifndef PG_SHADERS_SHARED_EXACT_SUM_SHARED_H
#define PG_SHADERS_SHARED_EXACT_SUM_SHARED_H

#include "shaders/shared/common_subset.h"

#define PG_EXACT_SUM_WINDOW 3u        // digits kept
#define PG_EXACT_SUM_VALUE_BIAS 149   // grid bit 0 of values is 2^-149
#define PG_EXACT_SUM_SQUARE_BIAS 298  // grid bit 0 of squares is 2^-298

PG_SHARED_BEGIN

// All-zero memory is the zero sum. Seven words in this order (host/film_shard_file.h stores
// them as channels w = 0..6).
struct PgExactSum {
    uint base;   // the window's lowest digit (digit d covers grid bits 32 d .. 32 d + 31)
    uint low0;   // digit base + i as a 64-bit two's-complement counter (low, high words)
    uint high0;
    uint low1;
    uint high1;
    uint low2;
    uint high2;
};

PG_FN PgExactSum pgExactSumZero() {
    PgExactSum sum;
    sum.base = 0u;
    sum.low0 = 0u;
    sum.high0 = 0u;
    sum.low1 = 0u;
    sum.high1 = 0u;
    sum.low2 = 0u;
    sum.high2 = 0u;
    return sum;
}

// The code below selects instead of branching or indexing: a GPU runs it without divergence,
// and llvmpipe (lavapipe), which executes both sides of every `if` under a mask and spills
// dynamically indexed arrays to memory, runs it as straight-line SIMD code.

// Adds the signed 64-bit value (high:low) to the counter (high:low), modulo 2^64.
PG_FN void pgExactSumAddCounter(PG_INOUT(uint) low, PG_INOUT(uint) high, uint addLow,
                                uint addHigh) {
    const uint newLow = low + addLow;
    high = high + addHigh + (newLow < low ? 1u : 0u);
    low = newLow;
}

// Moves the window up so that its lowest digit is `base` (no-op when it already is or is
// higher): digits that fall below the window are dropped.
PG_FN void pgExactSumRaiseBase(PG_INOUT(PgExactSum) sum, uint base) {
    const uint shift = max(base, sum.base) - sum.base;  // 0, 1, 2, or >= 3: all dropped
    const uint low0 = shift == 0u ? sum.low0 : (shift == 1u ? sum.low1 : (shift == 2u ? sum.low2 : 0u));
    const uint high0 = shift == 0u ? sum.high0 : (shift == 1u ? sum.high1 : (shift == 2u ? sum.high2 : 0u));
    const uint low1 = shift == 0u ? sum.low1 : (shift == 1u ? sum.low2 : 0u);
    const uint high1 = shift == 0u ? sum.high1 : (shift == 1u ? sum.high2 : 0u);
    sum.low2 = shift == 0u ? sum.low2 : 0u;
    sum.high2 = shift == 0u ? sum.high2 : 0u;
    sum.low0 = low0;
    sum.high0 = high0;
    sum.low1 = low1;
    sum.high1 = high1;
    sum.base += shift;
}

// The piece of a value whose lowest piece is in digit `digit` that falls into digit
// `slotDigit`, as a signed 64-bit (low, high) pair: piece k of (piece0, piece1, piece2) for
// slotDigit = digit + k, 0 outside.
PG_FN uvec2 pgExactSumSlotPiece(uint slotDigit, uint digit, uint piece0, uint piece1,
                                uint piece2, bool negative) {
    const uint k = slotDigit - digit;  // wraps to a huge value below `digit`
    const uint piece = k == 0u ? piece0 : (k == 1u ? piece1 : (k == 2u ? piece2 : 0u));
    // -piece as a 64-bit two's complement: (0 - piece, all ones unless piece is 0).
    return negative ? uvec2(0u - piece, piece != 0u ? 0xFFFFFFFFu : 0u) : uvec2(piece, 0u);
}

// Adds (or, `negative`, subtracts) the non-negative integer (high:low, below 2^56) times grid
// bit `position`.
PG_FN void pgExactSumAddScaled(PG_INOUT(PgExactSum) sum, uint low, uint high, uint position,
                               bool negative) {
    const uint digit = position >> 5u;
    const uint shift = position & 31u;
    // The integer shifted left by `shift`, as three 32-bit pieces (x >> 1 >> (31 - shift) is
    // x >> (32 - shift) without a shift by 32 when shift is 0).
    const uint piece0 = low << shift;
    const uint piece1 = ((low >> 1u) >> (31u - shift)) | (high << shift);
    const uint piece2 = (high >> 1u) >> (31u - shift);
    const uint highest = digit + (piece2 != 0u ? 2u : (piece1 != 0u ? 1u : 0u));
    // A zero value leaves the window where it is.
    const bool zero = (low | high) == 0u;
    pgExactSumRaiseBase(sum, zero ? 0u : max(highest, PG_EXACT_SUM_WINDOW - 1u) -
                                             (PG_EXACT_SUM_WINDOW - 1u));
    const uvec2 add0 = pgExactSumSlotPiece(sum.base, digit, piece0, piece1, piece2, negative);
    const uvec2 add1 = pgExactSumSlotPiece(sum.base + 1u, digit, piece0, piece1, piece2, negative);
    const uvec2 add2 = pgExactSumSlotPiece(sum.base + 2u, digit, piece0, piece1, piece2, negative);
    pgExactSumAddCounter(sum.low0, sum.high0, add0.x, add0.y);
    pgExactSumAddCounter(sum.low1, sum.high1, add1.x, add1.y);
    pgExactSumAddCounter(sum.low2, sum.high2, add2.x, add2.y);
}

// A finite float as integer m < 2^24 and grid bit position E - 1 (E: the biased exponent, 1 for
// subnormals), so that value = +-m * 2^(position - 149).
PG_FN void pgExactSumDecompose(float value, PG_OUT(uint) mantissa, PG_OUT(uint) position,
                               PG_OUT(bool) negative) {
    const uint bits = floatBitsToUint(value);
    const uint biased = (bits >> 23u) & 0xFFu;
    mantissa = (bits & 0x7FFFFFu) | (biased != 0u ? 0x800000u : 0u);
    position = max(biased, 1u) - 1u;
    negative = (bits >> 31u) != 0u;
}

// sum += value (finite).
PG_FN void pgExactSumAdd(PG_INOUT(PgExactSum) sum, float value) {
    uint mantissa, position;
    bool negative;
    pgExactSumDecompose(value, mantissa, position, negative);
    pgExactSumAddScaled(sum, mantissa, 0u, position, negative);
}

// sum += value^2 (finite value; the square is exact: m^2 < 2^48 at grid bit 2 (E - 1) of the
// square grid, whose bit 0 is 2^-298).
PG_FN void pgExactSumAddSquare(PG_INOUT(PgExactSum) sum, float value) {
    uint mantissa, position;
    bool negative;
    pgExactSumDecompose(value, mantissa, position, negative);
    // m^2 with m = h 2^16 + l: h^2 2^32 + 2 h l 2^16 + l^2, in 32-bit words.
    const uint l = mantissa & 0xFFFFu;
    const uint h = mantissa >> 16u;
    const uint lowSquare = l * l;
    const uint cross = 2u * h * l;  // < 2^25
    const uint low = lowSquare + (cross << 16u);
    const uint high = h * h + (cross >> 16u) + (low < lowSquare ? 1u : 0u);
    pgExactSumAddScaled(sum, low, high, 2u * position, false);
}

// sum += other: the sum of both sets of samples, exactly as if they had been added one by one
// to a single sum in any order.
PG_FN void pgExactSumMerge(PG_INOUT(PgExactSum) sum, PgExactSum other) {
    pgExactSumRaiseBase(sum, other.base);
    pgExactSumRaiseBase(other, sum.base);
    pgExactSumAddCounter(sum.low0, sum.high0, other.low0, other.high0);
    pgExactSumAddCounter(sum.low1, sum.high1, other.low1, other.high1);
    pgExactSumAddCounter(sum.low2, sum.high2, other.low2, other.high2);
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_EXACT_SUM_SHARED_H
