// Filter importance sampling: the pixel offsets of box, tent and truncated Gaussian filters
// are distributed as the normalised filter weight (histogram against numerical integration),
// and the film's Welford statistics match a direct computation.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "host/film.h"

namespace pg {
namespace {

struct FilterCase {
    FilterType type;
    float radius;
    float stddev;
};

TEST(Film, FilterSamplesFollowTheNormalisedFilter) {
    for (const FilterCase& c : {FilterCase{FilterType::Box, 0.5f, 0.5f},
                                FilterCase{FilterType::Tent, 1.0f, 0.5f},
                                FilterCase{FilterType::Gaussian, 2.0f, 0.5f},
                                FilterCase{FilterType::Gaussian, 1.5f, 0.7f}}) {
        const int bins = 40, n = 200000;
        std::vector<double> histogram(bins, 0.0);
        for (int i = 0; i < n; ++i) {
            const float u = (float(i) + 0.5f) / float(n);  // stratified: exact CDF inversion check
            const float x = sampleFilter1D(c.type, c.radius, c.stddev, u);
            ASSERT_GE(x, -c.radius);
            ASSERT_LE(x, c.radius);
            const int bin = std::min(int((x + c.radius) / (2.0f * c.radius) * bins), bins - 1);
            histogram[size_t(bin)] += 1.0 / n;
        }
        // Expected bin masses by midpoint integration of the weight.
        std::vector<double> expected(bins, 0.0);
        double total = 0.0;
        const int steps = 200;
        for (int b = 0; b < bins; ++b) {
            for (int s = 0; s < steps; ++s) {
                const double x = -c.radius + (b + (s + 0.5) / steps) * 2.0 * c.radius / bins;
                expected[size_t(b)] += filterWeight1D(c.type, c.radius, c.stddev, float(x));
            }
            total += expected[size_t(b)];
        }
        for (int b = 0; b < bins; ++b) {
            EXPECT_NEAR(histogram[size_t(b)], expected[size_t(b)] / total, 2e-4)
                << "filter " << int(c.type) << " radius " << c.radius << " bin " << b;
        }
    }
}

TEST(Film, TabulatedFilterSamplerMatchesTheExactInversion) {
    for (FilterType type : {FilterType::Box, FilterType::Tent, FilterType::Gaussian}) {
        Film film;
        film.filter = type;
        film.filterRadius = type == FilterType::Box ? 0.5f : type == FilterType::Tent ? 1.0f : 2.0f;
        film.gaussianStddev = 0.5f;
        const FilterSampler sampler(film);
        for (int i = 0; i < 5000; ++i) {
            const float u = (float(i) + 0.123f) / 5000.0f;
            EXPECT_NEAR(sampler.sample1D(u),
                        sampleFilter1D(type, film.filterRadius, film.gaussianStddev, u), 2e-6f)
                << "filter " << int(type) << " u " << u;
        }
    }
}

TEST(Film, GaussianWeightReachesZeroAtTheRadius) {
    EXPECT_EQ(filterWeight1D(FilterType::Gaussian, 2.0f, 0.5f, 2.0f), 0.0f);
    EXPECT_NEAR(filterWeight1D(FilterType::Gaussian, 2.0f, 0.5f, 0.0f), 1.0f - std::exp(-8.0f), 1e-6f);
    EXPECT_EQ(filterWeight1D(FilterType::Tent, 1.0f, 0.5f, 0.5f), 0.5f);
}

TEST(Film, ExactSumStatisticsMatchDirectComputation) {
    FilmAccumulator film(2, 1, true, true, false);
    const std::vector<float> values = {1.0f, 4.0f, 2.5f, 8.0f, 0.5f};
    for (float v : values) {
        FilmPass pass = film.makePass();
        pass.color[0] = glm::vec3(v, 2.0f * v, 0.0f);
        pass.color[1] = glm::vec3(1.0f);
        pass.albedo[0] = glm::vec3(0.5f);
        film.addPass(pass);
    }
    double mean = 0.0;
    for (float v : values) mean += v / double(values.size());
    double m2 = 0.0;
    for (float v : values) m2 += (v - mean) * (v - mean);
    const double n = double(values.size());
    const std::vector<float> colour = film.colorMean();
    const std::vector<float> variance = film.varianceOfMean();
    EXPECT_NEAR(colour[0], mean, 1e-6);
    EXPECT_NEAR(colour[1], 2.0 * mean, 1e-6);
    EXPECT_NEAR(variance[0], m2 / (n - 1.0) / n, 1e-6);
    EXPECT_NEAR(variance[1], 4.0 * m2 / (n - 1.0) / n, 1e-5);
    EXPECT_EQ(variance[3], 0.0f);  // a constant pixel
    const FilmImage image = filmImageFromSums(film.sums());
    EXPECT_EQ(image.albedo[0], 0.5f);
    EXPECT_TRUE(image.normal.empty());
}

}  // namespace
}  // namespace pg
