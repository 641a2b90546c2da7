#pragma once
// Robustness of tuned gains (docs/stage2.md, section "Robustness"): scores over sets of plant
// variations (problems/stage2/plant_variations.hpp), and the robust stage-2 problem
// `servo.stage2:objective=mean|worst` that tunes on one set and is scored on a disjoint one.

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/problem_model.hpp"
#include "problems/stage2/plant_variations.hpp"
#include "problems/stage2/stage2.hpp"

namespace tb::stage2 {

/// The outcome of the gains on one plant of a set.
struct PlantScore {
  PlantVariation variation;
  double f_m = 0.0;          ///< stage-2 objective on this plant (stage2_objective) [m]
  double rms_error_m = 0.0;  ///< RMS error over the samples simulated [m]
  double max_error_m = 0.0;  ///< max |e| over the samples simulated [m]
  bool diverged = false;     ///< the run left the physical range (then f_m counts the rest as L)
  bool failed = false;       ///< the settings could not be simulated (f_m is NaN)
  bool unresolved = false;   ///< the simulation missed its accuracy targets (servo::SimResult::unresolved)
  double survived_s = 0.0;   ///< time simulated before a divergence (T when none) [s]
};

/// Scores of one gain set over a set of plants. Mean and worst are over f_m, the stage-2 objective, so
/// a diverging plant counts with its penalty (docs/stage2.md), not with the RMS of the part it ran.
struct RobustnessScore {
  std::vector<PlantScore> plants;
  double nominal_m = std::numeric_limits<double>::quiet_NaN();  ///< f_m on the unvaried plant, if in the set [m]
  double mean_m = 0.0;                                          ///< mean of f_m [m]
  double worst_m = 0.0;                                         ///< largest f_m [m]
  std::size_t worst_index = 0;
  int diverged = 0;  ///< plants whose run diverged
  int failed = 0;    ///< plants that could not be simulated (their f_m is NaN: mean and worst are NaN)
  int unresolved = 0;  ///< plants whose simulation missed its accuracy targets
};

/// The gains on every plant vary(cfg.plant, v) of `set`, the controller keeping cfg.controller, the
/// reference and sensor errors of `reference`.
RobustnessScore score_gains(const servo::ServoConfig& cfg, const servo::Gains& gains,
                            const servo::SampledReference& reference, const servo::SimOptions& sim,
                            const std::vector<PlantVariation>& set);
/// score_gains() of many gain sets, plant by plant with the gain sets in SIMD lanes
/// (servo::simulate_batch): entry i equals score_gains() of gains[i] bit for bit.
std::vector<RobustnessScore> score_gains(const servo::ServoConfig& cfg, std::span<const servo::Gains> gains,
                                         const servo::SampledReference& reference, const servo::SimOptions& sim,
                                         const std::vector<PlantVariation>& set);
/// The held-out final metrics (heldout_metric_names()) of n points (xs row-major, n x 3).
std::vector<std::vector<double>> heldout_metrics_batch(const Stage2Options& o, std::span<const double> xs,
                                                       const servo::SampledReference& reference);

/// Final-metric names of the held-out score, and their values for a score.
const std::vector<std::string>& heldout_metric_names();
std::vector<double> heldout_metrics(const RobustnessScore& s);

/// servo.stage2 with objective = mean | worst: f is the mean (or the largest) stage-2 objective over the
/// tuning set, c[0] the largest stability violation over it; every plant is simulated (with SIMD lanes
/// in a batch). Derivatives: the mean of the plants' gradients, or the gradient of the plant attaining
/// the worst value (its first on ties). No residual form (f is not a sum of squares), so least-squares
/// solvers do not apply. The answer is scored on the held-out set (final metrics heldout_*).
class RobustStage2Model {
 public:
  RobustStage2Model(Stage2Options options, std::shared_ptr<const traj::Trajectory> reference, std::string name);
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  void evaluate_batch(std::span<const double> xs, std::span<Evaluation> outs) const;
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> grad_f,
                                 std::span<double> jac_c) const;
  std::vector<double> final_metrics(std::span<const double> x) const;
  std::vector<std::vector<double>> final_metrics_batch(std::span<const double> xs) const;
  const std::vector<PlantVariation>& tuning_set() const { return tuning_; }

 private:
  /// out from the per-plant results (plants in tuning-set order).
  void combine(const std::vector<servo::SimResult>& runs, Evaluation& out, std::size_t* worst) const;

  Stage2Options options_;
  std::shared_ptr<const traj::Trajectory> reference_;
  std::shared_ptr<const servo::SampledReference> samples_;
  std::vector<PlantVariation> tuning_;
  std::vector<servo::PlantParams> plants_;
  ProblemInfo info_;
};
static_assert(ProblemModel<RobustStage2Model>);
static_assert(HasDerivatives<RobustStage2Model>);
static_assert(HasBatch<RobustStage2Model>);
static_assert(HasFinalMetrics<RobustStage2Model>);
static_assert(HasFinalMetricsBatch<RobustStage2Model>);

}  // namespace tb::stage2
