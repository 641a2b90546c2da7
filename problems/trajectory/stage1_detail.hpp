#pragma once
// Internals shared by stage1.cpp (values) and stage1_derivatives.cpp (derivatives): the Gauss rule,
// the exact integral of a^2 templated on the scalar type, and the scan that finds the grid point at
// which each max-type metric is attained (the "active" point whose derivative is returned).

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "problems/trajectory/bspline.hpp"
#include "problems/trajectory/grid.hpp"
#include "problems/trajectory/spline_algorithms.hpp"

namespace tb::traj::detail {

/// Gauss-Legendre nodes and weights on [-1, 1].
struct GaussRule {
  std::vector<double> x, w;
};
/// The n-point rule, n = 1..kMaxSplineDegree+1 (computed once).
const GaussRule& gauss(int n);

/// Exact integral of a(t)^2 over a power-basis spline of degree P: a has degree P-2 per piece, a^2
/// degree 2P-4, and Gauss-Legendre with P-1 nodes is exact up to degree 2P-3.
template <class T>
T integral_a2(int P, std::span<const T> breaks, std::span<const T> coeffs) {
  if (P < 2) return T(0.0);
  const GaussRule& g = gauss(P - 1);
  T total = T(0.0);
  std::array<T, kMaxSplineDegree + 1> ca{};
  const std::size_t n_pieces = breaks.size() - 1;
  for (std::size_t j = 0; j < n_pieces; ++j) {
    const T* c = coeffs.data() + j * static_cast<std::size_t>(P + 1);
    for (int r = 0; r + 1 < P; ++r) ca[static_cast<std::size_t>(r)] = static_cast<double>((r + 1) * (r + 2)) * c[r + 2];
    const T h = breaks[j + 1] - breaks[j];
    T acc = T(0.0);
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const T s = 0.5 * h * (g.x[i] + 1.0);
      T a = ca[static_cast<std::size_t>(P - 2)];
      for (int r = P - 3; r >= 0; --r) a = a * s + ca[static_cast<std::size_t>(r)];
      acc += g.w[i] * a * a;
    }
    total += 0.5 * h * acc;
  }
  return total;
}

/// The grid points of piece j in a scan of the grid piece by piece: the regular points k * step with k
/// in [k_begin, returned end), i.e. those before the piece's right break; the last piece takes every
/// remaining regular point (and the end point, when the grid has one). The value scan and scan_active
/// both use it, so they assign every grid point to the same piece.
inline std::size_t piece_grid_end(const PiecewisePolynomial& pp, const UniformGrid& grid, std::size_t j,
                                  std::size_t k_begin) {
  if (j + 1 == pp.n_pieces()) return grid.n_regular;
  const double t1 = pp.breaks[j + 1];
  std::size_t k_end = k_begin;
  while (k_end < grid.n_regular && static_cast<double>(k_end) * grid.step_s < t1) ++k_end;
  return k_end;
}

/// A grid point at which a metric is attained: its piece, its time (a regular grid point k * step),
/// or the end of the trajectory (at_end: t = duration, which depends on h).
struct ActivePoint {
  std::size_t piece = 0;
  double t = 0.0;
  bool at_end = false;
  double value = -std::numeric_limits<double>::infinity();  ///< the metric's value there
};

/// The active points of the max-type metrics on one grid.
struct ActiveSet {
  ActivePoint abs_a;  ///< argmax |a|
  ActivePoint abs_q;  ///< argmax |q|
  ActivePoint max_v;  ///< argmax v
  ActivePoint min_v;  ///< argmin v (value = the minimum)
};

/// Scans the grid exactly as the value scan assigns grid points to pieces (points k * step < break
/// j+1 belong to piece j; the last piece takes the rest and the end point) and returns the first grid
/// point (in time order) attaining each extreme. only_a: the paper grid (|a| alone).
ActiveSet scan_active(const PiecewisePolynomial& pp, const UniformGrid& grid, bool only_a);

}  // namespace tb::traj::detail
