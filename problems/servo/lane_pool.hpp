#pragma once
// servo::LanePool: the SIMD lanes of simulate_batch() shared by simulations that run at the same time
// in different threads, such as the runner's runs in flight (docs/runner.md, "Lane sharing").
//
// A population method hands simulate_batch() a whole population, but most metaheuristics (pagmo's
// DE, SaDE, CMA-ES, PSO, ABC, GWO; Firefly's sequential variant) and every local solver evaluate one
// point at a time, and one gain set fills one lane of a pack. The pool takes the simulations of many
// runs at once and packs lanes from different runs together. It owns `workers` threads, which do all
// its simulations; the threads that ask (the runs) wait meanwhile, so the cores in use are the
// workers, however many runs are in flight.
//
// Choices (named here and in docs):
// - The unit of work is one run of one gain set at one substep count: the first run (error-controlled,
//   m = m_min) or one refinement level (2m, 4m, ...). A pack holds up to simulate_batch_width() such
//   jobs with the same plant, controller and options (equal bit for bit), the same reference object
//   (the same address: objects alive at the same time have distinct addresses; the problem models
//   hold one reference for all their runs) and the same substep count. After a job, its own gain set's decisions are
//   taken exactly as simulate() takes them (detail::needs_check, detail::accept_refinement), and its next level is
//   queued.
// - Lanes never share a decision, and a lane's result does not depend on its lane-mates
//   (tests/servo/simd_test.cpp): each simulation therefore gets exactly simulate()'s result, bit for
//   bit, whatever it was packed with, and results do not depend on timing or on the number of runs in
//   flight (tests/servo/lane_pool_test.cpp).
// - Which pack next: the oldest job's group when it fills a pack; else the oldest group that fills
//   one, but the oldest job is passed over at most kMaxPassOver times in a row (no run waits
//   without bound); else the oldest job's group as it is. A worker is never idle while work waits.
// - Work that does not pack (the derivative passes of the gradient solvers, runs that record their
//   series) goes to the workers as a whole task, in the same queue, so that it also stays within the
//   workers' cores.
// - Cost: the CPU time a worker spends on a pack is shared evenly by its lanes' requests (lanes of one
//   pack have the same substep count, so they cost the same); a whole task's CPU time is its request's.
//   Each share is added to the CostSink of the thread that asked (the runner's ETA, bench/runner/run_eta.hpp).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "problems/servo/simulate.hpp"

namespace tb::servo {

class LanePool {
 public:
  /// Starts `workers` (>= 1) threads.
  explicit LanePool(int workers);
  ~LanePool();
  LanePool(const LanePool&) = delete;
  LanePool& operator=(const LanePool&) = delete;

  /// simulate_batch(plant, controller, gains, reference, options), its lanes shared with the other
  /// requests in flight. Blocks until every gain set is done. The objects must stay alive and unchanged
  /// until it returns (they do: the caller waits). Result i equals simulate() of gain set i bit for bit
  /// in every field but sim_seconds (this request's wall time shared evenly).
  std::vector<SimResult> simulate(const PlantParams& plant, const ControllerParams& controller,
                                  std::span<const Gains> gains, const SampledReference& reference,
                                  const SimOptions& options);

  /// Runs fn on a worker and returns when it has finished (rethrows what it threw).
  void run(const std::function<void()>& fn);

  int workers() const { return static_cast<int>(threads_.size()); }

  /// Work done so far: packs run, the lanes of them that carried a job, the same two weighted by the
  /// substeps per period (the cost of a pack), and whole tasks.
  struct Counts {
    std::uint64_t packs = 0, lanes_used = 0, pack_substeps = 0, lane_substeps = 0, tasks = 0;
  };
  Counts counts() const;

  /// The pool that serves this thread's simulations (set by Use), or nullptr: simulate() and its
  /// relatives then compute on the calling thread. Never set on the pool's own workers.
  static LanePool* current();

  /// Routes the calling thread's simulations to `pool` for its lifetime (nullptr: directly).
  class Use {
   public:
    explicit Use(LanePool* pool);
    ~Use();
    Use(const Use&) = delete;
    Use& operator=(const Use&) = delete;

   private:
    LanePool* previous_;
  };

  /// Adds the CPU time [s] the pool's workers spend on the calling thread's simulations and tasks to
  /// `*cpu_seconds` for its lifetime (nullptr: to nothing).
  class CostSink {
   public:
    explicit CostSink(std::atomic<double>* cpu_seconds);
    ~CostSink();
    CostSink(const CostSink&) = delete;
    CostSink& operator=(const CostSink&) = delete;

   private:
    std::atomic<double>* previous_;
  };

  /// A job may be passed over for fuller packs this many times in a row.
  static constexpr int kMaxPassOver = 64;

 private:
  struct Request;
  struct Job {
    Request* req = nullptr;
    std::size_t i = 0;                            ///< gain set within the request
    int m = 0;                                    ///< substeps per period of this run
    bool first = false;                           ///< the error-controlled first run (else a refinement level)
    const std::function<void()>* task = nullptr;  ///< a whole task instead of a lane
  };

  // The settings shared by the requests in flight: each request gets the id of its settings.
  struct Context {
    PlantParams plant;
    ControllerParams ctrl;
    SimOptions options;
    const SampledReference* ref = nullptr;
    std::uint64_t id = 0;
    int users = 0;
  };
  std::uint64_t acquire_context(const PlantParams& plant, const ControllerParams& ctrl, const SimOptions& options,
                                const SampledReference* ref);  // under mutex_
  void release_context(std::uint64_t id);                      // under mutex_

  void work();
  std::vector<Job> next_pack();  // under mutex_; empty only when stopping
  void run_pack(const std::vector<Job>& pack, double cpu0);  // cpu0: the worker's CPU time when it took the pack
  void finish(Request& req);  // under mutex_

  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  std::deque<Job> queue_;  // oldest first
  std::vector<Context> contexts_;
  std::uint64_t next_context_ = 1;
  int passed_over_ = 0;
  bool stop_ = false;
  Counts counts_;
  std::vector<std::jthread> threads_;
};

}  // namespace tb::servo
