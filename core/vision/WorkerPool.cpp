#include "WorkerPool.h"

#include <ctime>
#include <utility>

namespace sorter {

namespace {
std::int64_t threadCpuNs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
} // namespace

double threadCpuSeconds() {
    return double(threadCpuNs()) / 1e9;
}

WorkerPool::WorkerPool(int threads) {
    if (threads <= 0)
        threads = int(std::max(1u, std::thread::hardware_concurrency()));
    workers_.reserve(std::size_t(threads - 1));
    try {
        for (int i = 1; i < threads; ++i)
            workers_.emplace_back([this, i] { work(i); });
    } catch (...) {
        // Threads that did start are stopped and joined before the failure goes on.
        {
            std::lock_guard lock(mutex_);
            stopping_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : workers_)
            t.join();
        throw;
    }
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_)
        t.join();
}

void WorkerPool::drain(int thread) {
    try {
        for (int i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1))
            fn_(context_, i, thread);
    } catch (...) {
        next_.store(count_); // the others stop at their next index
        std::lock_guard lock(mutex_);
        if (!failure_)
            failure_ = std::current_exception();
    }
}

void WorkerPool::runRaw(int count, void (*fn)(void*, int, int), void* context) {
    if (count <= 0)
        return;
    if (workers_.empty() || count == 1) {
        for (int i = 0; i < count; ++i)
            fn(context, i, 0);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        fn_ = fn;
        context_ = context;
        count_ = count;
        next_.store(0);
        busy_ = 0;
        open_ = true;
        ++generation_;
    }
    wake_.notify_all();
    drain(0);
    // Close the job: a worker still waking up finds it closed and leaves it alone, so the caller
    // waits only for the workers that are running an index, never for one being scheduled.
    std::unique_lock lock(mutex_);
    open_ = false;
    done_.wait(lock, [this] { return busy_ == 0; });
    if (failure_)
        std::rethrow_exception(std::exchange(failure_, nullptr));
}

void WorkerPool::work(int thread) {
    std::uint64_t seen = 0;
    for (;;) {
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_)
                return;
            seen = generation_;
            if (!open_)
                continue;
            ++busy_;
        }
        const std::int64_t before = threadCpuNs();
        drain(thread);
        workerCpuNs_ += threadCpuNs() - before;
        {
            std::lock_guard lock(mutex_);
            if (--busy_ == 0)
                done_.notify_one();
        }
    }
}

} // namespace sorter
