// A minimal parallel-for over an index range on std::thread: workers take the next index from
// one atomic counter (dynamic load balancing; rows or tiles of an image are the usual items).
// What a work item computes must not depend on which thread runs it (the renderer's
// determinism rests on that), so the thread index is passed only for per-thread scratch data.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pg {

// Number of worker threads for a request: `requested` > 0 is taken as is, 0 means all hardware
// threads (at least 1).
inline int resolveThreadCount(int requested) {
    if (requested > 0) return requested;
    unsigned hardware = std::thread::hardware_concurrency();
    return hardware == 0 ? 1 : int(hardware);
}

// Calls body(index, threadIndex) for every index in [0, count) on `threadCount` threads
// (threadIndex in [0, threadCount)). `shouldStop()` is polled before each item; once it returns
// true no further items are started. Returns true when all items ran, false when stopped early.
// The first exception thrown by a body stops the loop and is rethrown on the calling thread.
template <typename Body, typename StopPredicate>
bool parallelFor(int64_t count, int threadCount, Body&& body, StopPredicate&& shouldStop) {
    std::atomic<int64_t> nextIndex{0};
    std::atomic<bool> stopped{false};
    std::exception_ptr firstError;
    std::mutex errorMutex;
    auto worker = [&](int threadIndex) {
        while (!stopped.load(std::memory_order_relaxed)) {
            if (shouldStop()) {
                stopped = true;
                break;
            }
            int64_t index = nextIndex.fetch_add(1, std::memory_order_relaxed);
            if (index >= count) break;
            try {
                body(index, threadIndex);
            } catch (...) {
                std::lock_guard<std::mutex> lock(errorMutex);
                if (!firstError) firstError = std::current_exception();
                stopped = true;
            }
        }
    };
    const int workers = int(std::clamp<int64_t>(threadCount, 1, std::max<int64_t>(count, 1)));
    std::vector<std::thread> threads;
    threads.reserve(size_t(workers - 1));
    for (int t = 1; t < workers; ++t) threads.emplace_back(worker, t);
    worker(0);
    for (std::thread& thread : threads) thread.join();
    if (firstError) std::rethrow_exception(firstError);
    return !stopped.load() || nextIndex.load() >= count;
}

// parallelFor without a stop predicate.
template <typename Body>
void parallelFor(int64_t count, int threadCount, Body&& body) {
    parallelFor(count, threadCount, std::forward<Body>(body), [] { return false; });
}

}  // namespace pg
