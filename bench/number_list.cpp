#include "bench/number_list.hpp"

#include <cstdlib>

#include "core/options.hpp"

namespace tb::cli {

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size()) {
      throw InputError(what + ": '" + item + "' is not a number (expected a comma-separated list)");
    }
    v.push_back(x);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return v;
}

}  // namespace tb::cli
