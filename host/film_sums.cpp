#include "host/film_sums.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pg {
namespace {

// Knuth's TwoSum: a + b = s + e exactly.
DoubleDouble twoSum(double a, double b) {
    const double s = a + b;
    const double bb = s - a;
    return {s, (a - (s - bb)) + (b - bb)};
}

DoubleDouble add(DoubleDouble a, double b) {
    const DoubleDouble s = twoSum(a.hi, b);
    return twoSum(s.hi, s.lo + a.lo);
}

}  // namespace

DoubleDouble exactSumValue(const ExactSum& sum, int bias) {
    // Digit base + i is counter i: high word (signed) * 2^32 + low word, both exact doubles,
    // added from the most significant term down.
    const uint32_t lows[3] = {sum.low0, sum.low1, sum.low2};
    const uint32_t highs[3] = {sum.high0, sum.high1, sum.high2};
    DoubleDouble value;
    for (int i = int(PG_EXACT_SUM_WINDOW) - 1; i >= 0; --i) {
        const int digit = int(sum.base) + i;
        const int exponent = 32 * digit - bias;
        value = add(value, std::ldexp(double(int32_t(highs[i])), exponent + 32));
        value = add(value, std::ldexp(double(lows[i]), exponent));
    }
    return value;
}

bool exactSumsEqual(const ExactSum& a, const ExactSum& b) {
    return a.base == b.base && a.low0 == b.low0 && a.high0 == b.high0 && a.low1 == b.low1 &&
           a.high1 == b.high1 && a.low2 == b.low2 && a.high2 == b.high2;
}

namespace {

// The value of an exact sum on the grid of `bias`, divided by count, as a float.
float exactQuotient(const ExactSum& sum, uint64_t count, int bias) {
    if (count == 0) return 0.0f;
    const DoubleDouble value = exactSumValue(sum, bias);
    const double n = double(count);
    const double quotient = value.hi / n;
    // One correction step: the remainder of value - quotient * n, exactly via fma.
    const double remainder = std::fma(-quotient, n, value.hi) + value.lo;
    return float(quotient + remainder / n);
}

}  // namespace

float exactMean(const ExactSum& sum, uint64_t count) {
    return exactQuotient(sum, count, PG_EXACT_SUM_VALUE_BIAS);
}

float exactSecondMoment(const ExactSum& squares, uint64_t count) {
    return exactQuotient(squares, count, PG_EXACT_SUM_SQUARE_BIAS);
}

float exactVarianceOfMean(const ExactSum& sum, const ExactSum& squares, uint64_t count) {
    if (count < 2) return 0.0f;
    const DoubleDouble s1 = exactSumValue(sum, PG_EXACT_SUM_VALUE_BIAS);
    const DoubleDouble s2 = exactSumValue(squares, PG_EXACT_SUM_SQUARE_BIAS);
    const double n = double(count);
    // M2 = S2 - S1^2 / n in double-double (fma for the products' rounding errors): M2 cancels
    // by (mean / sigma)^2, so in plain double a pixel with sigma / mean = 1e-7 would keep no
    // digit; here the relative error is (mean / sigma)^2 * 2^-104.
    const double square = s1.hi * s1.hi;
    const DoubleDouble s1Squared =
        twoSum(square, std::fma(s1.hi, s1.hi, -square) + 2.0 * s1.hi * s1.lo);
    const double quotient = s1Squared.hi / n;
    const double quotientLow =
        (std::fma(-quotient, n, s1Squared.hi) + s1Squared.lo) / n;  // S1^2 / n = quotient + low
    const DoubleDouble difference = twoSum(s2.hi, -quotient);
    const double m2 = difference.hi + (difference.lo + (s2.lo - quotientLow));
    return float(std::max(m2, 0.0) / ((n - 1.0) * n));
}

FilmSums FilmSums::zero(int width, int height, bool variance, bool albedo, bool normal) {
    FilmSums sums;
    sums.width = width;
    sums.height = height;
    const size_t values = 3 * size_t(width) * size_t(height);
    const ExactSum zeroSum = pg_shared::pgExactSumZero();
    sums.color.assign(values, zeroSum);
    if (variance) sums.colorSquares.assign(values, zeroSum);
    if (albedo) sums.albedo.assign(values, zeroSum);
    if (normal) sums.normal.assign(values, zeroSum);
    return sums;
}

void mergeFilmSums(FilmSums& into, const FilmSums& other) {
    if (into.width != other.width || into.height != other.height) {
        throw std::invalid_argument("film sizes differ: " + std::to_string(into.width) + "x" +
                                    std::to_string(into.height) + " and " +
                                    std::to_string(other.width) + "x" +
                                    std::to_string(other.height));
    }
    auto mergeLayer = [](std::vector<ExactSum>& a, const std::vector<ExactSum>& b,
                         const char* name) {
        if (a.size() != b.size()) {
            throw std::invalid_argument(std::string("one film has the ") + name +
                                        " layer and the other does not");
        }
        for (size_t i = 0; i < a.size(); ++i) pg_shared::pgExactSumMerge(a[i], b[i]);
    };
    if (uint64_t(into.passes) + uint64_t(other.passes) > uint64_t(INT32_MAX)) {
        throw std::invalid_argument("the merged film would hold " +
                                    std::to_string(uint64_t(into.passes) + other.passes) +
                                    " passes, more than the exact sums count (2^31 - 1)");
    }
    mergeLayer(into.color, other.color, "color");
    mergeLayer(into.colorSquares, other.colorSquares, "variance");
    mergeLayer(into.albedo, other.albedo, "albedo");
    mergeLayer(into.normal, other.normal, "normal");
    into.passes += other.passes;
}

bool filmSumsEqual(const FilmSums& a, const FilmSums& b) {
    auto equal = [](const std::vector<ExactSum>& x, const std::vector<ExactSum>& y) {
        return x.size() == y.size() &&
               std::equal(x.begin(), x.end(), y.begin(), exactSumsEqual);
    };
    return a.width == b.width && a.height == b.height && a.passes == b.passes &&
           equal(a.color, b.color) && equal(a.colorSquares, b.colorSquares) &&
           equal(a.albedo, b.albedo) && equal(a.normal, b.normal);
}

FilmImage filmImageFromSums(const FilmSums& sums) {
    FilmImage image;
    image.passes = int(sums.passes);
    auto means = [&](const std::vector<ExactSum>& layer) {
        std::vector<float> values(layer.size());
        for (size_t i = 0; i < layer.size(); ++i) values[i] = exactMean(layer[i], sums.passes);
        return values;
    };
    image.color = means(sums.color);
    image.albedo = means(sums.albedo);
    image.normal = means(sums.normal);
    if (!sums.colorSquares.empty()) {
        image.variance.resize(sums.colorSquares.size());
        image.secondMoment.resize(sums.colorSquares.size());
        for (size_t i = 0; i < sums.colorSquares.size(); ++i) {
            image.variance[i] =
                exactVarianceOfMean(sums.color[i], sums.colorSquares[i], sums.passes);
            image.secondMoment[i] = exactSecondMoment(sums.colorSquares[i], sums.passes);
        }
    }
    return image;
}

}  // namespace pg
