#pragma once
// Internal: how well damped the closed loop is, from its one-period map linearized at a state.
//
// The map takes (y, v, p1, p2, xv, v_{k-1}) at t_k to the same at t_{k+1}: the controller's command
// at t_k (a_hat from v_k and v_{k-1}) held over the period, the plant integrated with fine ROS4
// substeps. Its Jacobian comes from forward-mode AD (ceres::Jet<double, 6>) through the same plant,
// controller and step code as the simulation; its eigenvalues z are the closed loop's modes per period.
// The error control (servo::simulate) uses the modulus of the least-damped mode that oscillates faster
// than 0.2 rad per period (200 rad/s at Ts = 1 ms): where it decays by less than a few percent per
// period, one ROS4 step per period damps the loop's own oscillation noticeably (docs/servo-model.md,
// section 4), and the error estimate cannot see it because the oscillation is small.

#include "problems/servo/controller.hpp"
#include "problems/servo/plant_kernel.hpp"
#include "problems/trajectory/trajectory.hpp"

namespace tb::servo::detail {

/// Largest |z| over the modes of the one-period map with |arg z| >= 0.2 (0 when there are none).
double oscillatory_mode_modulus(const Kernel& kernel, const ControllerParams& ctrl, const GainSet<double>& gains,
                                const X<double>& state, double v_prev_ms, const traj::RefSample& ref);

}  // namespace tb::servo::detail
