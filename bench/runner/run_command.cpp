// `tunebench run SUITE`: runs a benchmark suite's problems x solvers x repetitions on a pool of
// threads into an atomic, resumable run store. See docs/runner.md for the suite format, the store's
// layout, resume semantics and exit codes.
//
// Choices (named here and in docs/runner.md):
// - Threads: std::jthread workers take the next pending run from one queue (bench/runner/run_queue.hpp). A run is
//   independent of every other (its own Problem handle, its own Solver object, a seed derived from what
//   identifies it), so the results do not depend on the thread count; the problem models are built
//   once and shared read-only. Ipopt's MUMPS is serialised by the adapter's own mutex; the runs of
//   such a solver (Capabilities::serialised) are started one at a time, the others go ahead of them.
// - Lane sharing (default): the runs in flight (--runs-in-flight, default 10 x SIMD lanes x --threads)
//   hand their simulations to one servo::LanePool of --threads workers, which packs lanes from
//   different runs together. Every simulation's result is the one it gets alone, bit for bit, so the
//   results are those of --no-lane-sharing; only the cores are better used. A run's wall_seconds then
//   counts the time it waited for the others (each run file records its runs_in_flight). The serialised
//   runs (Ipopt) compute on their own thread, outside the pool: their sequential simulations would
//   otherwise wait behind every pack, and their one-at-a-time chain would set the campaign's length.
// - A run that throws (a solver bug, never a budget or a diverged simulation: those are data) writes
//   no file; the others go on, and the command ends with exit 1 naming it. --resume retries it.
// - Ctrl-C: bench/interrupt removes the temporary files of the runs in flight and exits 130; a run
//   file exists only complete, so --resume continues from exactly the finished runs. The runs in flight
//   lose their progress; --start-for ends a sitting without that loss: after that long no run starts, the
//   runs in flight finish, and the process ends normally (for job time limits and planned stops).
// - Sittings (bench/runner/run_sitting.hpp): each process that computes runs keeps DIR/sittings/<...>.json
//   with its times, CPU time and counts, so the cost of a campaign resumed over several sittings adds up.
// - MPI (bench/runner/distributed.hpp): under mpirun the ranks are the shards; rank 0 creates the store and,
//   after every rank has finished (an allreduce of the exit statuses), assembles the tables.
// - Progress: a bar redrawn every second when stderr is a terminal, one line per finished run otherwise
//   (logs of batch jobs); both carry the ETA of bench/runner/run_eta.hpp (the measured CPU time per
//   evaluation equivalent of each problem x solver pair, and the sitting's CPU time per second).

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "bench/runner/run_command.hpp"
#include "bench/runner/distributed.hpp"
#include "bench/runner/run_eta.hpp"
#include "bench/runner/run_sitting.hpp"
#include "bench/common/progress.hpp"
#include "bench/common/registration.hpp"
#include "bench/common/result_json.hpp"
#include "bench/runner/run_queue.hpp"
#include "bench/runner/run_store.hpp"
#include "bench/runner/suite.hpp"
#include "core/output_file.hpp"
#include "core/seeding.hpp"
#include "problems/servo/lane_pool.hpp"

namespace tb::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// Measured cost of a problem's work [s, one thread, scalar: no SIMD lanes shared].
struct EvaluationCost {
  double low_seconds = 0.0;                   ///< time per evaluation: mean over all sampled points
  double high_seconds = 0.0;                  ///< mean over the sampled points that simulated to the end (neither
                                              ///< diverged nor failed); = low_seconds when none did
  double final_seconds = 0.0;                 ///< final_metrics() once (e.g. stage 2's held-out scoring); 0 without any
  std::size_t points = 0, stopped_early = 0;  ///< sampled points, of which diverged or failed
  std::string final_error;                    ///< what final_metrics() threw, if it did
};

/// Times evaluate() at the problem's start point x0 (when it has one) and at points drawn uniformly in
/// the box (fixed seed): at least 5 and at most 1000 points, about 0.5 s at most, then final_metrics()
/// once (as a run calls it: only when the problem has final metrics) at the first point that simulated
/// to the end, else at x0 or the last point. Two times per evaluation bracket what a run pays: a
/// diverging (or failed) simulation ends early and is cheap; a solver's points are a mix of both (in
/// the study's wide box, 93 % of random points diverge but 6-90 % of a solver's evaluations, by
/// solver), and points a solver visits can cost more than any sampled one (stage 2 refines its
/// integration at some). So --dry-run prints the range, and a lower bound only when no sampled point
/// simulated to the end.
EvaluationCost measure_evaluation_cost(const AnyModel& model) {
  const ProblemInfo& info = model.info();
  Rng rng(1);
  std::vector<double> x(info.dim());
  std::vector<double> stable_point;
  double all_sum = 0.0, stable_sum = 0.0;
  EvaluationCost cost;
  const auto start = Clock::now();
  while (cost.points < 5 || (cost.points < 1000 && std::chrono::duration<double>(Clock::now() - start).count() < 0.5)) {
    if (cost.points == 0 && info.x0.size() == x.size()) {
      x = info.x0;
    } else {
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = rng.uniform(info.lower[i], info.upper[i]);
    }
    Evaluation e;
    const auto t0 = Clock::now();
    model.evaluate(x, e);
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    ++cost.points;
    all_sum += t;
    if (e.diverged || e.failed) {
      ++cost.stopped_early;
    } else {
      stable_sum += t;
      if (stable_point.empty()) stable_point = x;
    }
  }
  const std::size_t stable = cost.points - cost.stopped_early;
  cost.low_seconds = all_sum / static_cast<double>(cost.points);
  cost.high_seconds = stable > 0 ? stable_sum / static_cast<double>(stable) : cost.low_seconds;
  if (!info.final_metric_names.empty()) {
    const std::vector<double>& at = !stable_point.empty() ? stable_point : info.x0.size() == info.dim() ? info.x0 : x;
    const auto t0 = Clock::now();
    try {
      (void)model.final_metrics(at);
    } catch (const std::exception& e) {
      cost.final_error = e.what();
    }
    cost.final_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return cost;
}

/// A budget's limit in evaluation equivalents: the smaller of its evaluation and evaluation-equivalent
/// limits, 0 when it has neither.
double budget_equivalents(const Budget& b) {
  double evals = b.max_evaluations > 0 ? static_cast<double>(b.max_evaluations) : 0.0;
  if (b.max_evaluation_equivalents > 0) {
    evals = evals > 0 ? std::min(evals, b.max_evaluation_equivalents) : b.max_evaluation_equivalents;
  }
  return evals;
}

/// The index of a run's problem x solver pair (0 .. problems x solvers - 1).
std::size_t pair_index(const Suite& suite, const SuiteRun& r) { return r.problem * suite.solvers.size() + r.solver; }

/// The runs of this invocation's shard, in run order.
std::vector<const SuiteRun*> shard_runs(const Suite& suite, const RunArgs& args) {
  std::vector<const SuiteRun*> runs;
  for (const auto& r : suite.runs) {
    if (r.index % args.shard_count == args.shard_index) runs.push_back(&r);
  }
  return runs;
}

int dry_run(const Suite& suite, const RunArgs& args, const std::string& out) {
  const auto runs = shard_runs(suite, args);
  std::vector<EvaluationCost> costs;  // per problem
  for (const auto& p : suite.problems) costs.push_back(measure_evaluation_cost(p.model));
  std::printf("suite %s (hash %s): %zu problems, %zu solver configurations, %lld repetitions: %zu runs",
              suite.name.c_str(), suite.hash.c_str(), suite.problems.size(), suite.solvers.size(),
              static_cast<long long>(suite.repetitions), suite.runs.size());
  if (args.shard_count > 1) std::printf("; shard %zu/%zu: %zu runs", args.shard_index, args.shard_count, runs.size());
  std::printf("\nstore %s\n", out.c_str());
  for (const auto& s : suite.skipped) std::printf("skipped: %s\n", s.c_str());
  std::printf("%-6s %-16s %-4s %-12s %s | %s\n", "index", "run_id", "rep", "est. time", "problem", "solver");
  double low = 0.0, high = 0.0, low_left = 0.0, high_left = 0.0;
  std::size_t unbounded = 0, complete = 0;
  bool lower_bound_only = false;
  for (const SuiteRun* r : runs) {
    // A run already in the store (a campaign to --resume) is listed as complete and left out of the
    // cost of what is left.
    const bool done = run_complete(out, suite, *r);
    if (done) ++complete;
    const Budget& b = suite.problems[r->problem].budget;
    // Estimated cost: the evaluation limit (or the evaluation-equivalent limit) x the measured time of
    // one evaluation, plus the final scoring; a time limit bounds it too. Without any limit the
    // solver's own stopping rule decides, and no estimate is given.
    const double evals = budget_equivalents(b);
    const EvaluationCost& c = costs[r->problem];
    double lo = evals > 0 ? evals * c.low_seconds + c.final_seconds : -1.0;
    double hi = evals > 0 ? evals * c.high_seconds + c.final_seconds : -1.0;
    if (b.max_seconds > 0) {
      lo = lo >= 0 ? std::min(lo, b.max_seconds) : b.max_seconds;
      hi = hi >= 0 ? std::min(hi, b.max_seconds) : b.max_seconds;
    }
    if (lo >= 0) {
      low += lo;
      high += hi;
      if (!done) {
        low_left += lo;
        high_left += hi;
      }
      if (c.stopped_early == c.points) lower_bound_only = true;
    } else {
      ++unbounded;
    }
    std::string est = "unbounded";
    if (done) {
      est = "complete";
    } else if (lo >= 0) {
      est = duration_text(lo);
      if (hi > lo) est.append("-").append(duration_text(hi));
    }
    std::printf("%-6zu %-16s %-4llu %-12s %s | %s\n", r->index, r->id.c_str(),
                static_cast<unsigned long long>(r->repetition), est.c_str(), suite.problems[r->problem].label.c_str(),
                suite.solvers[r->solver].label.c_str());
  }
  std::printf(
      "measured on one thread: time per evaluation, the mean over x0 and random points of the box, and over those of "
      "them that simulated to the end; the final scoring of a run:\n");
  for (std::size_t i = 0; i < suite.problems.size(); ++i) {
    const EvaluationCost& c = costs[i];
    std::printf("  %.3g s  %.3g s  %.3g s  (%zu of %zu points diverged or failed%s)  %s\n", c.low_seconds,
                c.high_seconds, c.final_seconds, c.stopped_early, c.points,
                c.stopped_early == c.points ? ": the estimate is a lower bound" : "", suite.problems[i].label.c_str());
    if (!c.final_error.empty()) {
      std::printf("  warning: the final scoring of %s failed at the timed point: %s\n", suite.problems[i].label.c_str(),
                  c.final_error.c_str());
    }
  }
  auto range = [](double lo, double hi, bool lower_bound) {
    // Appended piece by piece: "lit" + std::string trips GCC 12's -Wrestrict false positive.
    std::string t;
    if (lower_bound) {
      t.append("at least ").append(duration_text(lo)).append(" (");
    }
    t.append(duration_text(lo)).append(" to ").append(duration_text(hi));
    if (lower_bound) t.append(" where points simulated to the end)");
    char buf[64];
    std::snprintf(buf, sizeof buf, " (%.0f-%.0f s)", lo, hi);
    return t.append(buf);
  };
  std::printf("estimated cost: %s of evaluation time on one thread", range(low, high, lower_bound_only).c_str());
  if (unbounded > 0) std::printf(", plus %zu runs without a budget (the solver's own stopping rule)", unbounded);
  std::printf("\n");
  if (complete > 0) {
    std::printf("in the store: %zu of these %zu runs complete; the rest: %s\n", complete, runs.size(),
                range(low_left, high_left, lower_bound_only).c_str());
  } else if (fs::exists(fs::path(out) / "manifest.json")) {
    std::printf(
        "in the store: no run of this suite (a store of another suite, or of another version of it: "
        "`tunebench run --resume` says what changed)\n");
  }
  return 0;
}

// A finished run on the progress display: on a terminal the bar (and an error on its own line),
// otherwise one line per run for the logs of batch jobs.
void progress_finished(Progress& progress, const SuiteRun& run, const Suite& suite, const Result* r,
                       const std::string& error) {
  const std::string terminal_error =
      error.empty() ? "" : "run " + std::to_string(run.index) + " (" + run.id + "): error: " + error;
  progress.finished(
      [&](const Progress::Step& step) {
        char buf[512];
        if (!r) {
          std::snprintf(buf, sizeof buf, "run %zu/%zu %s: error: ", step.done, step.total, run.id.c_str());
          return buf + error;
        }
        std::snprintf(buf, sizeof buf, ": %s, f %.6g, %lld evaluations, %.3f s (ETA %s)",
                      std::string(to_string(r->status)).c_str(), r->f, static_cast<long long>(r->evaluations),
                      r->wall_seconds, step.eta.c_str());
        return "run " + std::to_string(step.done) + "/" + std::to_string(step.total) + " " + run.id + ": " +
               suite.problems[run.problem].label + " | " + suite.solvers[run.solver].label + " rep " +
               std::to_string(run.repetition) + buf;
      },
      terminal_error);
}

}  // namespace

int run_run(const RunArgs& args_in) {
  RunArgs args = args_in;
  if (args.threads < 1 || args.threads > kMaxRunThreads) {
    throw InputError("run: --threads = " + std::to_string(args.threads) + " is out of range; allowed: [1, " +
                     std::to_string(kMaxRunThreads) + "]");
  }
  if (args.shard_count < 1 || args.shard_index >= args.shard_count) {
    throw InputError("run: --shard I/N needs N >= 1 and 0 <= I < N");
  }
  // Under mpirun the ranks are the shards (bench/runner/distributed.hpp). Every rank reads and checks the suite
  // (the same file, so the same verdict); rank 0 creates the store, the others join it.
  const Distributed dist = start_distributed();
  struct Finish {
    const Distributed& d;
    ~Finish() { finish_distributed(d); }
  } finish{dist};
  if (dist.size > 1) {
    if (args.shard_count > 1)
      throw InputError("run: --shard cannot be combined with mpirun (the ranks are the shards)");
    args.shard_index = static_cast<std::size_t>(dist.rank);
    args.shard_count = static_cast<std::size_t>(dist.size);
  }
  const bool root = dist.rank == 0;
  const std::string suite_text = read_text_file(args.suite);
  const Suite suite = resolve_suite(parse_suite_text(suite_text, args.suite));
  const fs::path out = args.out.empty() ? fs::path(suite.output) : fs::path(args.out);
  if (args.dry_run) return root ? dry_run(suite, args, out.string()) : 0;

  const nlohmann::json manifest = make_manifest(suite, suite_text, args.command_line);
  int opened = 0;  // 0: the store is open; 2: rank 0 refused it (and reports why)
  if (root) {
    try {
      open_store(out, suite, manifest, args.resume || args.shard_count > 1);
    } catch (...) {
      (void)broadcast_from_root(dist, 2);
      throw;
    }
  }
  opened = broadcast_from_root(dist, opened);
  if (opened != 0) return opened;
  if (!root) open_store(out, suite, manifest, true);
  if (root) {
    const std::size_t stale = remove_stale_temporaries(out);
    if (stale > 0) {
      std::fprintf(stderr, "run: removed %zu temporary file%s left in the store by interrupted processes\n", stale,
                   stale == 1 ? "" : "s");
    }
  }

  const auto mine = shard_runs(suite, args);
  std::vector<const SuiteRun*> pending;
  std::size_t complete = 0;
  for (const SuiteRun* r : mine) {
    std::string why;
    if (run_complete(out, suite, *r, &why)) {
      ++complete;
    } else {
      if (!why.empty()) std::fprintf(stderr, "run: warning: %s; the run is done again\n", why.c_str());
      pending.push_back(r);
    }
  }
  // Start order: the first pending run of each problem x solver pair, then the others, both in the
  // suite's order. The ETA (bench/runner/run_eta.hpp) has then measured every pair early; after that
  // a problem's runs stay together, so that they share lanes (the pool packs one problem's simulations).
  {
    std::vector<char> seen(suite.problems.size() * suite.solvers.size(), 0);
    std::vector<const SuiteRun*> first, rest;
    for (const SuiteRun* r : pending) {
      char& s = seen[pair_index(suite, *r)];
      (s ? rest : first).push_back(r);
      s = 1;
    }
    pending = std::move(first);
    pending.insert(pending.end(), rest.begin(), rest.end());
  }
  std::fprintf(stderr, "run: %s: %zu runs%s, %zu already complete, %zu to do on %d thread%s -> %s\n",
               suite.name.c_str(), mine.size(),
               args.shard_count > 1
                   ? (" in shard " + std::to_string(args.shard_index) + "/" + std::to_string(args.shard_count)).c_str()
                   : "",
               complete, pending.size(), args.threads, args.threads == 1 ? "" : "s", out.c_str());

  SolverRegistry solvers("solver");
  register_solvers(solvers);
  Progress progress(mine.size(), complete, "runs");  // bench/common/progress.hpp
  // Runs of a serialised solver (Ipopt) take turns; the runs after them go first (bench/runner/run_queue.hpp).
  std::vector<bool> serialised_solver(suite.solvers.size());
  for (std::size_t s = 0; s < suite.solvers.size(); ++s) {
    serialised_solver[s] = solvers.make(suite.solvers[s].spec)->capabilities().serialised;
  }
  std::vector<bool> serialised;
  for (const SuiteRun* r : pending) serialised.push_back(serialised_solver[r->solver]);
  RunQueue queue(serialised);
  std::mutex errors_mutex;
  std::vector<std::string> errors;
  std::atomic<std::size_t> usable{0};
  // Lane sharing: the pool's workers do the simulations of every run in flight.
  std::optional<servo::LanePool> lanes;
  int in_flight = args.threads;
  // Only where every problem simulates in the pool (any other work would run on the runs' own threads,
  // more of them than cores) and no run has a time budget (it would count the waits for lanes).
  std::string no_sharing;
  for (const SuiteRun* r : pending) {
    const SuiteProblem& p = suite.problems[r->problem];
    if (!p.model.info().computes_in_lane_pool) {
      no_sharing = "problem " + p.label + " computes outside the lane pool";
    } else if (p.budget.max_seconds > 0.0) {
      no_sharing = "problem " + p.label + " has a time budget";
    }
    if (!no_sharing.empty()) break;
  }
  if (args.lane_sharing && !no_sharing.empty()) {
    std::fprintf(stderr, "run: lane sharing off (one run per thread): %s\n", no_sharing.c_str());
  }
  if (args.lane_sharing && no_sharing.empty() && !pending.empty()) {
    in_flight = args.runs_in_flight > 0 ? args.runs_in_flight
                                        : kRunsInFlightPerLane * servo::simulate_batch_width() * args.threads;
    lanes.emplace(args.threads);
    std::fprintf(stderr, "run: lane sharing: %d runs in flight, %d simulation thread%s of %d SIMD lanes\n", in_flight,
                 args.threads, args.threads == 1 ? "" : "s", servo::simulate_batch_width());
  }
  std::optional<SittingRecord> sitting;
  if (!pending.empty()) {
    sitting.emplace(out, args.command_line, args.threads, in_flight,
                    std::to_string(args.shard_index) + "/" + std::to_string(args.shard_count), pending.size());
  }
  // --start-for: no run starts once this much time has passed (compared in seconds as a double, so any
  // duration is safe; a nanosecond time_point would overflow above 292 years).
  const auto sitting_start = std::chrono::steady_clock::now();
  auto start_time_over = [&] {
    return args.start_for_seconds > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - sitting_start).count() >=
               args.start_for_seconds;
  };
  // The ETA: the measured cost of each problem x solver pair (bench/runner/run_eta.hpp).
  const int workers = std::min<int>(in_flight, static_cast<int>(std::max<std::size_t>(pending.size(), 1)));
  std::optional<CampaignEta> eta;
  {
    std::vector<std::size_t> pair, problem;
    std::vector<double> budget_eq;
    for (const SuiteRun* r : pending) {
      pair.push_back(pair_index(suite, *r));
      problem.push_back(r->problem);
      budget_eq.push_back(budget_equivalents(suite.problems[r->problem].budget));
    }
    eta.emplace(std::move(pair), std::move(problem), std::move(budget_eq), workers);
  }
  progress.set_estimator([&] { return eta->seconds_left(); });
  std::atomic<int> next_worker{0};
  std::atomic<std::size_t> started{0};
  // A run file that cannot be written (a full disk, a lost mount) stops the sitting: no run starts after
  // it, since none could be stored; the runs in flight finish and are stored if they can be.
  std::atomic<bool> store_failed{false};
  std::string store_error;
  std::atomic<std::size_t> lost{0};
  std::atomic<std::size_t> taken_elsewhere{0};  // runs another process on the store claimed first
  // The claim goes when the run ends, however it ends (stored, failed, not storable).
  struct ReleaseClaim {
    const fs::path& dir;
    const SuiteRun& run;
    ~ReleaseClaim() { release_run(dir, run); }
  };
  auto worker = [&] {
    const int w = next_worker++;
    for (std::size_t k = queue.next(pending.size()); k < pending.size(); k = queue.next(k)) {
      if (store_failed) break;
      // Run k is left for a later sitting. If it is a serialised one, the queue keeps counting it in
      // flight, which would hold back the other serialised runs; that is harmless only because the time
      // stays over, so every worker stops at its next run.
      if (start_time_over()) break;
      // Another process on this store (a second `--resume`, an overlapping shard) may have taken the run
      // since the list was made: it is left to that process (bench/runner/run_store.hpp, claim_run). The
      // run is checked once more after the claim: a process that stored it and released its claim before
      // this claim is seen then.
      const SuiteRun& run = *pending[k];
      bool claimed = false;
      try {
        claimed = claim_run(out, run);
      } catch (const InputError& e) {
        {
          const std::lock_guard lock(errors_mutex);
          if (!store_failed) store_error = e.what();
        }
        store_failed = true;
        break;
      }
      if (!claimed) {
        ++taken_elsewhere;
        continue;
      }
      const ReleaseClaim release{out, run};
      if (run_complete(out, suite, run)) {
        ++taken_elsewhere;
        continue;
      }
      ++started;
      // A serialised run (one at a time) computes on its own thread, outside the pool: in the pool its
      // simulations, one at a time, would wait behind the packs of all the other runs in flight, and the
      // chain of serialised runs, each slowed that way, would become the campaign's critical path.
      const servo::LanePool::Use use(lanes && !serialised[k] ? &*lanes : nullptr);
      const SuiteProblem& problem = suite.problems[run.problem];
      CampaignEta::Meter& meter = eta->start(w, k);
      const servo::LanePool::CostSink cost(&meter.pool_cpu_seconds);
      struct EndMeter {
        CampaignEta& eta;
        int w;
        ~EndMeter() { eta.finish(w); }
      } end_meter{*eta, w};
      try {
        std::unique_ptr<Solver> solver = solvers.make(suite.solvers[run.solver].spec);
        const Result r =
            solve_seeded(*solver, problem.model, problem.budget, suite.seed, run.repetition, 1, &meter.equivalents);
        eta->finish(w);  // before the log line, whose ETA counts this run as done
        try {
          save_json(run_json(suite, run, r, in_flight), prepare_run_file(out, run).string());
        } catch (const InputError& e) {
          {
            const std::lock_guard lock(errors_mutex);
            if (!store_failed) store_error = e.what();
          }
          store_failed = true;
          ++lost;
          progress_finished(progress, run, suite, nullptr, e.what());
          continue;
        }
        if (r.status != Status::failure) ++usable;
        progress_finished(progress, run, suite, &r, "");
        sitting->run_finished(true);
      } catch (const std::exception& e) {
        const std::string what = "run " + std::to_string(run.index) + " (" + run.id + ", " + problem.label + " | " +
                                 suite.solvers[run.solver].label + " rep " + std::to_string(run.repetition) +
                                 "): " + e.what();
        {
          const std::lock_guard lock(errors_mutex);
          errors.push_back(what);
        }
        eta->finish(w);
        progress_finished(progress, run, suite, nullptr, e.what());
        sitting->run_finished(false);
      }
    }
  };
  {
    // On a terminal the bar is redrawn every second (a fresh ETA while long runs are in flight).
    std::jthread ticker;
    if (progress.on_terminal() && !pending.empty()) {
      ticker = std::jthread([&progress](std::stop_token stop) {
        std::mutex m;
        std::condition_variable_any cv;
        std::unique_lock lock(m);
        while (!cv.wait_for(lock, stop, std::chrono::seconds(1), [] { return false; }) && !stop.stop_requested()) {
          progress.tick();
        }
      });
    }
    std::vector<std::jthread> pool;
    for (int t = 0; t < workers; ++t) pool.emplace_back(worker);
    pool.clear();  // joins the workers before the ticker stops
  }
  progress.end();
  const std::size_t not_started = pending.size() - started - taken_elsewhere;
  if (taken_elsewhere > 0) {
    std::fprintf(stderr, "run: %zu run%s computed by another process on this store, left to it\n",
                 taken_elsewhere.load(), taken_elsewhere == 1 ? " was" : "s were");
  }
  if (store_failed) {
    // The sitting record may not be writable either; the message below is what counts.
    try {
      if (sitting) sitting->end(not_started);
    } catch (const std::exception&) {
    }
    std::fprintf(stderr,
                 "tunebench: error: run: cannot store a run in '%s': %s; stopped: %zu run%s not started, %zu computed "
                 "but not stored; every stored run is kept: free the space and complete the campaign with `tunebench "
                 "run SUITE --out %s --resume`\n",
                 out.c_str(), store_error.c_str(), not_started, not_started == 1 ? "" : "s", lost.load(), out.c_str());
  }
  if (sitting) sitting->end(not_started);
  if (not_started > 0 && !store_failed) {
    std::fprintf(stderr, "run: --start-for %g s elapsed: %zu run%s not started, left for `--resume`\n",
                 args.start_for_seconds, not_started, not_started == 1 ? "" : "s");
  }
  if (lanes) {
    const servo::LanePool::Counts c = lanes->counts();
    auto ratio = [](std::uint64_t a, std::uint64_t b) {
      return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
    };
    std::fprintf(stderr,
                 "run: lane sharing: %llu packs of %d lanes, %.2f lanes used per pack, %.0f %% of the lanes' substeps "
                 "used; %llu whole tasks\n",
                 static_cast<unsigned long long>(c.packs), servo::simulate_batch_width(), ratio(c.lanes_used, c.packs),
                 100.0 * ratio(c.lane_substeps, c.pack_substeps), static_cast<unsigned long long>(c.tasks));
  }

  if (!errors.empty()) {
    for (const auto& e : errors) std::fprintf(stderr, "run: error: %s\n", e.c_str());
    std::fprintf(stderr,
                 "run: %zu runs failed with an error and wrote no file; the others are kept (--resume retries them)\n",
                 errors.size());
  }
  // Exit 2 when a run could not be stored (the output the user asked for cannot be written), 1 when a
  // run failed with an error, 3 when this process ran something and none of it gave a usable point.
  const int local = store_failed ? 2 : !errors.empty() ? 1 : (started > 0 && usable == 0 ? 3 : 0);
  // Every rank has finished its runs once this returns (a barrier); 2 anywhere wins over 1, 1 over 3.
  const int worst = max_over_ranks(dist, local == 2 ? 3 : local == 1 ? 2 : local == 3 ? 1 : 0);
  if (!root) return local;
  if (worst == 3) return 2;
  if (worst == 2) return 1;
  std::size_t all_complete = 0;
  for (const auto& r : suite.runs) all_complete += run_complete(out, suite, r) ? 1 : 0;
  if (all_complete == suite.runs.size()) {
    assemble_tables(out, suite);
    std::printf("run: %zu of %zu runs complete; wrote %s/runs.csv and runs.jsonl\n", all_complete, suite.runs.size(),
                out.c_str());
  } else {
    std::printf(
        "run: %zu of %zu runs complete (the missing ones: other shards' runs, or runs not started); the tables "
        "are assembled when all are (run the last shard, or `tunebench run SUITE --resume`)\n",
        all_complete, suite.runs.size());
  }
  return local;
}

}  // namespace tb::cli
