#pragma once
// Test helper: two simulation results equal in every field but the wall time, exactly.

#include <string>

#include <bit>
#include <cstdint>

#include <gtest/gtest.h>

#include "problems/servo/simulate.hpp"

namespace tb::test {

inline void expect_same(const servo::SimResult& b, const servo::SimResult& s, const std::string& what) {
  SCOPED_TRACE(what);
  // Every field but the wall time, exactly.
  EXPECT_EQ(b.max_error_m, s.max_error_m);
  EXPECT_EQ(b.rms_error_m, s.rms_error_m);
  EXPECT_EQ(b.rms_u_V, s.rms_u_V);
  EXPECT_EQ(b.max_abs_u_V, s.max_abs_u_V);
  EXPECT_EQ(b.max_flow_chamber1_m3s, s.max_flow_chamber1_m3s);
  EXPECT_EQ(b.max_flow_chamber2_m3s, s.max_flow_chamber2_m3s);
  EXPECT_EQ(b.p1_min_Pa, s.p1_min_Pa);
  EXPECT_EQ(b.p1_max_Pa, s.p1_max_Pa);
  EXPECT_EQ(b.p2_min_Pa, s.p2_min_Pa);
  EXPECT_EQ(b.p2_max_Pa, s.p2_max_Pa);
  EXPECT_EQ(b.failed, s.failed);
  EXPECT_EQ(b.diverged, s.diverged);
  EXPECT_EQ(b.failure_reason, s.failure_reason);
  EXPECT_EQ(b.failure_time_s, s.failure_time_s);
  EXPECT_EQ(b.samples_done, s.samples_done);
  EXPECT_EQ(b.samples_planned, s.samples_planned);
  EXPECT_EQ(b.substeps, s.substeps);
  EXPECT_EQ(b.step_s, s.step_s);
  EXPECT_EQ(b.runs, s.runs);
  EXPECT_EQ(b.substeps_total, s.substeps_total);
  EXPECT_EQ(b.stressed_periods, s.stressed_periods);
  EXPECT_EQ(b.refinement_change, s.refinement_change);
  EXPECT_EQ(b.failure_time_change_s, s.failure_time_change_s);
  EXPECT_EQ(b.unresolved, s.unresolved);
  EXPECT_EQ(b.earliest_failure_s, s.earliest_failure_s);
  EXPECT_EQ(b.agreements, s.agreements);
  EXPECT_EQ(b.loop_mode_modulus, s.loop_mode_modulus);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(b.margin_p_Pa), std::bit_cast<std::uint64_t>(s.margin_p_Pa));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(b.margin_y_m), std::bit_cast<std::uint64_t>(s.margin_y_m));
  ASSERT_EQ(b.checkpoints.size(), s.checkpoints.size());
  for (std::size_t i = 0; i < b.checkpoints.size(); ++i) {
    EXPECT_EQ(b.checkpoints[i].k, s.checkpoints[i].k);
    EXPECT_EQ(b.checkpoints[i].sse_m2, s.checkpoints[i].sse_m2);
    EXPECT_EQ(b.checkpoints[i].ssu_V2, s.checkpoints[i].ssu_V2);
    EXPECT_EQ(b.checkpoints[i].max_abs_e_m, s.checkpoints[i].max_abs_e_m);
    EXPECT_EQ(b.checkpoints[i].max_abs_u_V, s.checkpoints[i].max_abs_u_V);
  }
}

}  // namespace tb::test
