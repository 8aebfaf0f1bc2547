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
// another, so a digit's counter is the plain integer sum of its pieces (2^32 of them fit).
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

// All-zero memory is the zero sum.
struct PgExactSum {
    uint base;      // the window's lowest digit (digit d covers grid bits 32 d .. 32 d + 31)
    uint words[6];  // digit base + i as a 64-bit two's-complement counter:
                    // words[2 i] its low word, words[2 i + 1] its high word
};

PG_FN PgExactSum pgExactSumZero() {
    PgExactSum sum;
    sum.base = 0u;
    for (uint i = 0u; i < 6u; ++i) sum.words[i] = 0u;
    return sum;
}

// Moves the window up so that its lowest digit is `base` (no-op when it already is or is
// higher): digits that fall below the window are dropped.
PG_FN void pgExactSumRaiseBase(PG_INOUT(PgExactSum) sum, uint base) {
    if (base <= sum.base) return;
    const uint shift = base - sum.base;
    for (uint i = 0u; i < PG_EXACT_SUM_WINDOW; ++i) {
        const uint source = i + shift;
        const bool kept = source < PG_EXACT_SUM_WINDOW;
        sum.words[2u * i] = kept ? sum.words[2u * source] : 0u;
        sum.words[2u * i + 1u] = kept ? sum.words[2u * source + 1u] : 0u;
    }
    sum.base = base;
}

// Adds (or, `negative`, subtracts) the 32-bit piece `piece` to the counter of digit `digit`
// if that digit is inside the window.
PG_FN void pgExactSumAddPiece(PG_INOUT(PgExactSum) sum, uint digit, uint piece, bool negative) {
    if (piece == 0u || digit < sum.base || digit >= sum.base + PG_EXACT_SUM_WINDOW) return;
    const uint i = digit - sum.base;
    const uint low = sum.words[2u * i];
    if (negative) {
        sum.words[2u * i] = low - piece;
        sum.words[2u * i + 1u] -= low < piece ? 1u : 0u;
    } else {
        const uint newLow = low + piece;
        sum.words[2u * i] = newLow;
        sum.words[2u * i + 1u] += newLow < low ? 1u : 0u;
    }
}

// Adds (or subtracts) the non-negative integer (high:low, below 2^56) times grid bit
// `position`.
PG_FN void pgExactSumAddScaled(PG_INOUT(PgExactSum) sum, uint low, uint high, uint position,
                               bool negative) {
    if (low == 0u && high == 0u) return;
    const uint digit = position >> 5u;
    const uint shift = position & 31u;
    // The integer shifted left by `shift`, as three 32-bit pieces (x >> 1 >> (31 - shift) is
    // x >> (32 - shift) without a shift by 32 when shift is 0).
    const uint piece0 = low << shift;
    const uint piece1 = ((low >> 1u) >> (31u - shift)) | (high << shift);
    const uint piece2 = (high >> 1u) >> (31u - shift);
    const uint highest = digit + (piece2 != 0u ? 2u : (piece1 != 0u ? 1u : 0u));
    pgExactSumRaiseBase(sum, max(highest, PG_EXACT_SUM_WINDOW - 1u) - (PG_EXACT_SUM_WINDOW - 1u));
    pgExactSumAddPiece(sum, digit, piece0, negative);
    pgExactSumAddPiece(sum, digit + 1u, piece1, negative);
    pgExactSumAddPiece(sum, digit + 2u, piece2, negative);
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
    for (uint i = 0u; i < PG_EXACT_SUM_WINDOW; ++i) {
        const uint low = sum.words[2u * i];
        const uint newLow = low + other.words[2u * i];
        sum.words[2u * i] = newLow;
        sum.words[2u * i + 1u] += other.words[2u * i + 1u] + (newLow < low ? 1u : 0u);
    }
}

PG_SHARED_END

#endif  // PG_SHADERS_SHARED_EXACT_SUM_SHARED_H
