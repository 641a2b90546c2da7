#pragma once
// The stopping study of `tunebench report` (docs/report.md, "Stopping study"): for one population
// criterion at one threshold, replayed in shadow mode on full runs (core/shadow_stopping.hpp), what
// stopping there would have saved and cost. The measures follow Zielinski & Laur, "Stopping criteria
// for differential evolution in constrained single-objective optimization" (Advances in Differential
// Evolution, SCI 143, 2008): the success ("convergence") rate with the stop and the additional
// computational effort after the target was reached, plus evaluations saved, error penalty and the
// premature-stop rate. Tested in tests/report/report_stopping_test.cpp against hand computations.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "bench/report/report_stats.hpp"

namespace tb::report {

/// One run, seen from one criterion at one threshold.
struct StopRun {
  double end_evaluations = 0.0;  ///< E_budget: the evaluations the run actually used
  std::optional<double> end_f;   ///< the run's final best f (empty: failed run)
  bool end_feasible = false;
  double end_violation = 0.0;
  /// Where the criterion fired (evaluations, best f, best violation then); empty: it never did, and
  /// the run "with the stop" is the run itself.
  struct Stop {
    double evaluations = 0.0;
    double f = 0.0;
    double violation = 0.0;
  };
  std::optional<Stop> stop;
  /// First evaluation of the full run with a feasible best f <= target (report_stats first_hit);
  /// empty: never.
  std::optional<double> hit_evaluation;
};

struct StopSummary {
  std::size_t runs = 0;
  std::size_t fired = 0;  ///< runs in which the criterion fired
  /// 1 - E_stop / E_budget per run (0 for a run in which it never fired): mean and median.
  double saved_mean = 0.0, saved_median = 0.0;
  /// E_stop per run (E_budget for a run in which it never fired): median, the evaluations a run uses
  /// when it stops by the criterion.
  double e_stop_median = 0.0;
  /// Error penalty f(stop) - f(budget) over the runs whose end and stop point are both feasible
  /// (`penalty_runs` of them): median, mean and max; relative: (f(stop) - f(budget)) / |f(budget)|,
  /// median over those runs with f(budget) != 0 (NaN when none).
  std::size_t penalty_runs = 0;
  double penalty_median = 0.0, penalty_mean = 0.0, penalty_max = 0.0, penalty_relative_median = 0.0;
  /// Premature stops: the criterion fired, the run ended feasible, and either the stop point was not
  /// feasible or the run improved afterwards by more than delta |f(stop)|.
  std::size_t premature = 0;
  /// Success at the target without the stop (the full run) and with it (the point at the stop).
  std::size_t success_without = 0, success_with = 0;
  Interval wilson_without, wilson_with;
  /// Zielinski & Laur's additional computational effort, (E_stop - E_hit) / E_hit, mean over the runs
  /// successful with the stop (`effort_runs` of them); empty when none.
  std::size_t effort_runs = 0;
  std::optional<double> additional_effort_mean;
};

/// Whether the stop point counts as feasible: the run ended feasible and the violation at the stop is
/// at most the final one (the store has no feasibility tolerance; the same rule as first_hit).
bool stop_point_feasible(const StopRun& r);

/// Needs at least one run. `target`: success threshold on f; `delta`: relative improvement after the
/// stop that makes it premature (>= 0).
StopSummary summarize_stops(const std::vector<StopRun>& runs, double target, double delta);

/// The runs of one problem x solver pair seen from one criterion at one threshold, with the success
/// target of its problem.
struct PairStops {
  std::string problem, solver;
  std::vector<StopRun> runs;
  double target = 0.0;
};

/// The stopping verdict of one criterion at one threshold, pooled over pairs (docs/report.md,
/// "Stopping verdict"). A pair *fires* when the criterion fired in at least one of its runs; it
/// *loses accuracy* when fewer of its runs succeed with the stop than without it.
struct StopVerdict {
  std::size_t pairs = 0, pairs_fired = 0;
  std::size_t runs = 0, fired = 0;
  /// 1 - E_stop/E_budget, mean over the runs in which the criterion fired (NaN when none did).
  double saved_mean_fired = 0.0;
  /// The evaluations of all runs that stopping would have saved: 1 - sum E_stop / sum E_budget.
  double saved_share = 0.0;
  std::size_t premature = 0;  ///< of the fired runs (StopSummary::premature)
  std::size_t success_without = 0, success_with = 0;
  /// (f(stop) - f(budget)) / |f(budget)| over the fired runs whose stop point and end are feasible and
  /// f(budget) != 0: median and max (NaN when none).
  double penalty_relative_median = 0.0, penalty_relative_max = 0.0;
  /// The pairs that lose accuracy, with the successes they lose; in the given order.
  struct Loss {
    std::string problem, solver;
    std::size_t lost = 0;
  };
  std::vector<Loss> losses;
  std::size_t successes_lost = 0;  ///< the sum of their `lost`
};

/// Needs at least one pair with a run.
StopVerdict pool_stops(const std::vector<PairStops>& pairs, double delta);

/// One computed sentence: whether stopping by `criterion` at `threshold` saves evaluations without
/// losing accuracy at the success targets, and where it does not (problem and solver names as given).
std::string verdict_sentence(const std::string& criterion, double threshold, const StopVerdict& v);

}  // namespace tb::report
