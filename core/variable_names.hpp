#pragma once
// The name of a problem's variable for people and tables: ProblemInfo::variable_names[i], or "x<i>" when
// the problem names none (`tunebench evaluate`'s messages and JSON, the run store's x.<name> columns).

#include <cstddef>
#include <string>

#include "core/problem_model.hpp"

namespace tb {

std::string variable_name(const ProblemInfo& info, std::size_t i);

}  // namespace tb
