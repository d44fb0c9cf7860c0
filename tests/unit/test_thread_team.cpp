// The DEM's thread team: every task of every job runs exactly once, on any
// team size, whatever the order in which jobs of different sizes follow.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sinter/granular/thread_team.hpp"

using sinter::granular::ThreadTeam;

namespace {
// Runs `jobs` jobs whose sizes cycle through `sizes` on a team of `threads`, and returns how many
// (job, task) pairs ran a number of times other than once.
long miscounted_tasks(std::size_t threads, const std::vector<std::size_t>& sizes, int jobs) {
  ThreadTeam team(threads);
  std::size_t most = 0;
  for (auto s : sizes) most = std::max(most, s);
  std::vector<std::atomic<int>> runs(most + 1);
  long wrong = 0;
  for (int j = 0; j < jobs; ++j) {
    const std::size_t tasks = sizes[static_cast<std::size_t>(j) % sizes.size()];
    for (auto& r : runs) r.store(0, std::memory_order_relaxed);
    auto f = [&](std::size_t t) { runs[t < most ? t : most].fetch_add(1, std::memory_order_relaxed); };
    team.run(f, tasks);
    for (std::size_t t = 0; t <= most; ++t) wrong += runs[t].load(std::memory_order_relaxed) != (t < tasks ? 1 : 0);
  }
  return wrong;
}
}  // namespace

// The race this guards against: a worker woken late for a small job could read the next, larger job's
// task count with the small job's generation, take the exhausted end of an old home range for open tasks
// and run them twice (the caller then waited forever for a count it had passed; now run() throws).
// Alternating small and large jobs, with more threads than cores so that workers are descheduled mid-job:
// with the old publication restored, this test failed in 10 of 10 runs on 2 cores (within 20-80 ms; with
// at most 4 threads, 3 of 10), and it passes 10 of 10 with the fix (about 1 s).
TEST(ThreadTeam, RunsEveryTaskExactlyOnceWhenSmallAndLargeJobsAlternate) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (std::size_t threads : {2u, 3u, std::min(4u * cores, 16u)}) {
    EXPECT_EQ(miscounted_tasks(threads, {7, 32}, 40000), 0) << threads << " threads, jobs of 7 and 32 tasks";
    EXPECT_EQ(miscounted_tasks(threads, {1, 64, 3, 0, 33}, 40000), 0) << threads << " threads, jobs of 0 to 64 tasks";
  }
}

TEST(ThreadTeam, OneThreadRunsEveryTaskInOrderOnTheCaller) {
  ThreadTeam team(1);
  std::vector<std::size_t> order;
  const auto caller = std::this_thread::get_id();
  bool elsewhere = false;
  auto f = [&](std::size_t t) {
    order.push_back(t);
    elsewhere |= std::this_thread::get_id() != caller;
  };
  team.run(f, 5);
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(elsewhere);
}

// A task's exception reaches the caller once the job is over; the other tasks still ran, and the team
// runs the next job normally.
TEST(ThreadTeam, RethrowsATaskExceptionAfterEveryOtherTaskRan) {
  ThreadTeam team(3);
  std::vector<std::atomic<int>> runs(40);
  auto failing = [&](std::size_t t) {
    runs[t].fetch_add(1);
    if (t == 17) throw std::runtime_error("task 17 failed");
  };
  EXPECT_THROW(team.run(failing, 40), std::runtime_error);
  for (std::size_t t = 0; t < 40; ++t) EXPECT_EQ(runs[t].load(), 1) << "task " << t;
  std::atomic<int> total{0};
  auto count = [&](std::size_t) { total.fetch_add(1); };
  team.run(count, 40);
  EXPECT_EQ(total.load(), 40);
}

TEST(ThreadTeam, RefusesAnEmptyTeam) { EXPECT_THROW(ThreadTeam team(0), std::invalid_argument); }
