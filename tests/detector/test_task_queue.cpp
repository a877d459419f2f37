// TaskQueue (core/src/detector/task_queue.h): the detector's scheduler of work items.
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "detector/task_queue.h"

namespace primgrasp::internal {
namespace {

// One thread: the highest priority first, equal priorities in the order they were added, and
// an item added by a running one is taken by priority among those still queued.
TEST(TaskQueue, OneThreadRunsByPriorityThenInsertionOrder) {
  TaskQueue<int> q(8);
  q.add(1.0, 10);
  q.add(5.0, 50);
  q.add(1.0, 11);
  q.add(3.0, 30);
  std::vector<int> ran;
  q.run(1, [&](int item) {
    ran.push_back(item);
    if (item == 50) q.add(2.0, 20);  // below 30, above the two 1s
  });
  EXPECT_EQ(ran, (std::vector<int>{50, 30, 20, 10, 11}));
}

// Several threads: every item runs once, including those added while the others run, and run()
// returns only when no item is queued or running -- even when a thread waits with nothing
// queued while the last running item is about to add more.
TEST(TaskQueue, ManyThreadsRunEveryItemOnceWithItemsAddedLate) {
  for (int threads : {2, 3, 8}) {
    TaskQueue<int> q(4);
    std::vector<std::atomic<int>> count(1000);
    for (auto& c : count) c = 0;
    q.add(0.0, 0);
    q.run(threads, [&](int item) {
      ++count[static_cast<std::size_t>(item)];
      if (item == 0) {
        // Slow, so that the other threads find the queue empty and must wait for these.
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        for (int i = 1; i < 1000; ++i) q.add(static_cast<double>(i % 7), i);
      }
    });
    for (std::size_t i = 0; i < count.size(); ++i) ASSERT_EQ(count[i].load(), 1) << i;
  }
}

// An item that throws: no new item is taken, and run() rethrows it after the threads stop.
TEST(TaskQueue, AThrowingItemStopsTheRunAndIsRethrown) {
  for (int threads : {1, 2}) {
    TaskQueue<int> q(16);
    for (int i = 0; i < 10; ++i) q.add(-static_cast<double>(i), i);  // 0, 1, .. in order
    std::mutex m;
    std::vector<int> ran;
    EXPECT_THROW(q.run(threads,
                       [&](int item) {
                         {
                           const std::lock_guard<std::mutex> lock(m);
                           ran.push_back(item);
                         }
                         if (item == 3) throw std::runtime_error("item 3");
                         std::this_thread::sleep_for(std::chrono::milliseconds(5));
                       }),
                 std::runtime_error);
    // One thread stops right after 3 (ran 0, 1, 2, 3); with two, the other thread finishes the
    // item it holds, at most 4, and takes no other.
    EXPECT_LE(ran.size(), static_cast<std::size_t>(threads == 1 ? 4 : 5)) << threads;
    for (int item : ran) EXPECT_LE(item, 4) << threads;
  }
}

}  // namespace
}  // namespace primgrasp::internal
