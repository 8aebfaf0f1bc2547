// Two renders of one estimator with the same seed that differ only in float details (the device's
// math against the CPU's, or an instanced scene against its flattened form): the same image
// except for the rare path that takes another branch because of a float difference. Header-only:
// the render and Vulkan test binaries both use it.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "host/render_options.h"

namespace pg::test {

// At most 2% of the pixels differ by more than 1e-3 relative, and over the pixels that agree the
// per-channel means are within 1e-3 relative (one diverged path can carry a firefly's worth of
// the mean).
inline void expectSameSampleImage(const RenderResult& a, const RenderResult& b,
                                  const std::string& what) {
    ASSERT_EQ(a.color.rgb.size(), b.color.rgb.size()) << what;
    size_t differing = 0;
    double sumA[3] = {0, 0, 0}, sumB[3] = {0, 0, 0};
    for (size_t i = 0; i < b.color.rgb.size(); ++i) {
        const double x = a.color.rgb[i], y = b.color.rgb[i];
        if (std::abs(x - y) > 1e-3 * (std::abs(y) + 1e-2)) {
            ++differing;
            continue;
        }
        sumA[i % 3] += x;
        sumB[i % 3] += y;
    }
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(sumA[c], sumB[c], 1e-3 * sumB[c] + 1e-6) << what << " channel " << c;
    EXPECT_LE(double(differing), 0.02 * double(b.color.rgb.size())) << what;
}

}  // namespace pg::test
