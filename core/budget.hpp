#pragma once
// One budget for every run, enforced centrally by the tb::Problem handle (not by each solver), and the
// names of the reasons a run can stop.

#include <cstdint>
#include <optional>
#include <string_view>

namespace tb {

class OptionBinder;

/// Why a run ended. Part of every Result.
enum class StopReason {
  none,                        ///< not stopped (never in a finished Result)
  max_evaluations,             ///< Budget::max_evaluations objective evaluations were spent
  max_evaluation_equivalents,  ///< Budget::max_evaluation_equivalents were spent (derivatives priced in)
  max_time,                    ///< Budget::max_seconds of wall time elapsed
  target_reached,              ///< a feasible point with f <= Budget::target was found
  population_cv,               ///< population coefficient of variation fell below its threshold (paper criterion 1)
  best_stagnation,             ///< best point moved less than its threshold over the window (paper criterion 2)
  max_generations,             ///< generation limit of a population-based solver (paper criterion 3)
  solver_converged,            ///< the solver's own convergence test (tolerances) was met
  max_iterations,              ///< the solver's own iteration limit (Ipopt max_iter, Ceres max_num_iterations)
  observer,                    ///< an observer callback asked to stop
  solver_failure,              ///< the solver ended with an error of its own (see the message)
};

std::string_view to_string(StopReason reason);

/// Limits that apply to any solver. Zero (or unset) means "no limit".
struct Budget {
  std::int64_t max_evaluations = 0;  ///< objective evaluations (each also evaluates the constraints)
  /// Evaluations plus derivative_cost * gradient evaluations (ProblemInfo::derivative_cost), so that
  /// gradient and derivative-free solvers get the same cost; 0 = no limit.
  double max_evaluation_equivalents = 0.0;
  double max_seconds = 0.0;                     ///< wall time of the run [s]
  std::optional<double> target = std::nullopt;  ///< stop once a feasible point has f <= target

  /// Throws InputError naming the bad field.
  void validate() const;
};

/// The objective evaluations a solver that takes no derivatives may spend under `b`: max_evaluations,
/// or floor(max_evaluation_equivalents) (each such evaluation costs one equivalent), the smaller when
/// both are set; 0 when neither is (no evaluation limit). For solvers that size their run from the
/// budget (pagmo's population and generations).
std::int64_t derivative_free_evaluations(const Budget& b);

}  // namespace tb
