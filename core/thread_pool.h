// ThreadPool: worker threads that run the tasks of one ParallelFor at a time, the calling
// thread among them. Tasks are numbered pieces of work the caller cut by the data (fixed shards
// of a batch, fixed ranges of a vector), never by the number of threads; a caller that sums
// the tasks' results does so in task order. So what is computed is the same bits with 1 thread
// or 64: only which thread runs a task changes, and a task's result depends on its number
// alone (the worker number a task is also given names scratch space, nothing more). Between calls
// the workers sleep on a condition variable (no spinning), so a node's pool costs the actors
// nothing while it waits. Tasks must not throw. One ParallelFor at a time per pool; a task must not
// call ParallelFor on its own pool.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace clrvis {

class ThreadPool {
 public:
  // `threads` counting the caller; 0 = one per core (std::thread::hardware_concurrency);
  // 1 = no workers: every task runs on the caller, in order.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs task(i, worker) for every i in [0, n) and returns when all have finished; worker is
  // in [0, threads()), and no two tasks run on the same worker at once.
  void ParallelFor(int n, const std::function<void(int task, int worker)>& task);

  // The number of threads `threads` asks for (0 = one per core, at least 1).
  static int Resolve(int threads);

 private:
  void WorkerLoop(int worker);
  void RunTasks(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* task_ = nullptr;  // guarded by mutex_
  int num_tasks_ = 0, next_task_ = 0, unfinished_ = 0;
  uint64_t generation_ = 0;
  bool stopping_ = false;
};

// pool->ParallelFor(n, task), or every task in order on the calling thread if pool is null.
void ParallelFor(ThreadPool* pool, int n, const std::function<void(int task, int worker)>& task);

// The range [begin, end) of piece `index` when `total` items are cut into pieces of `piece`
// (the last one shorter).
inline void PieceRange(int64_t total, int64_t piece, int index, int64_t* begin, int64_t* end) {
  *begin = static_cast<int64_t>(index) * piece;
  *end = *begin + piece < total ? *begin + piece : total;
}
inline int NumPieces(int64_t total, int64_t piece) {
  return static_cast<int>((total + piece - 1) / piece);
}

}  // namespace clrvis
