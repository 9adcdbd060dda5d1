#include "core/thread_pool.h"

namespace clrvis {

int ThreadPool::Resolve(int threads) {
  if (threads > 0) return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

ThreadPool::ThreadPool(int threads) {
  const int n = Resolve(threads);
  for (int i = 1; i < n; ++i) workers_.emplace_back([this, i] { WorkerLoop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

// Takes tasks of the current call until none is left; the last to finish wakes the caller.
void ThreadPool::RunTasks(int worker) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (next_task_ < num_tasks_) {
    const int i = next_task_++;
    const std::function<void(int, int)>* task = task_;
    lock.unlock();
    (*task)(i, worker);
    lock.lock();
    if (--unfinished_ == 0) done_.notify_all();
  }
}

void ThreadPool::WorkerLoop(int worker) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    RunTasks(worker);
  }
}

void ThreadPool::ParallelFor(int n, const std::function<void(int, int)>& task) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {
    for (int i = 0; i < n; ++i) task(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    num_tasks_ = n;
    next_task_ = 0;
    unfinished_ = n;
    ++generation_;
  }
  wake_.notify_all();
  RunTasks(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return unfinished_ == 0; });
  task_ = nullptr;
}

void ParallelFor(ThreadPool* pool, int n, const std::function<void(int, int)>& task) {
  if (pool != nullptr) {
    pool->ParallelFor(n, task);
  } else {
    for (int i = 0; i < n; ++i) task(i, 0);
  }
}

}  // namespace clrvis
