// The film's exact sums (shaders/shared/exact_sum_shared.h, host/film_sums.h): exact against a
// long-double / integer reference, independent of the order of the samples, mergeable into
// exactly the sequential state, at the extremes of float (subnormals, the largest finite value,
// huge dynamic range within one pixel, negative values).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "host/film_sums.h"

namespace pg {
namespace {

using PgExactSumWords = std::array<uint32_t, 7>;

ExactSum sumOf(const std::vector<float>& values) {
    ExactSum sum = pg_shared::pgExactSumZero();
    for (float v : values) pg_shared::pgExactSumAdd(sum, v);
    return sum;
}

ExactSum squaresOf(const std::vector<float>& values) {
    ExactSum sum = pg_shared::pgExactSumZero();
    for (float v : values) pg_shared::pgExactSumAddSquare(sum, v);
    return sum;
}

double valueOf(const ExactSum& sum, int bias) {
    const DoubleDouble v = exactSumValue(sum, bias);
    return v.hi + v.lo;
}

// Mixed magnitudes: ordinary radiance, fireflies 1e12 brighter, tiny values, exact zeros.
std::vector<float> mixedSamples(size_t count, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<float> values(count);
    for (float& v : values) {
        const float u = unit(random);
        if (u < 0.05f) v = 0.0f;
        else if (u < 0.07f) v = 1e12f * unit(random);
        else if (u < 0.1f) v = 1e-30f * unit(random);
        else v = unit(random);
    }
    return values;
}

TEST(ExactSum, ZeroIsAllZeroMemory) {
    const ExactSum zero = pg_shared::pgExactSumZero();
    EXPECT_EQ(zero.base, 0u);
    const PgExactSumWords words = std::bit_cast<PgExactSumWords>(zero);
    for (uint32_t w : words) EXPECT_EQ(w, 0u);
    EXPECT_EQ(valueOf(zero, PG_EXACT_SUM_VALUE_BIAS), 0.0);
    EXPECT_EQ(exactMean(zero, 0), 0.0f);
}

TEST(ExactSum, SmallIntegerSumsAreExact) {
    // 1 + 2 + ... + 1000 and the squares: integers well inside the window.
    std::vector<float> values;
    for (int i = 1; i <= 1000; ++i) values.push_back(float(i));
    EXPECT_EQ(valueOf(sumOf(values), PG_EXACT_SUM_VALUE_BIAS), 500500.0);
    EXPECT_EQ(valueOf(squaresOf(values), PG_EXACT_SUM_SQUARE_BIAS), 333833500.0);
    EXPECT_EQ(exactMean(sumOf(values), values.size()), 500.5f);
}

TEST(ExactSum, MatchesLongDoubleReferenceOnOrdinaryRadiance) {
    // Values in [0.5, 1) with 24-bit mantissas: a long double (64-bit mantissa on x86) sums
    // 4096 of them exactly (partial sums below 2^12 in steps of 2^-24), as does the window.
    std::mt19937 random(3);
    std::uniform_real_distribution<float> unit(0.5f, 1.0f);
    std::vector<float> values(4096);
    for (float& v : values) v = unit(random);
    long double reference = 0.0L;
    for (float v : values) reference += (long double)v;
    const DoubleDouble sum = exactSumValue(sumOf(values), PG_EXACT_SUM_VALUE_BIAS);
    EXPECT_EQ((long double)sum.hi + (long double)sum.lo, reference);
    // Squares of 12-bit values (multiples of 2^-12 in [0, 1)): 24-bit squares, summed exactly
    // by the long double too.
    std::vector<float> coarse(4096);
    long double squares = 0.0L;
    for (float& v : coarse) {
        v = std::floor(unit(random) * 4096.0f) / 4096.0f;
        squares += (long double)v * (long double)v;
    }
    const DoubleDouble sq = exactSumValue(squaresOf(coarse), PG_EXACT_SUM_SQUARE_BIAS);
    EXPECT_EQ((long double)sq.hi + (long double)sq.lo, squares);
}

TEST(ExactSum, StateDoesNotDependOnOrder) {
    std::vector<float> values = mixedSamples(5000, 11);
    const ExactSum forward = sumOf(values);
    const ExactSum forwardSquares = squaresOf(values);
    std::reverse(values.begin(), values.end());
    EXPECT_TRUE(exactSumsEqual(forward, sumOf(values)));
    EXPECT_TRUE(exactSumsEqual(forwardSquares, squaresOf(values)));
    std::mt19937 random(5);
    for (int trial = 0; trial < 5; ++trial) {
        std::shuffle(values.begin(), values.end(), random);
        EXPECT_TRUE(exactSumsEqual(forward, sumOf(values)));
        EXPECT_TRUE(exactSumsEqual(forwardSquares, squaresOf(values)));
    }
}

TEST(ExactSum, MergeOfPartsEqualsTheWholeInAnyOrder) {
    const std::vector<float> values = mixedSamples(3000, 17);
    const ExactSum whole = sumOf(values);
    const ExactSum wholeSquares = squaresOf(values);
    // Unequal parts, one of them holding the only fireflies, merged in several orders.
    const size_t cuts[] = {0, 7, 1000, 1001, 2500, 3000};
    std::vector<ExactSum> parts, partSquares;
    for (size_t i = 0; i + 1 < std::size(cuts); ++i) {
        const std::vector<float> part(values.begin() + long(cuts[i]),
                                      values.begin() + long(cuts[i + 1]));
        parts.push_back(sumOf(part));
        partSquares.push_back(squaresOf(part));
    }
    std::vector<size_t> order(parts.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    do {
        ExactSum merged = pg_shared::pgExactSumZero(), mergedSquares = merged;
        for (size_t i : order) {
            pg_shared::pgExactSumMerge(merged, parts[i]);
            pg_shared::pgExactSumMerge(mergedSquares, partSquares[i]);
        }
        ASSERT_TRUE(exactSumsEqual(merged, whole));
        ASSERT_TRUE(exactSumsEqual(mergedSquares, wholeSquares));
    } while (std::next_permutation(order.begin(), order.end()));
}

TEST(ExactSum, ExtremesOfFloat) {
    const float denormMin = std::numeric_limits<float>::denorm_min();
    const float largest = std::numeric_limits<float>::max();
    // The smallest subnormal, 1000 times: exact.
    EXPECT_EQ(valueOf(sumOf(std::vector<float>(1000, denormMin)), PG_EXACT_SUM_VALUE_BIAS),
              1000.0 * double(denormMin));
    // The largest finite float, 1000 times (beyond float, within the grid): exact.
    EXPECT_EQ(valueOf(sumOf(std::vector<float>(1000, largest)), PG_EXACT_SUM_VALUE_BIAS),
              1000.0 * double(largest));
    EXPECT_EQ(valueOf(squaresOf({largest, largest}), PG_EXACT_SUM_SQUARE_BIAS),
              2.0 * double(largest) * double(largest));
    EXPECT_EQ(valueOf(squaresOf({denormMin}), PG_EXACT_SUM_SQUARE_BIAS),
              double(denormMin) * double(denormMin));
    // A firefly 2^40 above the rest keeps the rest exactly (they are within the window).
    std::vector<float> values(100, 0.75f);
    values.push_back(0x1p40f);
    EXPECT_EQ(valueOf(sumOf(values), PG_EXACT_SUM_VALUE_BIAS), 75.0 + 0x1p40);
    // What falls below the window is below 2^-64 of the largest sample.
    const ExactSum wide = sumOf({1e30f, 1.0f, 1e-30f});
    const double largeSample = double(1e30f);
    EXPECT_NEAR(valueOf(wide, PG_EXACT_SUM_VALUE_BIAS) - largeSample, 1.0, largeSample * 0x1p-64);
}

TEST(ExactSum, NegativeValuesCancelExactly) {
    std::vector<float> values = mixedSamples(2000, 23);
    const size_t n = values.size();
    for (size_t i = 0; i < n; ++i) values.push_back(-values[i]);
    const ExactSum sum = sumOf(values);
    EXPECT_EQ(valueOf(sum, PG_EXACT_SUM_VALUE_BIAS), 0.0);
    EXPECT_EQ(exactMean(sumOf({-0.5f, -0.25f}), 2), -0.375f);
    EXPECT_EQ(exactMean(sumOf({-0.0f, 0.0f}), 2), 0.0f);
}

// The variance of the mean, M2 / ((n - 1) n), by the two-pass formula in long double.
double twoPassVarianceOfMean(const std::vector<float>& values) {
    long double mean = 0.0L;
    for (float v : values) mean += (long double)v;
    mean /= (long double)values.size();
    long double m2 = 0.0L;
    for (float v : values) m2 += ((long double)v - mean) * ((long double)v - mean);
    const long double n = (long double)values.size();
    return double(m2 / ((n - 1.0L) * n));
}

TEST(ExactSum, VarianceOfMean) {
    // All equal: exactly 0, even when the sum of squares does not fit a double exactly.
    const std::vector<float> constant(1000, 0.1f);
    EXPECT_EQ(exactVarianceOfMean(sumOf(constant), squaresOf(constant), constant.size()), 0.0f);
    // Against the two-pass formula in long double.
    const std::vector<float> values = mixedSamples(777, 29);
    const double expected = twoPassVarianceOfMean(values);
    EXPECT_NEAR(exactVarianceOfMean(sumOf(values), squaresOf(values), values.size()), expected,
                1e-6 * expected);
    EXPECT_EQ(exactVarianceOfMean(sumOf({2.0f}), squaresOf({2.0f}), 1), 0.0f);
    // Nearly constant pixels (sigma / mean down to 1e-7, samples a few ulp apart): the
    // cancellation of S2 - S1^2 / n by (mean / sigma)^2 stays far below float's precision.
    for (float spread : {1e-3f, 1e-5f, 1e-6f, 1.2e-7f}) {
        std::mt19937 random(37);
        std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
        std::vector<float> near(1000);
        for (float& v : near) v = 0.7f * (1.0f + spread * unit(random));
        const double reference = twoPassVarianceOfMean(near);
        EXPECT_NEAR(exactVarianceOfMean(sumOf(near), squaresOf(near), near.size()), reference,
                    1e-5 * reference)
            << "spread " << spread;
    }
}

TEST(FilmSums, MergeNamesWhatDiffers) {
    FilmSums a = FilmSums::zero(2, 2, true, false, false);
    FilmSums b = FilmSums::zero(2, 3, true, false, false);
    try {
        mergeFilmSums(a, b);
        FAIL() << "merged films of different sizes";
    } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("2x2 and 2x3"), std::string::npos) << error.what();
    }
    FilmSums c = FilmSums::zero(2, 2, false, false, false);
    try {
        mergeFilmSums(a, c);
        FAIL() << "merged a film with a variance layer and one without";
    } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("variance"), std::string::npos) << error.what();
    }
}

}  // namespace
}  // namespace pg
