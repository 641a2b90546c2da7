#pragma once
// tb::cli::CampaignEta: the time left of a `tunebench run` sitting, from the work done and the measured
// cost of each problem x solver pair (bench/runner/run_command.cpp draws it; docs/runner.md, "Progress").
//
// Choices (named here and in docs/runner.md):
// - The cost of a run is CPU time [s]: its own thread's (pthread_getcpuclockid, read while it runs) plus
//   its share of the lane pool's packs and tasks (servo::LanePool::CostSink). CPU time, not wall time:
//   under lane sharing a run's wall time is mostly waiting for the others.
// - A pending run is expected to cost what the finished runs of its pair cost on average. Before any
//   has finished: its expected evaluation equivalents (the budget's limit, else the mean of its
//   problem's finished runs) times the CPU time per evaluation equivalent measured on the pair (finished
//   and in-flight runs), else on the problem, else on every run so far. A run in flight is expected to
//   cost that times the share of its expected equivalents not yet done.
// - Time left = expected CPU time left / the CPU time done per second of this sitting (the rate at
//   which this machine, with these threads, has been doing the work).
// - Unknown ("?") until some run has spent a measurable evaluation equivalent.

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <mutex>
#include <vector>

namespace tb::cli {

class CampaignEta {
 public:
  /// pair[k]: an id of pending run k's problem x solver pair; problem[k]: of its problem; budget_eq[k]:
  /// its budget's limit in evaluation equivalents (the smaller of the evaluation and the evaluation-
  /// equivalent limits; 0 when it has neither). `workers`: the threads that run them.
  CampaignEta(std::vector<std::size_t> pair, std::vector<std::size_t> problem, std::vector<double> budget_eq,
              int workers);

  /// What a worker fills while run k is in flight (the run's Problem handle publishes its equivalents,
  /// the lane pool adds its CPU time).
  struct Meter {
    std::atomic<double> equivalents{0.0};
    std::atomic<double> pool_cpu_seconds{0.0};
  };
  /// Worker `w` (0 <= w < workers) starts pending run k on the calling thread.
  Meter& start(int w, std::size_t k);
  /// Worker `w`'s run ended (stored or not); its cost is measured now.
  void finish(int w);

  /// Expected wall time left [s], or a negative number when nothing has been measured yet.
  double seconds_left() const;

 private:
  struct Slot {
    bool active = false;
    std::size_t run = 0;
    clockid_t clock{};
    double thread_cpu0 = 0.0;
    Meter meter;
  };
  struct Sums {
    double runs = 0.0, cpu = 0.0, eq = 0.0;
  };
  double slot_cpu(const Slot& s) const;  // under mutex_

  std::vector<std::size_t> pair_, problem_;
  std::vector<double> budget_eq_;
  std::vector<char> finished_;
  std::vector<Slot> slots_;
  std::vector<Sums> pair_done_, problem_done_;
  Sums all_done_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  mutable std::mutex mutex_;
};

}  // namespace tb::cli
