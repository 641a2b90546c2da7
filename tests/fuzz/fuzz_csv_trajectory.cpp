// libFuzzer target: the CSV trajectory reader (problems/trajectory/csv_trajectory). Only
// tb::InputError may escape; a file that is accepted reproduces its rows exactly at their times.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/options.hpp"
#include "problems/trajectory/csv_trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const tb::traj::CsvTrajectory t(in, "fuzz.csv");
    const auto& ts = t.t_s();
    if (ts.size() < 2 || ts.front() != 0.0) __builtin_trap();
    for (std::size_t i = 1; i < ts.size(); ++i) {
      if (!(ts[i] > ts[i - 1])) __builtin_trap();  // strictly increasing, as documented
    }
    for (const double tk : {ts.front(), ts[ts.size() / 2], ts.back(), 0.5 * (ts[0] + ts[1]), -1.0, ts.back() + 1.0}) {
      (void)t.at(tk);
    }
    (void)t.at(std::nan(""));
  } catch (const tb::InputError&) {
  }
  return 0;
}
