#include "problems/classic/pressure_vessel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/options.hpp"

namespace tb::classic {
namespace {

constexpr double kPi = std::numbers::pi;

// Continuous optimum: L at its bound 200, g1, g2, g3 active, R the root of
// pi R^2 200 + 4/3 pi R^3 = 1296000 (40-digit arithmetic; tests/classic re-derives it).
constexpr double kContR = 40.319618724098718779;
constexpr double kContOptimum = 5885.3327736164582807;

// Discrete optimum: Ts = 13 steps, Th = 7 steps, R = Ts / 0.0193 (g1 active), L from g3 active.
constexpr double kDiscR = 42.098445595854922280;
constexpr double kDiscL = 176.63659584243938403;
constexpr double kDiscOptimum = 6059.7143350484354450;

}  // namespace

PressureVessel::PressureVessel(PressureVesselOptions options) : options_(options) {
  options_.validate();
  info_.name = canonical_spec("pressure_vessel", options_);
  info_.lower = {0.0625, 0.0625, 10.0, 10.0};
  info_.upper = {6.1875, 6.1875, 200.0, 200.0};
  info_.variable_names = {"Ts_in", "Th_in", "R_in", "L_in"};
  info_.n_eq = 0;
  info_.n_ineq = 4;
  info_.metric_names = {"shell_thickness_used_in", "head_thickness_used_in", "volume_in3"};
  info_.feasibility_tol = 1e-6;  // on the scaled constraints (see header)
  if (options_.discrete) {
    info_.known_optimum = kDiscOptimum;
    info_.known_minimizer = {13 * kThicknessStep_in, 7 * kThicknessStep_in, kDiscR, kDiscL};
  } else {
    info_.known_optimum = kContOptimum;
    // Written as the same products evaluate() forms, so that g1 and g2 are exactly 0 there.
    info_.known_minimizer = {0.0193 * kContR, 0.00954 * kContR, kContR, 200.0};
  }
}

double PressureVessel::thickness_used(double t_in) const {
  if (!options_.discrete) return t_in;
  // Round up to the next step; within 1e-9 of a step (relative to the step) counts as on it.
  const double steps = std::ceil(t_in / kThicknessStep_in - 1e-9);
  return steps * kThicknessStep_in;
}

double PressureVessel::cost(double ts, double th, double r, double l) {
  return 0.6224 * ts * r * l + 1.7781 * th * r * r + 3.1661 * ts * ts * l + 19.84 * ts * ts * r;
}

void PressureVessel::evaluate(std::span<const double> x, Evaluation& out) const {
  if (x.size() != 4) {
    throw std::invalid_argument(info_.name + ": x has " + std::to_string(x.size()) + " entries, expected 4");
  }
  const double ts = thickness_used(x[0]);
  const double th = thickness_used(x[1]);
  const double r = x[2];
  const double l = x[3];
  const double volume = kPi * r * r * l + 4.0 / 3.0 * kPi * r * r * r;
  out.f = cost(ts, th, r, l);
  out.c.resize(4);
  out.c[0] = -ts + 0.0193 * r;
  out.c[1] = -th + 0.00954 * r;
  out.c[2] = (kRequiredVolume_in3 - volume) / kRequiredVolume_in3;
  out.c[3] = (l - kMaxLength_in) / kMaxLength_in;
  out.metrics = {ts, th, volume};
  out.failed = false;
  out.failure_reason.clear();
}

}  // namespace tb::classic

namespace tb::classic {

void PressureVessel::evaluate_with_derivatives(std::span<const double> x, Evaluation& out, std::span<double> g,
                                               std::span<double> J) const {
  evaluate(x, out);
  if (g.size() != 4 || J.size() != 16) {
    throw std::invalid_argument(info_.name + ": derivative outputs have the wrong size");
  }
  const double dts = options_.discrete ? 0.0 : 1.0;  // d(thickness used)/dx (see the header)
  const double ts = thickness_used(x[0]), th = thickness_used(x[1]), r = x[2], l = x[3];
  g[0] = (0.6224 * r * l + 2.0 * 3.1661 * ts * l + 2.0 * 19.84 * ts * r) * dts;
  g[1] = 1.7781 * r * r * dts;
  g[2] = 0.6224 * ts * l + 2.0 * 1.7781 * th * r + 19.84 * ts * ts;
  g[3] = 0.6224 * ts * r + 3.1661 * ts * ts;
  std::fill(J.begin(), J.end(), 0.0);
  J[0 * 4 + 0] = -dts;
  J[0 * 4 + 2] = 0.0193;
  J[1 * 4 + 1] = -dts;
  J[1 * 4 + 2] = 0.00954;
  J[2 * 4 + 2] = -(2.0 * kPi * r * l + 4.0 * kPi * r * r) / kRequiredVolume_in3;
  J[2 * 4 + 3] = -kPi * r * r / kRequiredVolume_in3;
  J[3 * 4 + 3] = 1.0 / kMaxLength_in;
}

}  // namespace tb::classic
