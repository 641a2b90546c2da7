#pragma once
// Classic unconstrained test functions with box bounds: sphere, rosenbrock, rastrigin, ackley,
// griewank, schwefel, michalewicz. Each has an options struct (only `dim`), a model class that
// satisfies tb::ProblemModel and the exact analytic gradient.
//
// Domains are those of the Virtual Library of Simulation Experiments (Surjanovic & Bingham 2013,
// https://www.sfu.ca/~ssurjano/optimization.html), which follow the functions' original papers and
// the usage of Jamil & Yang (2013), "A literature survey of benchmark functions for global
// optimisation problems", Int. J. Math. Modelling Numer. Optimisation 4(2):150-194. Formulas,
// alternatives and the precision of every known optimum: docs/classic-problems.md.
//
// Notation: x has d = dim entries x_1..x_d (x[0]..x[d-1] in code); i is 1-based where it appears in
// a formula. None of these problems is shifted or rotated: the minimiser is at a "nice" point (the
// origin for four of them), which a solver biased toward the centre of the box finds easily.

#include <span>
#include <string>

#include "core/options.hpp"
#include "core/problem_model.hpp"

namespace tb::classic {

/// Largest `dim` of the test functions (the size of the CEC 2013 large-scale suite), so that a mistyped
/// dim=1000000000 is an error naming the range instead of an 8 GB allocation.
inline constexpr int kMaxDim = 1000;

// ---------------------------------------------------------------------------------------------
/// Options of sphere.
struct SphereOptions {
  int dim = 10;  ///< number of variables d (>= 1)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 1, .max = kMaxDim}); }
  /// Throws InputError naming the bad field.
  void validate() const;
};

/// Sphere (De Jong 1975, F1): f(x) = sum_i x_i^2 on [-5.12, 5.12]^d.
/// Minimum f = 0 at x = 0 (exact). Residual form r_i = x_i (|r|^2 = f), Jacobian the identity.
class Sphere {
 public:
  explicit Sphere(SphereOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// g_i = 2 x_i.
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  /// The objective alone (what evaluate() stores in out.f).
  /// evaluate() and r (d entries), with the Jacobian when jac_r is non-empty.
  void evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                          std::span<double> jac_r) const;
  double value(std::span<const double> x) const;
  const SphereOptions& options() const { return options_; }

 private:
  SphereOptions options_;
  ProblemInfo info_;
};

// ---------------------------------------------------------------------------------------------
/// Options of rosenbrock.
struct RosenbrockOptions {
  int dim = 10;  ///< number of variables d (>= 2)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 2, .max = kMaxDim}); }
  void validate() const;
};

/// Rosenbrock (1960), the chained form of De Jong's F2:
///   f(x) = sum_{i=1}^{d-1} [100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2]   on [-5, 10]^d.
/// Minimum f = 0 at x = (1, ..., 1) (exact). Residual form, 2(d-1) residuals:
///   r_{2i} = 10 (x_{i+1} - x_i^2),  r_{2i+1} = 1 - x_i   (i = 0..d-2, 0-based), so |r|^2 = f.
/// Start point x0 = (-1.2, 1, -1.2, 1, ...), the standard start of the extended Rosenbrock function
/// (More, Garbow & Hillstrom 1981, ACM TOMS 7(1):17-41, problem 21).
class Rosenbrock {
 public:
  explicit Rosenbrock(RosenbrockOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  /// evaluate() and r (2(d-1) entries), with the Jacobian when jac_r is non-empty.
  void evaluate_residuals(std::span<const double> x, Evaluation& out, std::span<double> r,
                          std::span<double> jac_r) const;
  double value(std::span<const double> x) const;
  const RosenbrockOptions& options() const { return options_; }

 private:
  RosenbrockOptions options_;
  ProblemInfo info_;
};

// ---------------------------------------------------------------------------------------------
/// Options of rastrigin.
struct RastriginOptions {
  int dim = 10;  ///< number of variables d (>= 1)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 1, .max = kMaxDim}); }
  void validate() const;
};

/// Rastrigin (1974; generalised to d variables by Muehlenbein et al. 1991):
///   f(x) = 10 d + sum_i [x_i^2 - 10 cos(2 pi x_i)]   on [-5.12, 5.12]^d,
/// evaluated as sum_i [x_i^2 + 20 sin^2(pi x_i)] (the same function, without the cancellation of
/// 10 d against the cosines near the optimum). Minimum f = 0 at x = 0 (exact).
class Rastrigin {
 public:
  explicit Rastrigin(RastriginOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// g_i = 2 x_i + 20 pi sin(2 pi x_i).
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  double value(std::span<const double> x) const;
  const RastriginOptions& options() const { return options_; }

 private:
  RastriginOptions options_;
  ProblemInfo info_;
};

// ---------------------------------------------------------------------------------------------
/// Options of ackley.
struct AckleyOptions {
  int dim = 10;  ///< number of variables d (>= 1)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 1, .max = kMaxDim}); }
  void validate() const;
};

/// Ackley (1987), with a = 20, b = 0.2, c = 2 pi:
///   f(x) = -a exp(-b sqrt(mean_i x_i^2)) - exp(mean_i cos(c x_i)) + a + e   on [-32.768, 32.768]^d,
/// evaluated as -a expm1(-b r) - e expm1(mean_i cos(c x_i) - 1), which is exactly 0 at the origin.
/// Minimum f = 0 at x = 0 (exact).
class Ackley {
 public:
  static constexpr double kA = 20.0;
  static constexpr double kB = 0.2;

  explicit Ackley(AckleyOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// Exact gradient for x != 0. At x = 0 the first term has a cone point (near 0 it is
  /// -a + a b |x| / sqrt(d)), so f is not differentiable there; the gradient returned is 0, which is a
  /// subgradient (the second term is smooth with zero gradient at 0).
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  double value(std::span<const double> x) const;
  const AckleyOptions& options() const { return options_; }

 private:
  AckleyOptions options_;
  ProblemInfo info_;
};

// ---------------------------------------------------------------------------------------------
/// Options of griewank.
struct GriewankOptions {
  int dim = 10;  ///< number of variables d (>= 1)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 1, .max = kMaxDim}); }
  void validate() const;
};

/// Griewank (1981): f(x) = 1 + sum_i x_i^2 / 4000 - prod_i cos(x_i / sqrt(i))   on [-600, 600]^d.
/// Minimum f = 0 at x = 0 (exact).
class Griewank {
 public:
  explicit Griewank(GriewankOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// g_i = x_i / 2000 + sin(x_i / sqrt(i)) / sqrt(i) * prod_{j != i} cos(x_j / sqrt(j)).
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  double value(std::span<const double> x) const;
  const GriewankOptions& options() const { return options_; }

 private:
  GriewankOptions options_;
  ProblemInfo info_;
};

// ---------------------------------------------------------------------------------------------
/// Options of schwefel.
struct SchwefelOptions {
  int dim = 10;  ///< number of variables d (>= 1)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 1, .max = kMaxDim}); }
  void validate() const;
};

/// Schwefel (1981, problem 2.26) in the shifted-to-zero form of Surjanovic & Bingham:
///   f(x) = C d - sum_i x_i sin(sqrt|x_i|)   on [-500, 500]^d,
/// with C = max_{t in [-500,500]} t sin(sqrt|t|) = 418.98288727243370... (attained at
/// t* = 420.96874635998202...), i.e. the literature's 418.9829 carried to full double precision.
/// With the 4-decimal constant the minimum would be 1.2728e-5 d instead of 0, and a target such as
/// f* + 1e-8 would be unreachable. Known optimum 0 at x = (t*, ..., t*); in double arithmetic
/// |f(x*)| <= about 1e-13 d.
class Schwefel {
 public:
  /// max of t sin(sqrt|t|) over [-500, 500] (computed with 40-digit arithmetic; see the docs).
  static constexpr double kC = 418.98288727243370627;
  /// argmax of t sin(sqrt|t|) over [-500, 500]: the root of sin(s) + s cos(s) / 2 with s = sqrt(t).
  static constexpr double kArgmax = 420.96874635998202731;

  explicit Schwefel(SchwefelOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// g_i = -(sin(s_i) + s_i cos(s_i) / 2), s_i = sqrt|x_i| (continuous, and 0 at x_i = 0).
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  double value(std::span<const double> x) const;
  const SchwefelOptions& options() const { return options_; }

 private:
  SchwefelOptions options_;
  ProblemInfo info_;
};

// ---------------------------------------------------------------------------------------------
/// Options of michalewicz. The steepness m is fixed at the recommended m = 10.
struct MichalewiczOptions {
  int dim = 10;  ///< number of variables d (>= 1)
  void bind(OptionBinder& b) { b.add("dim", dim, "number of variables", {.min = 1, .max = kMaxDim}); }
  void validate() const;
};

/// Michalewicz (1996), m = 10: f(x) = -sum_i sin(x_i) sin^{2m}(i x_i^2 / pi)   on [0, pi]^d.
/// Known optimum only for the published dimensions d = 2, 5, 10 (published -1.8013, -4.687658,
/// -9.66015; stored with full precision, see the docs); for any other d known_optimum is empty.
class Michalewicz {
 public:
  static constexpr int kM = 10;

  explicit Michalewicz(MichalewiczOptions options = {});
  ProblemInfo info() const { return info_; }
  void evaluate(std::span<const double> x, Evaluation& out) const;
  /// g_i = -[cos(x_i) S^{2m} + sin(x_i) 2m S^{2m-1} cos(theta) 2 i x_i / pi], theta = i x_i^2 / pi,
  /// S = sin(theta).
  /// evaluate() and the exact gradient g (no constraints: jac_c is empty).
  void evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                 std::span<double> jac_c) const;
  double value(std::span<const double> x) const;
  const MichalewiczOptions& options() const { return options_; }

 private:
  MichalewiczOptions options_;
  ProblemInfo info_;
};

static_assert(ProblemModel<Sphere> && HasDerivatives<Sphere> && HasResiduals<Sphere>);
static_assert(ProblemModel<Rosenbrock> && HasDerivatives<Rosenbrock> && HasResiduals<Rosenbrock>);
static_assert(ProblemModel<Rastrigin> && HasDerivatives<Rastrigin>);
static_assert(ProblemModel<Ackley> && HasDerivatives<Ackley>);
static_assert(ProblemModel<Griewank> && HasDerivatives<Griewank>);
static_assert(ProblemModel<Schwefel> && HasDerivatives<Schwefel>);
static_assert(ProblemModel<Michalewicz> && HasDerivatives<Michalewicz>);

}  // namespace tb::classic
