#include "carom/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace carom {
namespace {

thread_local bool insideJob = false;

// Workers that sleep between batches. One batch runs at a time (callers from several threads
// take turns); the calling thread works on its own batch too.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  void run(size_t n, int helpers, const std::function<void(size_t)>& job) {
    std::lock_guard<std::mutex> batchLock(batch_);
    {
      std::unique_lock<std::mutex> lock(m_);
      while (int(workers_.size()) < helpers) workers_.emplace_back([this] { loop(); });
      job_ = &job;
      n_ = n;
      next_ = 0;
      error_ = nullptr;
      wanted_ = helpers;
      busy_ = 0;
      ++generation_;
    }
    wake_.notify_all();
    work();
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return busy_ == 0 && wanted_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void loop() {
    unsigned long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return quit_ || (generation_ != seen && wanted_ > 0); });
        if (quit_) return;
        seen = generation_;
        --wanted_;
        ++busy_;
      }
      work();
      {
        std::lock_guard<std::mutex> lock(m_);
        --busy_;
      }
      done_.notify_all();
    }
  }

  void work() {
    insideJob = true;
    for (size_t i; (i = next_.fetch_add(1)) < n_;) {
      try {
        (*job_)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m_);
        if (!error_) error_ = std::current_exception();
        next_ = n_;  // no new jobs
      }
    }
    insideJob = false;
  }

  std::mutex batch_, m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(size_t)>* job_ = nullptr;
  size_t n_ = 0;
  std::atomic<size_t> next_{0};
  std::exception_ptr error_;
  int wanted_ = 0;  // workers still to join the batch
  int busy_ = 0;    // workers inside the batch
  unsigned long generation_ = 0;
  bool quit_ = false;
};

Pool& pool() {
  static Pool p;
  return p;
}

}  // namespace

int hardwareJobs() { return std::max(1, int(std::thread::hardware_concurrency())); }

void parallelFor(size_t n, int jobs, const std::function<void(size_t)>& job) {
  const size_t threads = std::min(n, size_t(std::max(1, jobs)));
  if (threads <= 1 || insideJob) {
    for (size_t i = 0; i < n; ++i) job(i);
    return;
  }
  pool().run(n, int(threads) - 1, job);
}

}  // namespace carom
