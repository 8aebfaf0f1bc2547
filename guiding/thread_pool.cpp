#include "guiding/thread_pool.h"

#include <algorithm>

namespace guiding {

ThreadPool::ThreadPool(int threadCount) {
    if (threadCount <= 0) threadCount = std::max(1u, std::thread::hardware_concurrency());
    workers_.reserve(threadCount - 1);
    for (int i = 1; i < threadCount; ++i) workers_.emplace_back([this] { workerLoop(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    jobReady_.notify_all();
    for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::runItems() {
    // Items are claimed one at a time under the lock: the jobs of the field are coarse (one
    // region, or one range of samples), so contention is negligible.
    for (;;) {
        size_t item;
        const std::function<void(size_t)>* job;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (aborted_ || nextItem_ >= jobItemCount_) return;
            item = nextItem_++;
            job = job_;
        }
        std::exception_ptr error;
        try {
            (*job)(item);
        } catch (...) {
            error = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mutex_);
        if (error) {
            if (!firstError_) firstError_ = error;
            aborted_ = true;  // items not claimed yet are skipped
        }
        ++finishedItems_;
        jobDone_.notify_all();
    }
}

void ThreadPool::workerLoop() {
    unsigned seenGeneration = 0;
    for (;;) {
        {
            std::unique_lock<std::mutex> lock(mutex_);
            jobReady_.wait(lock, [&] { return stopping_ || generation_ != seenGeneration; });
            if (stopping_) return;
            seenGeneration = generation_;
        }
        runItems();
    }
}

void ThreadPool::parallelFor(size_t itemCount, const std::function<void(size_t)>& body) {
    if (itemCount == 0) return;
    if (workers_.empty() || itemCount == 1) {
        for (size_t item = 0; item < itemCount; ++item) body(item);
        return;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &body;
        jobItemCount_ = itemCount;
        nextItem_ = 0;
        finishedItems_ = 0;
        aborted_ = false;
        firstError_ = nullptr;
        ++generation_;
    }
    jobReady_.notify_all();
    runItems();
    std::exception_ptr error;
    {
        // Wait until every claimed item has finished (after an error no new item is claimed, so
        // nextItem_ is then the number of claimed items).
        std::unique_lock<std::mutex> lock(mutex_);
        jobDone_.wait(lock, [&] {
            return (aborted_ || nextItem_ >= jobItemCount_) && finishedItems_ == nextItem_;
        });
        job_ = nullptr;
        jobItemCount_ = 0;
        error = firstError_;
    }
    if (error) std::rethrow_exception(error);
}

void ThreadPool::parallelForRanges(size_t itemCount, size_t grain,
                                   const std::function<void(size_t, size_t)>& body) {
    grain = std::max<size_t>(grain, 1);
    const size_t rangeCount = (itemCount + grain - 1) / grain;
    parallelFor(rangeCount, [&](size_t range) {
        const size_t begin = range * grain;
        body(begin, std::min(itemCount, begin + grain));
    });
}

}  // namespace guiding
