// A fixed set of worker threads that run the indices of one job together with the calling thread,
// without allocating: the detector's per-frame parallel work (cv::parallel_for_ allocates a job
// object on every call). One job at a time, from one thread at a time, and not from inside a
// body; run() returns when every index is done.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace sorter {

// The CPU time the calling thread has used, in seconds (what it computed, however long it waited
// for a core).
double threadCpuSeconds();

class WorkerPool {
  public:
    // `threads` in all, the caller included (0: one per hardware thread).
    explicit WorkerPool(int threads = 0);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int threads() const { return int(workers_.size()) + 1; }
    // The CPU time the workers (not the caller) have spent in jobs so far, in seconds.
    double workersCpuSeconds() const { return double(workerCpuNs_.load()) / 1e9; }

    // Calls body(i) for every i in [0, count), spread over the workers and the caller. If a body
    // throws, the remaining indices are skipped and the first exception is rethrown here once
    // every thread has let go of the job.
    template <class Body> void run(int count, Body& body) {
        runRaw(count, &callIndex<Body>, &body);
    }
    // The same with the thread's number in [0, threads()) (0: the caller): body(i, thread), for
    // scratch of each thread's own. Each thread takes its indices in increasing order.
    template <class Body> void runPerThread(int count, Body& body) {
        runRaw(count, &callIndexThread<Body>, &body);
    }

  private:
    template <class Body> static void callIndex(void* b, int i, int) {
        (*static_cast<Body*>(b))(i);
    }
    template <class Body> static void callIndexThread(void* b, int i, int thread) {
        (*static_cast<Body*>(b))(i, thread);
    }
    void runRaw(int count, void (*fn)(void*, int, int), void* context);
    void work(int thread);
    void drain(int thread);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::uint64_t generation_ = 0;
    bool stopping_ = false;
    int busy_ = 0;      // workers inside the current job
    bool open_ = false; // workers may still join the current job
    // The current job.
    void (*fn_)(void*, int, int) = nullptr;
    void* context_ = nullptr;
    int count_ = 0;
    std::atomic<int> next_{0};
    std::exception_ptr failure_; // the first exception a body threw, rethrown by run()
    std::atomic<std::int64_t> workerCpuNs_{0};
};

} // namespace sorter
