// relMSE against a high-spp reference of a small Cornell box falls as 1/spp (an unbiased,
// finite-variance estimator): the log-log slope over spp 4 -> 64 is close to -1.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace pg::test {
namespace {

// Least-squares slope of y over x.
double fitSlope(const std::vector<double>& x, const std::vector<double>& y) {
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= double(x.size());
    my /= double(y.size());
    double sxy = 0.0, sxx = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    return sxy / sxx;
}

TEST(Convergence, RelativeMseFallsAsOneOverSpp) {
    const Scene scene = makeSmallCornellBox(24, 24);
    const RenderResult reference = renderWith(scene, 1024, 2, 1000);
    ASSERT_TRUE(allFinite(reference.color.rgb));
    std::vector<double> logSpp, logRelMse;
    for (int spp = 4; spp <= 64; spp *= 2) {
        const RenderResult result = renderWith(scene, spp, 2, 17);
        const double relMse = relativeMse(result.color.rgb, reference.color.rgb);
        std::printf("spp %3d  relMSE %.5f\n", spp, relMse);
        logSpp.push_back(std::log(double(spp)));
        logRelMse.push_back(std::log(relMse));
    }
    const double slope = fitSlope(logSpp, logRelMse);
    std::printf("log-log slope %.3f\n", slope);
    EXPECT_GT(slope, -1.3);
    EXPECT_LT(slope, -0.7);
}

}  // namespace
}  // namespace pg::test
