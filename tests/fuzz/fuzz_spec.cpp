// libFuzzer target: the spec parser (core/options parse_spec) and OptionBinder::apply on the real
// options of Firefly, stage 1, stage 2 and the test functions, through the registries where building
// is cheap. Only tb::InputError may escape; a spec that is accepted must round-trip: its canonical spec
// parses back to the same canonical spec, and every number the user gave reads back from the
// canonical spec as the same double (the canonical spec identifies the configuration and seeds runs).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/input_text.hpp"
#include "core/options.hpp"
#include "core/registry.hpp"
#include "problems/classic/registration.hpp"
#include "problems/stage2/stage2.hpp"
#include "problems/trajectory/stage1.hpp"
#include "solvers/firefly/firefly.hpp"

namespace {

template <class Options>
void apply_and_round_trip(const char* name, const tb::Spec& spec) {
  Options o;
  tb::OptionBinder b(name);
  o.bind(b);
  try {
    b.apply(spec.options);
    o.validate();
  } catch (const tb::InputError&) {
    return;
  }
  const std::string canonical = tb::canonical_spec(name, o);
  const tb::Spec again = tb::parse_spec(canonical);  // must not throw
  Options o2;
  tb::OptionBinder b2(name);
  o2.bind(b2);
  b2.apply(again.options);  // must not throw: the canonical spec is valid by construction
  if (tb::canonical_spec(name, o2) != canonical) __builtin_trap();
  for (const auto& [key, value] : spec.options) {
    double given = 0.0, kept = 0.0;
    if (tb::parse_number(value, given) != tb::NumberParse::ok) continue;
    for (const auto& [k, v] : again.options) {
      if (k == key && tb::parse_number(v, kept) == tb::NumberParse::ok && kept != given) {
        __builtin_trap();  // the canonical text lost precision
      }
    }
  }
}

const tb::ProblemRegistry& classic_problems() {
  static const tb::ProblemRegistry* r = [] {
    auto* reg = new tb::ProblemRegistry("problem");
    tb::classic::register_problems(*reg);
    return reg;
  }();
  return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tb::Spec spec;
  try {
    spec = tb::parse_spec(text);
  } catch (const tb::InputError&) {
    return 0;
  }
  apply_and_round_trip<tb::FireflyOptions>("firefly", spec);
  apply_and_round_trip<tb::traj::Stage1Settings>("servo.stage1", spec);
  apply_and_round_trip<tb::stage2::Stage2Options>("servo.stage2", spec);
  try {
    (void)classic_problems().make(std::string(text));  // every classic problem is cheap to build
  } catch (const tb::InputError&) {
  }
  return 0;
}
