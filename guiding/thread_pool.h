// A small fixed-size thread pool with a parallel-for for the guiding library. Determinism is by
// construction: the callback receives item indices and must write only to storage owned by that
// item; which thread runs an item never changes a result, and no reduction happens in the pool.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace guiding {

class ThreadPool {
public:
    // threadCount: total threads that execute work, including the caller of parallelFor
    // (1: everything runs inline on the caller; 0: std::thread::hardware_concurrency()).
    explicit ThreadPool(int threadCount);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int threadCount() const { return static_cast<int>(workers_.size()) + 1; }

    // Calls body(item) exactly once for every item in [0, itemCount), spread over the threads,
    // and returns when all calls have finished. An exception thrown by body is rethrown here
    // (the first one; remaining items are skipped). Not reentrant: body must not call
    // parallelFor on the same pool.
    void parallelFor(size_t itemCount, const std::function<void(size_t item)>& body);

    // Like parallelFor, over contiguous ranges [begin, end) of at most `grain` items.
    void parallelForRanges(size_t itemCount, size_t grain,
                           const std::function<void(size_t begin, size_t end)>& body);

private:
    void workerLoop();
    void runItems();  // claims and runs items of the current job until none is left

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable jobReady_;
    std::condition_variable jobDone_;
    const std::function<void(size_t)>* job_ = nullptr;
    size_t jobItemCount_ = 0;
    size_t nextItem_ = 0;       // guarded by mutex_
    size_t finishedItems_ = 0;  // guarded by mutex_
    unsigned generation_ = 0;
    bool stopping_ = false;
    bool aborted_ = false;  // an item threw: claim no more items of this job
    std::exception_ptr firstError_;
};

}  // namespace guiding
