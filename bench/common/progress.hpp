#pragma once
// Progress of a command that takes N steps (the runs of `tunebench run`, the seeds of `tunebench
// paper`), on stderr. When stderr is a terminal: one bar, redrawn in place, with the elapsed time and
// an ETA: the estimator's when one is set (`tunebench run`: bench/runner/run_eta.hpp), else elapsed /
// steps finished x steps left, over this invocation's steps (a resumed campaign's earlier runs count as
// done but not as time). Otherwise (the log of a batch job): one line per finished step, which carries
// the ETA, and no bar. Thread-safe.

#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace tb {

/// "0s" (below 0.01 s), "0.53s", "42s", "3m05s", "2h07m"; "?" for a negative or non-finite time.
std::string duration_text(double seconds);

class Progress {
 public:
  /// What a finished step's log line may say: steps done (with those done before) of all, and the ETA.
  struct Step {
    std::size_t done = 0;
    std::size_t total = 0;
    std::string eta;  ///< duration_text of the estimated time left
  };
  using LogLine = std::function<std::string(const Step&)>;

  /// `total` steps, `already_done` of them before this invocation; `unit` names them in the bar ("runs").
  Progress(std::size_t total, std::size_t already_done, std::string unit);
  /// True when the bar is drawn (stderr is a terminal, isatty(2)).
  bool on_terminal() const { return tty_; }

  /// Draws the bar before the first step ends, with what is being done ("seed 1: stage 1"); on a
  /// terminal only. May be called again while a step runs.
  void activity(const std::string& what);
  /// One step finished. On a terminal: `error` (when not empty) on a line of its own, the step's log line
  /// too when `log_on_terminal`, then the bar; otherwise the log line `log(step)` (newline added).
  void finished(const LogLine& log, const std::string& error = "", bool log_on_terminal = false);
  /// The ETA from now on: `seconds_left()` (negative: unknown, shown "?"). Called with the progress's
  /// mutex held, so it must not call back into this object.
  void set_estimator(std::function<double()> seconds_left);
  /// Redraws the bar (a fresh elapsed time and ETA) on a terminal; nothing otherwise.
  void tick();
  /// Ends the bar's line; call once after the last step.
  void end();

 private:
  void draw_locked();         // the bar, with mutex_ held
  double eta_locked() const;  // [s], negative when unknown; with mutex_ held

  using Clock = std::chrono::steady_clock;
  std::mutex mutex_;
  std::size_t total_, done_before_, done_ = 0;
  std::string unit_, activity_;
  bool tty_;
  bool drawn_ = false;
  std::function<double()> estimator_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace tb
