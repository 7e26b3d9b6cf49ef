#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rbpf::mapper {

// A fixed set of worker threads for the filter's loops over particles. Idle workers block on a
// condition variable instead of spinning: libgomp's workers spin between parallel regions (its
// default GOMP_SPINCOUNT, set only through the environment), which on a 2-core machine took a
// core from rbpf-slam's reader thread (log parsing and laser odometry) while the filter's calling
// thread did its serial part. The exploration planner's decisions use it too: one thread model.
class WorkerPool {
 public:
  // threads >= 1 threads work on each loop: threads - 1 workers and the calling thread.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls f(i) once for every i in [0, n), the indices handed out one at a time to whichever
  // thread is free (OpenMP's schedule(dynamic, 1)); returns when every call has returned. The
  // first exception thrown by a call is rethrown here after the others have finished.
  void ParallelFor(int n, const std::function<void(int)>& f);

 private:
  void WorkerLoop();
  void Drain();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
  int busy_ = 0;                  // workers not yet done with the current job
  std::uint64_t generation_ = 0;  // counts jobs, so a worker takes each one once
  bool stop_ = false;
  std::exception_ptr error_;
};

// The number of threads `threads` asks for: itself when > 0, else the cores this process may
// use (at least 1).
int ResolveThreads(int threads);

}  // namespace rbpf::mapper
