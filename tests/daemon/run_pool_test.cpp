#include <gtest/gtest.h>

#include <mutex>
#include <set>

#include "daemon_test_support.hpp"
#include "pool/run_pool.hpp"

namespace granlab::daemon {
namespace {

TEST(RunPool, EveryTaskRunsOnceOnAWorker) {
  std::mutex m;
  std::multiset<std::int64_t> ran;
  std::set<std::thread::id> threads;
  {
    RunPool pool(2, [&](const RunTask& t, const std::atomic<bool>&) {
      std::lock_guard lock(m);
      ran.insert(t.run_id);
      threads.insert(std::this_thread::get_id());
    });
    for (int i = 1; i <= 200; ++i) pool.push({i, 1});
    ASSERT_TRUE(test::eventually([&] {
      std::lock_guard lock(m);
      return ran.size() == 200;
    }));
  }
  for (int i = 1; i <= 200; ++i) EXPECT_EQ(ran.count(i), 1u) << i;
  EXPECT_FALSE(threads.count(std::this_thread::get_id()));
  EXPECT_LE(threads.size(), 2u);
}

TEST(RunPool, CancelDropsQueuedRunsAndFlagsRunningOnes) {
  std::atomic<int> started{0}, saw_cancel{0}, finished{0};
  RunPool pool(1, [&](const RunTask&, const std::atomic<bool>& cancel) {
    ++started;
    while (!cancel.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++saw_cancel;
    ++finished;
  });
  pool.push({1, 7});
  pool.push({2, 7});
  pool.push({3, 8});
  ASSERT_TRUE(test::eventually([&] { return started == 1; }));
  EXPECT_EQ(pool.queued(), 2u);
  pool.cancel_job(7);  // run 1 running, run 2 queued: both of job 7
  ASSERT_TRUE(test::eventually([&] { return finished == 1 && started == 2; }));
  EXPECT_EQ(pool.queued(), 0u);  // run 2 was dropped; run 3 (job 8) is running now
  EXPECT_EQ(pool.busy(), 1);
  pool.stop();  // cancels run 3 and returns once its worker has
  EXPECT_EQ(saw_cancel, 2);
  EXPECT_EQ(pool.busy(), 0);
  EXPECT_GT(pool.busy_seconds(), 0.0);
}

}  // namespace
}  // namespace granlab::daemon
