#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "guiding/thread_pool.h"

namespace guiding {
namespace {

TEST(ThreadPool, EveryItemRunsExactlyOnce) {
    for (int threads : {1, 2, 3}) {
        ThreadPool pool(threads);
        EXPECT_EQ(pool.threadCount(), threads);
        for (size_t count : {size_t(0), size_t(1), size_t(7), size_t(1000)}) {
            std::vector<std::atomic<int>> runs(count);
            pool.parallelFor(count, [&](size_t item) { runs[item]++; });
            for (size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << i;
        }
        std::vector<int> covered(1003, 0);
        pool.parallelForRanges(covered.size(), 100, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) covered[i]++;
        });
        for (int c : covered) EXPECT_EQ(c, 1);
    }
}

TEST(ThreadPool, ExceptionsPropagateAndThePoolStaysUsable) {
    ThreadPool pool(2);
    EXPECT_THROW(pool.parallelFor(100,
                                  [](size_t item) {
                                      if (item == 13) throw std::runtime_error("item 13");
                                  }),
                 std::runtime_error);
    std::atomic<int> sum{0};
    pool.parallelFor(10, [&](size_t item) { sum += int(item); });
    EXPECT_EQ(sum.load(), 45);
}

}  // namespace
}  // namespace guiding
