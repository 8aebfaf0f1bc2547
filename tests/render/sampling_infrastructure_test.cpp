// The counter-based RNG (uniform on [0, 1), no correlation between neighbouring pixels, samples
// or dimensions, seed-dependent) and parallelFor (every index once, early stop, exceptions).
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "host/parallel_for.h"
#include "host/rng.h"

namespace pg {
namespace {

// Pearson correlation of two equally long sequences.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0.0, mb = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= double(a.size());
    mb /= double(b.size());
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

TEST(SampleRng, UniformAndUncorrelatedAcrossPixelsSamplesAndDimensions) {
    const int n = 50000;
    std::vector<double> base, nextPixel, nextSample, nextDimension, secondOfPair, otherSeed;
    double sum = 0.0, sumSquares = 0.0;
    for (int i = 0; i < n; ++i) {
        const uint32_t pixel = uint32_t(i % 1000), sample = uint32_t(i / 1000);
        const SampleRng rng(42, pixel, sample);
        const float u = rng.get1D(3);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        sum += u;
        sumSquares += double(u) * u;
        base.push_back(u);
        nextPixel.push_back(SampleRng(42, pixel + 1, sample).get1D(3));
        nextSample.push_back(SampleRng(42, pixel, sample + 1).get1D(3));
        nextDimension.push_back(rng.get1D(4));
        secondOfPair.push_back(rng.get2D(3).y);
        otherSeed.push_back(SampleRng(43, pixel, sample).get1D(3));
    }
    const double mean = sum / n, variance = sumSquares / n - mean * mean;
    EXPECT_NEAR(mean, 0.5, 0.005);
    EXPECT_NEAR(variance, 1.0 / 12.0, 0.002);
    // |correlation| of independent uniforms is ~ 1 / sqrt(n) = 0.0045.
    EXPECT_LT(std::abs(correlation(base, nextPixel)), 0.02);
    EXPECT_LT(std::abs(correlation(base, nextSample)), 0.02);
    EXPECT_LT(std::abs(correlation(base, nextDimension)), 0.02);
    EXPECT_LT(std::abs(correlation(base, secondOfPair)), 0.02);
    EXPECT_LT(std::abs(correlation(base, otherSeed)), 0.02);
    EXPECT_NE(foldSeed(1), foldSeed(uint64_t(1) << 32));  // both halves of the seed matter
}

TEST(ParallelFor, VisitsEveryIndexOnceAndStopsOnRequest) {
    for (int threads : {1, 2, 5}) {
        std::vector<std::atomic<int>> visits(1000);
        parallelFor(1000, threads, [&](int64_t i, int thread) {
            EXPECT_GE(thread, 0);
            EXPECT_LT(thread, threads);
            ++visits[size_t(i)];
        });
        for (const auto& v : visits) EXPECT_EQ(v.load(), 1);
    }
    std::atomic<int> done{0};
    const bool complete = parallelFor(
        1000, 2, [&](int64_t, int) { ++done; }, [&] { return done.load() >= 10; });
    EXPECT_FALSE(complete);
    EXPECT_LT(done.load(), 1000);
    EXPECT_THROW(parallelFor(100, 2,
                             [](int64_t i, int) {
                                 if (i == 50) throw std::runtime_error("item 50");
                             }),
                 std::runtime_error);
}

}  // namespace
}  // namespace pg
