#include "core/budget.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/options.hpp"

namespace tb {

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none:
      return "none";
    case StopReason::max_evaluations:
      return "max_evaluations";
    case StopReason::max_evaluation_equivalents:
      return "max_evaluation_equivalents";
    case StopReason::max_time:
      return "max_time";
    case StopReason::target_reached:
      return "target_reached";
    case StopReason::population_cv:
      return "population_cv";
    case StopReason::best_stagnation:
      return "best_stagnation";
    case StopReason::max_generations:
      return "max_generations";
    case StopReason::solver_converged:
      return "solver_converged";
    case StopReason::max_iterations:
      return "max_iterations";
    case StopReason::observer:
      return "observer";
    case StopReason::solver_failure:
      return "solver_failure";
  }
  return "unknown";
}

void Budget::validate() const {
  if (max_evaluations < 0) {
    throw InputError("budget: max_evaluations must be >= 0 (0 = unlimited), got " + std::to_string(max_evaluations));
  }
  if (!(max_seconds >= 0.0) || !std::isfinite(max_seconds)) {
    throw InputError("budget: max_seconds must be a finite value >= 0 (0 = unlimited), got " +
                     std::to_string(max_seconds));
  }
  if (!(max_evaluation_equivalents >= 0.0) || !std::isfinite(max_evaluation_equivalents)) {
    throw InputError("budget: max_evaluation_equivalents must be a finite value >= 0 (0 = unlimited), got " +
                     std::to_string(max_evaluation_equivalents));
  }
  if (target && !std::isfinite(*target)) {
    throw InputError("budget: target must be finite");
  }
}

std::int64_t derivative_free_evaluations(const Budget& b) {
  std::int64_t n = b.max_evaluations;
  if (b.max_evaluation_equivalents > 0.0) {
    const auto eq = static_cast<std::int64_t>(std::floor(b.max_evaluation_equivalents));
    n = n > 0 ? std::min(n, eq) : eq;
  }
  return n;
}

}  // namespace tb
