#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <numeric>
#include <set>
#include <thread>
#include <vector>

namespace clrvis {
namespace {

TEST(ThreadPoolTest, RunsEveryTaskOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int n : {0, 1, 5, 100}) {
      std::vector<std::atomic<int>> runs(n);
      pool.ParallelFor(n, [&](int i, int worker) {
        ++runs[i];
        EXPECT_LT(worker, threads);
      });
      for (int i = 0; i < n; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " threads, task " << i;
    }
  }
}

TEST(ThreadPoolTest, ASumReducedInTaskOrderIsTheSameBitsWithAnyThreadCount) {
  // floats whose sum depends on the order of additions
  std::vector<float> values(10000);
  for (size_t i = 0; i < values.size(); ++i) values[i] = 1.0f / (1.0f + static_cast<float>(i % 97));
  auto sum_with = [&](int threads) {
    ThreadPool pool(threads);
    const int pieces = NumPieces(static_cast<int64_t>(values.size()), 333);
    std::vector<float> partial(pieces);
    pool.ParallelFor(pieces, [&](int p, int) {
      int64_t begin, end;
      PieceRange(static_cast<int64_t>(values.size()), 333, p, &begin, &end);
      float s = 0;
      for (int64_t i = begin; i < end; ++i) s += values[i];
      partial[p] = s;
    });
    return std::accumulate(partial.begin(), partial.end(), 0.0f);
  };
  const float one = sum_with(1);
  for (int threads : {2, 3, 7}) EXPECT_EQ(sum_with(threads), one);
}

TEST(ThreadPoolTest, UsesMoreThanOneThreadWhenItHasThem) {
  ThreadPool pool(2);
  std::mutex mutex;
  std::set<std::thread::id> seen;
  std::atomic<int> waiting{0};
  pool.ParallelFor(2, [&](int, int) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen.insert(std::this_thread::get_id());
    }
    // both tasks are held until the other has started: only two threads can finish this
    ++waiting;
    while (waiting.load() < 2) std::this_thread::yield();
  });
  EXPECT_EQ(seen.size(), 2u);
}

TEST(ThreadPoolTest, ResolvesZeroToTheCoreCount) {
  EXPECT_GE(ThreadPool::Resolve(0), 1);
  EXPECT_EQ(ThreadPool::Resolve(3), 3);
  ThreadPool serial(1);
  std::vector<int> order;
  serial.ParallelFor(4, [&](int i, int) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
}

TEST(ThreadPoolTest, PiecesCoverTheRangeOnce) {
  EXPECT_EQ(NumPieces(10, 3), 4);
  int64_t b, e;
  PieceRange(10, 3, 3, &b, &e);
  EXPECT_EQ(b, 9);
  EXPECT_EQ(e, 10);
  EXPECT_EQ(NumPieces(0, 3), 0);
}

}  // namespace
}  // namespace clrvis
