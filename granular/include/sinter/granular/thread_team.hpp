// A persistent team of threads for the DEM's parallel phases.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace sinter::granular {

// run(f, k) calls f(0) .. f(k-1), each exactly once, and returns when all are
// done. The tasks are cut into one contiguous home range per team thread (the
// caller is thread 0); a thread runs its home tasks first, so the same thread
// keeps working on the same blocks (and their data stays in its cache) step
// after step, and then takes what is left of the others' ranges. A thread that
// is slow or descheduled on a shared machine therefore does not hold the
// others back: they finish its tasks. The caller gives each task a fixed piece
// of work (DemSystem: one block of its split), so results depend only on the
// task count, never on which OS thread ran what or when. Every wait spins for
// ~50 us (long enough for a balanced step's stragglers) and then sleeps on the
// atomic (a futex on Linux), so a waiting thread gives its CPU back, whatever
// OMP_WAIT_POLICY says. An exception thrown by a task is rethrown by run()
// once every task of the job has finished; the other tasks still run.
class ThreadTeam {
public:
  explicit ThreadTeam(std::size_t threads);  // threads >= 1; the caller is one of them
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;
  std::size_t size() const { return nt_; }

  template <class F>
  void run(F& f, std::size_t tasks) {
    run_job([](void* c, std::size_t t) { (*static_cast<F*>(c))(t); }, &f, tasks);
  }

private:
  struct alignas(64) Home {
    std::atomic<std::uint64_t> next{0};  // generation << 32 | next task of this home range
  };
  using Job = void (*)(void*, std::size_t);
  void run_job(Job job, void* ctx, std::size_t tasks);
  std::uint64_t home_begin(std::size_t h, std::size_t tasks) const { return h * tasks / nt_; }
  void work_on(std::uint64_t generation, std::size_t tasks, std::size_t self);
  void work(std::size_t self);
  void stop_workers();

  std::size_t nt_;
  std::unique_ptr<Home[]> homes_;
  std::vector<std::thread> workers_;
  Job job_ = nullptr;
  void* ctx_ = nullptr;
  std::uint32_t generation_ = 0;  // the caller's only
  bool broken_ = false;           // a job had more completions than tasks: every later run() refuses
  alignas(64) std::atomic<std::uint64_t> published_{0};  // generation << 32 | its task count
  alignas(64) std::atomic<int> go_{0};
  alignas(64) std::atomic<int> completed_{0};
  std::atomic<bool> stop_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace sinter::granular
