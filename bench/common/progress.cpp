#include "bench/common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tb {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buf[64];
  const auto s = static_cast<long long>(std::llround(seconds));
  if (seconds < 0.01) {
    return "0s";  // not "2.1e-06s"
  } else if (seconds < 10) {
    std::snprintf(buf, sizeof buf, "%.2gs", seconds);
  } else if (s < 60) {
    std::snprintf(buf, sizeof buf, "%llds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

Progress::Progress(std::size_t total, std::size_t already_done, std::string unit)
    : total_(total), done_before_(already_done), unit_(std::move(unit)), tty_(isatty(2) == 1) {}

double Progress::eta_locked() const {
  const std::size_t remaining = total_ - std::min(total_, done_before_ + done_);
  if (remaining == 0) return 0.0;
  if (estimator_) return estimator_();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  return done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(remaining) : -1.0;
}

void Progress::set_estimator(std::function<double()> seconds_left) {
  const std::lock_guard lock(mutex_);
  estimator_ = std::move(seconds_left);
}

void Progress::tick() {
  const std::lock_guard lock(mutex_);
  if (tty_) draw_locked();
}

void Progress::draw_locked() {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double eta = eta_locked();
  const std::size_t done_all = done_before_ + done_;
  constexpr std::size_t kWidth = 30;
  const std::size_t filled = std::min(kWidth, kWidth * done_all / std::max<std::size_t>(total_, 1));
  // "\r" and erase-to-end-of-line: a shorter bar (a shorter activity) leaves nothing of the longer one.
  std::fprintf(stderr, "\r\x1b[K[%s%s] %zu/%zu %s, elapsed %s, ETA %s%s%s", std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), done_all, total_, unit_.c_str(),
               duration_text(elapsed).c_str(), duration_text(eta).c_str(), activity_.empty() ? "" : " | ",
               activity_.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::activity(const std::string& what) {
  const std::lock_guard lock(mutex_);
  activity_ = what;
  if (tty_) draw_locked();
}

void Progress::finished(const LogLine& log, const std::string& error, bool log_on_terminal) {
  const std::lock_guard lock(mutex_);
  ++done_;
  const Step step{done_before_ + done_, total_, duration_text(eta_locked())};
  if (tty_) {
    if (!error.empty()) std::fprintf(stderr, "\r\x1b[K%s\n", error.c_str());
    if (log_on_terminal) std::fprintf(stderr, "\r\x1b[K%s\n", log(step).c_str());
    activity_.clear();
    draw_locked();
  } else {
    std::fprintf(stderr, "%s\n", log(step).c_str());
  }
}

void Progress::end() {
  const std::lock_guard lock(mutex_);
  if (tty_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace tb
