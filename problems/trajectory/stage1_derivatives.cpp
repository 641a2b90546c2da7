// Derivatives of the stage-1 problem with respect to the durations h, by forward-mode automatic
// differentiation with ceres::Jet through the templated spline code (spline_algorithms.hpp).
//
// One derivative pass:
//   1. evaluate() in double: every value of the Evaluation, bit for bit those of evaluate();
//   2. the TCH in Jets: knot times t_k = h_1 + ... + h_k, the collocation matrix A(h) (A2.2/A2.3 in
//      Jets), its solution c(h) by implicit differentiation, c' = A^{-1} (b' - A' c) with the double LU
//      of A (b' = 0: the right-hand side is the key points; the row scaling is value-only), and the
//      power basis (A5.6 + Taylor in Jets);
//   3. the metrics at their active grid points (detail::scan_active on the double spline), the exact
//      integral of a^2 in Jets, and for the epigraph form a(t_i) at every grid point in Jets.
// Jets carry kJetWidth = 17 directions; problems with more durations run the pass in blocks of 17.

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "problems/trajectory/spline_algorithms.hpp"
#include "problems/trajectory/stage1.hpp"
#include "problems/trajectory/stage1_detail.hpp"

namespace tb::traj {
namespace {

constexpr int kJetWidth = 17;
using Jet = ceres::Jet<double, kJetWidth>;

/// The TCH in Jets: breaks and power-basis coefficients, and the duration sum(h).
struct JetSpline {
  int degree = 0;
  std::vector<Jet> breaks, coeffs;
  Jet duration;
};

/// Solves A c = b for Jets by implicit differentiation: c = A0^{-1} b0 with the double LU of the value
/// part A0 (the same factorisation as the value path), and c' = A0^{-1} (b' - A' c) for every direction.
std::vector<Jet> solve_collocation_jet(int degree, const std::vector<Jet>& A, const std::vector<Jet>& rhs) {
  const auto nc = static_cast<Eigen::Index>(rhs.size());
  Eigen::MatrixXd A0(nc, nc);
  Eigen::VectorXd b0(nc);
  for (Eigen::Index r = 0; r < nc; ++r) {
    for (Eigen::Index c = 0; c < nc; ++c) A0(r, c) = A[static_cast<std::size_t>(r * nc + c)].a;
    b0(r) = rhs[static_cast<std::size_t>(r)].a;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A0);
  detail::check_collocation_condition(lu.rcond(), degree);
  const Eigen::VectorXd c0 = lu.solve(b0);
  Eigen::Matrix<double, Eigen::Dynamic, kJetWidth> R(nc, kJetWidth);
  for (Eigen::Index r = 0; r < nc; ++r) {
    Eigen::Matrix<double, 1, kJetWidth> row = rhs[static_cast<std::size_t>(r)].v.transpose();
    for (Eigen::Index c = 0; c < nc; ++c) {
      const Jet& a = A[static_cast<std::size_t>(r * nc + c)];
      if (a.a != 0.0 || !a.v.isZero()) row -= a.v.transpose() * c0(c);
    }
    R.row(r) = row;
  }
  const Eigen::Matrix<double, Eigen::Dynamic, kJetWidth> C = lu.solve(R);
  std::vector<Jet> coef(static_cast<std::size_t>(nc));
  for (Eigen::Index c = 0; c < nc; ++c) {
    coef[static_cast<std::size_t>(c)].a = c0(c);
    coef[static_cast<std::size_t>(c)].v = C.row(c).transpose();
  }
  return coef;
}

/// make_tch in Jets, with directions offset .. offset+16 seeded on h_offset .. h_offset+16.
JetSpline jet_tch(std::span<const double> h, std::size_t offset, const Stage1Settings& s) {
  const std::size_t n = h.size();
  std::vector<Jet> times(n + 1);
  times[0] = Jet(0.0);
  for (std::size_t k = 0; k < n; ++k) {
    Jet hk(h[k]);
    if (k >= offset && k < offset + kJetWidth) hk.v[static_cast<Eigen::Index>(k - offset)] = 1.0;
    times[k + 1] = times[k] + hk;  // the same sums as make_tch
  }
  const int p = s.degree;
  const std::vector<Jet> knots = detail::interpolation_knots<Jet>(p, times);
  std::vector<double> knot_values(knots.size()), time_values(times.size());
  for (std::size_t i = 0; i < knots.size(); ++i) knot_values[i] = knots[i].a;
  for (std::size_t i = 0; i < times.size(); ++i) time_values[i] = times[i].a;
  const std::vector<std::size_t> spans = detail::interpolation_spans(p, knot_values, time_values);
  std::vector<Jet> A, rhs;
  detail::collocation_system<Jet>(p, knots, s.key_points_m, EndConditions::clamped(p), spans, A, rhs);
  const std::vector<Jet> coef = solve_collocation_jet(p, A, rhs);
  JetSpline out;
  out.degree = p;
  detail::clamped_power_basis<Jet>(p, knots, coef, out.breaks, out.coeffs);
  out.duration = times[n];
  return out;
}

/// q, v, a of the Jet spline at an active point (a regular grid time, or the end t = sum(h)).
void jet_qva(const JetSpline& js, const detail::ActivePoint& pt, Jet& q, Jet& v, Jet& a) {
  if (pt.at_end) {
    detail::piece_qva<Jet, Jet>(js.degree, js.breaks, js.coeffs, pt.piece, js.duration, q, v, a);
  } else {
    detail::piece_qva<Jet, double>(js.degree, js.breaks, js.coeffs, pt.piece, pt.t, q, v, a);
  }
}

double sign_of(double x) { return x < 0.0 ? -1.0 : 1.0; }

/// Writes factor * jet.v into the duration columns offset .. offset+16 (< n_durations) of a row.
void put(std::span<double> row, std::size_t n_durations, std::size_t offset, const Jet& jet, double factor) {
  for (int w = 0; w < kJetWidth; ++w) {
    const std::size_t col = offset + static_cast<std::size_t>(w);
    if (col < n_durations) row[col] = factor * jet.v[w];
  }
}

}  // namespace

void Stage1Model::evaluate_with_derivatives(std::span<const double> x, tb::Evaluation& out, std::span<double> grad_f,
                                            std::span<double> jac_c) const {
  const std::optional<BSplineTrajectory> tr = evaluate_point(x, out);  // every value, exactly as evaluate()
  if (!tr || out.failed) return;
  const Stage1Settings& s = settings_;
  const std::size_t n = s.n_intervals();
  const std::size_t dim = epigraph() ? n + 1 : n;
  const std::size_t m = info_constraints();
  if (grad_f.size() != dim || jac_c.size() != m * dim) {
    throw std::invalid_argument("servo.stage1 evaluate_with_derivatives: outputs have " +
                                std::to_string(grad_f.size()) + " and " + std::to_string(jac_c.size()) +
                                " entries, expected " + std::to_string(dim) + " and " + std::to_string(m * dim));
  }
  std::fill(grad_f.begin(), grad_f.end(), 0.0);
  std::fill(jac_c.begin(), jac_c.end(), 0.0);
  const std::span<const double> h = x.first(n);
  auto row = [&](std::size_t i) { return jac_c.subspan(i * dim, dim); };

  // Active points from the double spline (the one evaluate() scanned).
  const PiecewisePolynomial& pp = tr->piecewise();
  const double D = tr->duration_s();
  const detail::ActiveSet fine = detail::scan_active(pp, make_grid(D, s.grid_step_s), false);
  const detail::ActiveSet paper = detail::scan_active(pp, make_grid(D, s.paper_step_s), true);
  const double factor_value = D / s.T_cycle_s;

  for (std::size_t offset = 0; offset < n; offset += kJetWidth) {
    const JetSpline js = jet_tch(h, offset, s);
    Jet q, v, a;
    // Objective (max form only; the epigraph objective is s).
    if (!epigraph()) {
      if (s.objective == "rms") {
        const Jet integral = detail::integral_a2<Jet>(js.degree, js.breaks, js.coeffs);
        const Jet f = integral.a > 0.0 ? sqrt(integral / js.duration) : Jet(0.0);
        put(grad_f, n, offset, f, 1.0);
      } else {
        const detail::ActivePoint& pt = s.objective == "paper" ? paper.abs_a : fine.abs_a;
        jet_qva(js, pt, q, v, a);
        put(grad_f, n, offset, a, sign_of(a.a));
      }
    }
    // c[0] = sum(h) - T_cycle.
    put(row(0), n, offset, js.duration, 1.0);
    // c[1] = max|q| / Pc - 1.
    jet_qva(js, fine.abs_q, q, v, a);
    put(row(1), n, offset, q, sign_of(q.a) / s.Pc_m);
    // c[2] = max(|max v|, |min v|) / Vc - 1: the branch std::max takes (the first on ties).
    const bool max_side = !(std::abs(fine.max_v.value) < std::abs(fine.min_v.value));
    jet_qva(js, max_side ? fine.max_v : fine.min_v, q, v, a);
    put(row(2), n, offset, v, sign_of(v.a) / s.Vc_ms);
    // c[3] = A1 max(max v, 0) / Qmax - 1 and c[4] = A2 max(-min v, 0) / Qmax - 1.
    if (!(fine.max_v.value < 0.0)) {
      jet_qva(js, fine.max_v, q, v, a);
      put(row(3), n, offset, v, s.A1_m2 / s.Qmax_m3s);
    }
    if (!(-fine.min_v.value < 0.0)) {
      jet_qva(js, fine.min_v, q, v, a);
      put(row(4), n, offset, v, -s.A2_m2 / s.Qmax_m3s);
    }
    // Epigraph rows: a(t_i) - s and -a(t_i) - s at t_i = g_i sum(h) / T_cycle.
    if (epigraph()) {
      const Jet factor = js.duration / s.T_cycle_s;
      for (std::size_t i = 0; i < epigraph_grid_.size(); ++i) {
        const double g = epigraph_grid_[i];
        const std::size_t piece = pp.find_piece(g * factor_value);
        detail::piece_qva<Jet, Jet>(js.degree, js.breaks, js.coeffs, piece, g * factor, q, v, a);
        put(row(5 + 2 * i), n, offset, a, 1.0);
        put(row(6 + 2 * i), n, offset, a, -1.0);
      }
    }
  }
  if (epigraph()) {
    grad_f[n] = 1.0;
    for (std::size_t i = 5; i < m; ++i) row(i)[n] = -1.0;
  }
}

}  // namespace tb::traj
