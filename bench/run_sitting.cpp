#include "bench/run_sitting.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include "bench/build_info.hpp"
#include "core/output_file.hpp"

namespace tb {
namespace {

double unix_seconds_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// CPU time [s] of this process, user + system, over all its threads.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

}  // namespace

SittingRecord::SittingRecord(const std::filesystem::path& store_dir, const std::string& command, int threads,
                             int runs_in_flight, const std::string& shard, std::size_t runs_pending)
    : start_(std::chrono::steady_clock::now()) {
  const std::string started = utc_now();
  std::string stamp;  // "2026-12-22T04:33:27Z" -> "20261222T043327Z", a file name without colons
  for (char c : started) {
    if (c != '-' && c != ':') stamp += c;
  }
  char host[256] = "host";
  (void)gethostname(host, sizeof host - 1);
  path_ = store_dir / "sittings" / (stamp + "-" + host + "-" + std::to_string(getpid()) + ".json");
  create_output_folder(store_dir / "sittings");
  const double now = unix_seconds_now();
  record_ = {{"started_at", started},
             {"updated_at", started},
             {"ended_at", nullptr},
             {"started_unix_s", now},
             {"updated_unix_s", now},
             {"wall_seconds", 0.0},
             {"cpu_seconds", process_cpu_seconds()},
             {"runs_pending", runs_pending},
             {"runs_finished", 0},
             {"runs_failed", 0},
             {"runs_not_started", nullptr},
             {"threads", threads},
             {"runs_in_flight", runs_in_flight},
             {"shard", shard},
             {"command", command},
             {"build_revision", build_info()["git_revision"]},
             {"machine", machine_info()}};
  const std::lock_guard lock(mutex_);
  write_locked();
}

void SittingRecord::write_locked() {
  record_["updated_at"] = utc_now();
  record_["updated_unix_s"] = unix_seconds_now();
  record_["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  record_["cpu_seconds"] = process_cpu_seconds();
  write_text_file(path_, record_.dump(2) + "\n");
}

void SittingRecord::run_finished(bool wrote_file) {
  const std::lock_guard lock(mutex_);
  const char* key = wrote_file ? "runs_finished" : "runs_failed";
  record_[key] = record_[key].get<std::size_t>() + 1;
  write_locked();
}

void SittingRecord::end(std::size_t runs_not_started) {
  const std::lock_guard lock(mutex_);
  record_["runs_not_started"] = runs_not_started;
  write_locked();
  record_["ended_at"] = record_["updated_at"];
  write_text_file(path_, record_.dump(2) + "\n");
}

}  // namespace tb
