#pragma once
// Trajectories as CSV files: write any Trajectory (t, q, v, a, j on a uniform grid) and read one back.
//
// Format: a header line naming the columns, then one row per sample, comma-separated. The reader
// needs columns t, q, v, a and j; a name may carry a unit after '_', ' ', '[' or '(' ("t_s", "q_m",
// "v [m/s]"), is matched case-insensitively, and other columns are ignored. Blank lines and lines
// starting with '#' are skipped. Times must start at 0 and increase strictly.
//
// Interpolation between rows (documented choice): each quantity is a cubic Hermite interpolant of
// itself and of the next column as its derivative, q from (q, v), v from (v, a), a from (a, j), and j is
// linear. Every value is exact at the rows; between rows q, v, a are accurate to O(dt^4) for a smooth
// source and consistent with each other to O(dt^3) (v is not exactly dq/dt between rows). Outside
// [0, duration] the end position is held with zero velocity, acceleration and jerk.

#include <iosfwd>
#include <string>
#include <vector>

#include "problems/trajectory/trajectory.hpp"

namespace tb::traj {

class CsvTrajectory final : public Trajectory {
 public:
  /// Reads the file. Throws tb::InputError (core/options.hpp) naming the file, the line and the column
  /// for unreadable files, a missing or duplicated column, a non-numeric or non-finite value, a row
  /// with the wrong number of fields, non-increasing t, a first t other than 0, or fewer than 2 rows.
  explicit CsvTrajectory(const std::string& path);
  /// Reads from a stream; source names it in error messages and is the trajectory's name().
  CsvTrajectory(std::istream& in, const std::string& source);

  RefSample at(double t_s) const override;
  double duration_s() const override { return t_.back(); }
  std::string name() const override { return name_; }

  const std::vector<double>& t_s() const { return t_; }
  std::size_t n_rows() const { return t_.size(); }

 private:
  void read(std::istream& in, const std::string& source);

  std::string name_;
  std::vector<double> t_, q_, v_, a_, j_;
};

/// Writes t_s,q_m,v_ms,a_ms2,j_ms3 at t = 0, step, 2 step, ... up to the duration (and the end time
/// itself if it is not on the grid; see grid.hpp), shortest round-trip decimal numbers.
/// std::invalid_argument for step_s <= 0; std::runtime_error if the stream fails.
void write_csv(const Trajectory& trajectory, std::ostream& out, double step_s = 1e-3);
/// The same into a file, written atomically (core/output_file.hpp): tb::InputError naming the file if
/// it cannot be written, and then the file is unchanged.
void write_csv(const Trajectory& trajectory, const std::string& path, double step_s = 1e-3);

}  // namespace tb::traj
