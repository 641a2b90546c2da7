#pragma once
// The subcommands of the `tunebench` program. main.cpp parses the command line (CLI11) into these
// argument structs; each command lives in its own cmd_*.cpp and returns the process exit status.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tb::cli {

struct ListArgs {
  std::string what;      ///< "solvers" or "problems"
  bool details = false;  ///< also print each option's type, range and meaning
};
int run_list(const ListArgs& args);

struct SolveArgs {
  std::string problem;
  std::string solver;
  std::uint64_t seed = 1;
  std::uint64_t repetition = 0;         ///< repetition index of a suite's run (core/seeding.hpp derive_seed)
  std::int64_t budget_evaluations = 0;  ///< 0: no evaluation limit beyond the solver's own
  bool budget_given = false;            ///< --budget was given; else the problem's default budget applies
  double max_seconds = 0.0;
  std::optional<double> target;
  int threads = 1;  ///< threads of batch evaluations (RunContext::threads)
  bool json = false;
  std::string save_path;  ///< empty: do not save
};
int run_solve(const SolveArgs& args);

/// `tunebench evaluate`: one point of a problem (values, constraints, metrics, optionally derivatives).
struct EvaluateArgs {
  std::string problem;
  std::string x;               ///< v1,v2,... (dim values inside the bounds)
  bool gradient = false;       ///< also the gradient and the constraint Jacobian
  std::string fd = "forward";  ///< finite differences when the problem has no derivatives: forward | central
  bool json = false;
};
int run_evaluate(const EvaluateArgs& args);

}  // namespace tb::cli

namespace tb::cli {

/// Upper limit of `paper --seeds` (each seed keeps its simulated series, about 1 MB, and takes seconds).
inline constexpr int kMaxPaperSeeds = 1000;

struct PaperArgs {
  std::string out_dir = "out/paper";
  int seeds = 10;
  /// Stage-2 solver (the paper's Firefly settings by default).
  std::string solver = "firefly:preset=paper";
  /// Stage-1 solver: our Firefly defaults (20 fireflies, alpha0 = 0.2, 200 generations). The paper's
  /// settings (alpha0 = 1, 10 generations) are a near-random search in 17 dimensions: feasible in 2 of
  /// 8 seeds, and with 100 generations the TCH's peak acceleration (0.08-0.48 m/s^2) is mostly above
  /// poly7's 0.113 m/s^2, against the paper's Table I. The paper gives no stage-1 budget.
  std::string stage1_solver = "firefly";  // = kDefaultStage1Solver (bench/stage1_source.hpp)
  bool plots = true;         ///< draw the figures with scripts/plot_paper.py (needs /usr/bin/python3 + matplotlib)
  std::string command_line;  ///< recorded in DIR/command.txt
};
int run_paper(const PaperArgs& args);

}  // namespace tb::cli

namespace tb::cli {

/// `tunebench simulate`: one closed-loop cycle.
struct SimulateArgs {
  std::string trajectory = "poly7";    ///< poly7 | tch (stage 1 on the fly) | stage-1 result .json | trajectory .csv
  std::string gains = "200,5000,150";  ///< Kp,Kd,lambda
  std::string gains_file;              ///< one "Kp Kd lambda" per line: simulated in SIMD batches, one JSON line each
  std::vector<std::string> settings;   ///< NAME=VALUE for plant.*, controller.*, sim.*
  std::string config_file;             ///< TOML with [plant], [controller], [sim] tables
  bool json = false;
  std::string csv_path;
};
int run_simulate(const SimulateArgs& args);

/// `tunebench robustness`: one gain set over the held-out plant variations (problems/stage2/robust.hpp).
struct RobustnessArgs {
  std::string trajectory = "poly7";    ///< as SimulateArgs::trajectory
  std::string gains = "200,5000,150";  ///< Kp,Kd,lambda
  std::vector<std::string> settings;   ///< NAME=VALUE: the nominal plant, controller, sensors, integration
  std::string config_file;             ///< TOML with [plant], [controller], [rig], [sensor], [sim] tables
  bool json = false;
};
int run_robustness(const RobustnessArgs& args);

/// `tunebench trajectory`: stage-1 metrics of a TCH timing or of poly7.
struct TrajectoryArgs {
  std::string h;          ///< H1,...,H17 [s]
  std::string from_file;  ///< a stage-1 result JSON
  bool poly7 = false;
  bool json = false;
  std::string csv_path;
  std::vector<std::string> settings;  ///< stage-1 settings, key=value (e.g. grid_step_s=5e-4)
};
int run_trajectory(const TrajectoryArgs& args);

/// `tunebench table1`: the paper's Table I for one TCH (given, or from stage 1 with seed 1).
struct Table1Args {
  std::string h;
  std::string from_file;
  std::string out_dir = "out/table1";
};
int run_table1(const Table1Args& args);

}  // namespace tb::cli

namespace tb::cli {

/// `tunebench run SUITE`: a benchmark campaign (bench/suite.hpp, bench/run_store.hpp, docs/runner.md).
struct RunArgs {
  std::string suite;            ///< the suite file (TOML)
  std::string out;              ///< run store folder; empty: the suite's `output`
  int threads = 1;              ///< cores used: worker threads, >= 1
  bool lane_sharing = true;     ///< runs in flight share SIMD lanes (servo::LanePool); false: one run per thread
  int runs_in_flight = 0;       ///< with lane sharing: runs at once; 0: kRunsInFlightPerLane x lanes x threads
  bool resume = false;          ///< continue the campaign in --out (skips the runs already complete)
  std::size_t shard_index = 0;  ///< --shard I/N: run only the runs with index % N == I
  std::size_t shard_count = 1;
  bool dry_run = false;  ///< list the runs and an estimated cost; write nothing
  double start_for_seconds =
      0.0;                   ///< --start-for [s]: start runs only this long, then let those in flight end; 0: no limit
  std::string command_line;  ///< recorded in the manifest and the sitting record
};
int run_run(const RunArgs& args);

/// Largest --threads (far above any machine this runs on; a typo is likelier).
inline constexpr int kMaxRunThreads = 1024;
/// Default runs in flight per SIMD lane and thread under lane sharing (docs/runner.md, "Lane sharing":
/// 10 filled 3.90 lanes of 8 per pack against 2.69 with 4, and took 339 s against 387 s).
inline constexpr int kRunsInFlightPerLane = 10;
/// Largest --runs-in-flight (each is a thread that mostly waits).
inline constexpr int kMaxRunsInFlight = 4096;

}  // namespace tb::cli

namespace tb::cli {

/// `tunebench report DIR`: statistics of a run store per problem x solver (docs/report.md).
struct ReportArgs {
  std::string dir;                ///< the run store (tunebench run --out)
  std::string out;                ///< output folder; empty: DIR/report
  std::string targets;            ///< t1,t2,...: targets for every problem; empty: the suite's, else a ladder
  std::string baseline;           ///< solver spec to compare every other solver against (rank-sum test); empty: none
  double premature_delta = 0.01;  ///< stopping study: relative improvement after a stop that makes it premature
  bool plots = false;             ///< draw the figures with scripts/plot_report.py (/usr/bin/python3 + matplotlib)
  std::string command_line;       ///< written above every table
};
int run_report(const ReportArgs& args);

/// `tunebench verify DIR`: every stored answer re-simulated with a fixed fine step (bench/cmd_verify.cpp).
struct VerifyArgs {
  std::string dir;           ///< the run store
  std::string out;           ///< output folder; empty: DIR/verify
  double step_s = 1e-6;      ///< step of the reference RK4 integration [s]
  int threads = 1;           ///< worker threads (results do not depend on it)
  std::string command_line;  ///< written into verify.md
};
int run_verify(const VerifyArgs& args);

}  // namespace tb::cli
