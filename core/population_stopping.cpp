#include "core/population_stopping.hpp"

#include <cmath>
#include <limits>

#include "core/options.hpp"
#include "core/problem.hpp"

namespace tb {

void PopulationStopping::bind(OptionBinder& b) {
  b.add("max_generations", max_generations, "generation limit (0 = none)", {.min = 0});
  b.add("cv_tol", cv_tol, "stop when std/|mean| of the population's objective values is below this (0 = off)",
        {.min = 0.0});
  b.add("cv_floor", cv_floor, "absolute floor on |mean| in the coefficient of variation", {.min = 0.0});
  b.add("move_tol", move_tol,
        "stop when the best point moves less than this (normalised space) for move_window generations (0 = off)",
        {.min = 0.0});
  b.add("move_window", move_window, "generations over which move_tol must hold", {.min = 1});
}

void PopulationStopping::validate() const {
  if (max_generations < 0) throw InputError("population stopping: max_generations must be >= 0");
  if (!(cv_tol >= 0.0) || !(cv_floor >= 0.0) || !(move_tol >= 0.0)) {
    throw InputError("population stopping: cv_tol, cv_floor and move_tol must be >= 0");
  }
  if (move_window < 1) throw InputError("population stopping: move_window must be >= 1");
}

double coefficient_of_variation(std::span<const double> values, double floor) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  if (n < 2) return std::numeric_limits<double>::infinity();
  const double mean = sum / static_cast<double>(n);
  double ss = 0.0;
  for (const double v : values) {
    if (std::isfinite(v)) ss += (v - mean) * (v - mean);
  }
  const double sd = std::sqrt(ss / static_cast<double>(n));  // population standard deviation
  const double denom = std::max(std::abs(mean), floor);
  if (denom == 0.0) return sd == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return sd / denom;
}

std::optional<StopReason> PopulationMonitor::after_generation(std::span<const double> values,
                                                              std::span<const double> best_normalised) {
  ++generations_;
  last_cv_ = coefficient_of_variation(values, rules_.cv_floor);
  if (!previous_best_.empty()) {
    double d2 = 0.0;
    for (std::size_t i = 0; i < best_normalised.size(); ++i) {
      d2 += (best_normalised[i] - previous_best_[i]) * (best_normalised[i] - previous_best_[i]);
    }
    last_move_ = std::sqrt(d2);
    still_ = last_move_ < rules_.move_tol ? still_ + 1 : 0;
  } else {
    last_move_ = std::numeric_limits<double>::infinity();
  }
  previous_best_.assign(best_normalised.begin(), best_normalised.end());
  if (log_) log_->record_generation(last_cv_, last_move_);

  if (rules_.cv_tol > 0.0 && last_cv_ < rules_.cv_tol) return StopReason::population_cv;
  if (rules_.move_tol > 0.0 && still_ >= rules_.move_window) return StopReason::best_stagnation;
  if (rules_.max_generations > 0 && generations_ >= rules_.max_generations) return StopReason::max_generations;
  return std::nullopt;
}

}  // namespace tb
