#include "sinter/granular/thread_team.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace sinter::granular {

namespace {
void relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

// Returns once a != old: spins ~50 us, then sleeps until notified.
void await_change(const std::atomic<int>& a, int old) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
  for (int k = 0;; ++k) {
    if (a.load(std::memory_order_acquire) != old) return;
    relax();
    if ((k & 63) == 63 && std::chrono::steady_clock::now() > until) break;
  }
  while (a.load(std::memory_order_acquire) == old) a.wait(old, std::memory_order_acquire);
}
}  // namespace

ThreadTeam::ThreadTeam(std::size_t threads) : nt_(threads), homes_(new Home[threads > 0 ? threads : 1]) {
  if (threads == 0) throw std::invalid_argument("ThreadTeam: at least one thread (the caller) is required");
  try {
    for (std::size_t t = 1; t < nt_; ++t) workers_.emplace_back([this, t] { work(t); });
  } catch (...) {  // a thread could not be started: stop the ones that were, or their destructors terminate
    stop_workers();
    throw;
  }
}

void ThreadTeam::stop_workers() {
  stop_.store(true, std::memory_order_relaxed);
  go_.fetch_add(1, std::memory_order_release);
  go_.notify_all();
  for (auto& w : workers_) w.join();
  workers_.clear();
}

ThreadTeam::~ThreadTeam() { stop_workers(); }

void ThreadTeam::run_job(Job job, void* ctx, std::size_t tasks) {
  if (tasks > 0x7fffffffULL) throw std::invalid_argument("ThreadTeam: more than 2^31 - 1 tasks in one job");
  if (broken_) throw std::logic_error("ThreadTeam: the team ran a task twice earlier and cannot be trusted");
  job_ = job;
  ctx_ = ctx;
  completed_.store(0, std::memory_order_relaxed);
  // The generation lives in the upper 32 bits of each word: it wraps after 2^32 jobs, skipping 0, the
  // words' initial generation.
  if (++generation_ == 0) ++generation_;
  const std::uint64_t g = generation_;
  for (std::size_t h = 0; h < nt_; ++h)  // publishes job_, ctx_
    homes_[h].next.store(g << 32 | home_begin(h, tasks), std::memory_order_release);
  // The generation and its task count in one word: a worker that reads a stale generation must also
  // read that generation's count, or it would take the exhausted end of an old home range for open
  // tasks of the new job (a job with more tasks) and run them twice (tests: ThreadTeam.*).
  published_.store(g << 32 | tasks, std::memory_order_release);
  go_.fetch_add(1, std::memory_order_release);
  go_.notify_all();
  work_on(g, tasks, 0);
  const auto want = static_cast<int>(tasks);
  int done = completed_.load(std::memory_order_acquire);
  for (; done < want; done = completed_.load(std::memory_order_acquire)) await_change(completed_, done);
  // More completions than tasks means a task ran twice: a broken team, which must stop the run, not hang it.
  if (done != want) {
    broken_ = true;
    error_ = nullptr;
    throw std::logic_error("ThreadTeam: " + std::to_string(done) + " completions for a job of " +
                           std::to_string(want) + " tasks (a task ran twice)");
  }
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

// Claims and runs tasks of generation g (of `tasks` tasks), its own home range first, until none is left.
void ThreadTeam::work_on(std::uint64_t g, std::size_t tasks, std::size_t self) {
  for (std::size_t k = 0; k < nt_; ++k) {
    const std::size_t h = (self + k) % nt_;
    const std::uint64_t end = home_begin(h + 1, tasks);
    std::atomic<std::uint64_t>& next = homes_[h].next;
    std::uint64_t c = next.load(std::memory_order_acquire);
    for (;;) {
      if ((c >> 32) != g || (c & 0xffffffffULL) >= end) break;
      if (!next.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
      try {
        job_(ctx_, static_cast<std::size_t>(c & 0xffffffffULL));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
      completed_.fetch_add(1, std::memory_order_acq_rel);
      completed_.notify_all();
      c = next.load(std::memory_order_acquire);
    }
  }
}

void ThreadTeam::work(std::size_t self) {
  int seen = 0;
  for (;;) {
    await_change(go_, seen);
    seen = go_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_relaxed)) return;
    const std::uint64_t p = published_.load(std::memory_order_acquire);
    work_on(p >> 32, static_cast<std::size_t>(p & 0xffffffffULL), self);
  }
}

}  // namespace sinter::granular
