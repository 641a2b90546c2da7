#pragma once
// Explicit registration of the classic problems (called from the program's registration code, never
// by self-registering statics; see core/registry.hpp).

#include "core/registry.hpp"

namespace tb::classic {

/// Adds sphere, rosenbrock, rastrigin, ackley, griewank, schwefel, michalewicz, pressure_vessel,
/// spring and hs071 to `registry`. Throws std::logic_error if one of the names is already registered.
void register_problems(ProblemRegistry& registry);

}  // namespace tb::classic
