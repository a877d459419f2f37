// Threads kept from frame to frame for the detector's work items. Internal header.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace primgrasp::internal {

// A few threads that wait between runs, so that what they keep per thread (the stages'
// thread_scratch buffers) lives from frame to frame as the caller's does. run() hands one job to
// `helpers` of them and runs it on the caller too; it returns once every copy has returned.
// Threads are started the first time a run needs them and joined by the destructor. One run at
// a time: the caller serialises (the detector holds a mutex for it).
class WorkerPool {
 public:
  WorkerPool() = default;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  ~WorkerPool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  // job(arg) on `helpers` pool threads and on the caller at once. A job that throws on a pool
  // thread has its first exception rethrown here, after every copy has returned.
  void run(int helpers, void (*job)(void*), void* arg) {
    while (static_cast<int>(threads_.size()) < helpers) {
      // The generation before this run's: a thread that starts late still takes this run.
      const std::size_t index = threads_.size();
      const std::uint64_t before = generation_;
      threads_.emplace_back([this, index, before] { loop(index, before); });
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      job_ = job;
      arg_ = arg;
      wanted_ = static_cast<std::size_t>(helpers);
      active_ = wanted_;
      error_ = nullptr;
      ++generation_;
    }
    start_.notify_all();
    const std::exception_ptr caller_error = call(job, arg);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return active_ == 0; });
    if (caller_error) std::rethrow_exception(caller_error);
    if (error_) std::rethrow_exception(error_);
  }

  std::size_t size() const { return threads_.size(); }

 private:
  // job(arg)'s exception, or none.
  static std::exception_ptr call(void (*job)(void*), void* arg) {
    try {
      job(arg);
    } catch (...) {
      return std::current_exception();
    }
    return nullptr;
  }

  void loop(std::size_t index, std::uint64_t seen) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= wanted_) continue;  // not needed by this run
      void (*job)(void*) = job_;
      void* arg = arg_;
      lock.unlock();
      const std::exception_ptr error = call(job, arg);
      lock.lock();
      if (error && !error_) error_ = error;
      if (--active_ == 0) done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::vector<std::thread> threads_;
  void (*job_)(void*) = nullptr;
  void* arg_ = nullptr;
  std::size_t wanted_ = 0, active_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace primgrasp::internal
