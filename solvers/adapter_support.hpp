#pragma once
// What the adapters around C and C++ optimisation libraries (NLopt, Ipopt, Ceres) share:
//
// - CallbackGuard: an exception must never cross a C library's stack frames, and the C++ wrappers
//   replace user exceptions with generic ones (NLopt's turns everything into "nlopt failure"). Every
//   library callback runs inside CallbackGuard::run, which keeps the first exception (a tb::StopRun from
//   the budget or an observer included) and tells the adapter to stop the library by its own means
//   (nlopt_force_stop, returning false to Ipopt, SOLVER_ABORT to Ceres). After the library returns, the
//   adapter calls rethrow_if_any(): the caller sees the original exception, unchanged, and a StopRun
//   becomes the run's stop reason in tb::solve().
// - LocalSolverOptions: the start point rule and the finite-difference scheme of every local adapter.

#include <exception>
#include <string>
#include <utility>

#include "core/problem.hpp"
#include "core/start_point.hpp"

namespace tb {

class OptionBinder;

class CallbackGuard {
 public:
  /// Runs f(); returns false (and keeps the exception, the first one only) if it threw, or if an
  /// exception was kept before (so a library that goes on calling after a stop request evaluates nothing).
  template <class F>
  bool run(F&& f) noexcept {
    if (error_) return false;
    try {
      std::forward<F>(f)();
      return true;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }
  bool caught() const { return static_cast<bool>(error_); }
  /// Rethrows the kept exception, if any, unchanged.
  void rethrow_if_any() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::exception_ptr error_;
};

/// Options every local adapter has (bound by the adapter's own options struct).
struct LocalSolverOptions {
  std::string start = "random";  ///< random | problem | center (core/start_point.hpp)
  std::string fd = "forward";    ///< finite differences for a model without derivatives: forward | central

  void bind(OptionBinder& b);
  FiniteDifferences finite_differences() const;
};

}  // namespace tb
