#include "problems/servo/sim_report.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <stdexcept>

#include "core/input_text.hpp"
#include "core/options.hpp"

namespace tb::servo {
namespace {

// A finite number as JSON, anything else as null (so no NaN can reach the output).
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Every bound option of a struct as a JSON object, typed from the binder's description.
template <class Params>
nlohmann::json options_json(Params p, const char* context) {
  tb::OptionBinder b(context);
  p.bind(b);
  nlohmann::json j = nlohmann::json::object();
  for (const auto& d : b.describe()) {
    if (d.type.rfind("real", 0) == 0 || d.type.rfind("integer", 0) == 0) {
      j[d.key] = num(tb::parse_real_or_throw(d.value, d.key));  // locale-free, as every number we read
    } else if (d.type == "bool") {
      j[d.key] = d.value == "true";
    } else {
      j[d.key] = d.value;
    }
  }
  return j;
}

void put(std::ostream& os, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  os.write(buf, res.ptr - buf);
}

}  // namespace

nlohmann::json settings_json(const SimResult& r) {
  nlohmann::json s;
  s["plant"] = options_json(r.plant, "plant");
  s["controller"] = options_json(r.controller, "controller");
  s["gains"] = options_json(r.gains, "gains");
  s["sim"] = options_json(r.options, "sim");
  s["trajectory"] = {{"name", r.trajectory_name}, {"duration_s", num(r.duration_s)}};
  return s;
}

nlohmann::json to_json(const SimResult& r) {
  nlohmann::json j;
  j["max_error_m"] = num(r.max_error_m);
  j["rms_error_m"] = num(r.rms_error_m);
  j["rms_u_V"] = num(r.rms_u_V);
  j["max_abs_u_V"] = num(r.max_abs_u_V);
  j["max_flow_chamber1_m3s"] = num(r.max_flow_chamber1_m3s);
  j["max_flow_chamber2_m3s"] = num(r.max_flow_chamber2_m3s);
  j["p1_min_Pa"] = num(r.p1_min_Pa);
  j["p1_max_Pa"] = num(r.p1_max_Pa);
  j["p2_min_Pa"] = num(r.p2_min_Pa);
  j["p2_max_Pa"] = num(r.p2_max_Pa);
  j["failed"] = r.failed;
  j["diverged"] = r.diverged;
  j["failure_reason"] = r.failure_reason;
  j["failure_time_s"] = r.failure_time_s ? num(*r.failure_time_s) : nlohmann::json(nullptr);
  j["sim_seconds"] = num(r.sim_seconds);
  j["samples_planned"] = r.samples_planned;
  j["samples_done"] = r.samples_done;
  j["integration"] = {{"substeps_per_period", r.substeps},
                      {"step_s", num(r.step_s)},
                      {"runs", r.runs},
                      {"substeps_total", r.substeps_total},
                      {"stressed_periods", r.stressed_periods},
                      {"refinement_change", num(r.refinement_change)},
                      {"failure_time_change_s", num(r.failure_time_change_s)},
                      {"loop_mode_modulus", num(r.loop_mode_modulus)},
                      {"margin_p_Pa", num(r.margin_p_Pa)},
                      {"margin_y_m", num(r.margin_y_m)},
                      {"earliest_failure_s", r.earliest_failure_s ? num(*r.earliest_failure_s) : nlohmann::json(nullptr)},
                      {"unresolved", r.unresolved}};
  j["settings"] = settings_json(r);
  return j;
}

void write_csv(std::ostream& os, const SimResult& r) {
  const auto& s = r.series;
  if (s.size() == 0 && r.samples_done > 0) {
    throw std::invalid_argument("write_csv: the result has no recorded series (set SimOptions::record_series)");
  }
  os << "t_s,y_d_m,y_m,e_m,u_V,p1_Pa,p2_Pa\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    put(os, s.t_s[i]);
    os << ',';
    put(os, s.y_d_m[i]);
    os << ',';
    put(os, s.y_m[i]);
    os << ',';
    put(os, s.e_m[i]);
    os << ',';
    put(os, s.u_V[i]);
    os << ',';
    put(os, s.p1_Pa[i]);
    os << ',';
    put(os, s.p2_Pa[i]);
    os << '\n';
  }
}

}  // namespace tb::servo
