#include "solvers/adapter_support.hpp"

#include "core/options.hpp"

namespace tb {

void LocalSolverOptions::bind(OptionBinder& b) {
  bind_start_option(b, start);
  b.add_choice("fd", fd, {"forward", "central"},
               "finite differences when the problem has no derivatives (counted as evaluations): forward "
               "(n points per gradient) or central (2n)");
}

FiniteDifferences LocalSolverOptions::finite_differences() const { return parse_finite_differences(fd, "option 'fd'"); }

}  // namespace tb
