#include "bench/runner/run_store.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>

#include "bench/common/build_info.hpp"
#include "bench/common/result_json.hpp"
#include "bench/common/table.hpp"
#include "core/input_text.hpp"
#include "core/options.hpp"
#include "core/output_file.hpp"
#include "core/variable_names.hpp"
#include "core/seeding.hpp"

namespace tb {
namespace {

/// A JSON scalar as CSV text: strings as they are, numbers as the JSON writes them (the shortest text
/// that reads back to the same double), null empty.
std::string csv_value(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_cell(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

/// The per-run fields of runs.csv / runs.jsonl, in column order, and where they come from in a run file.
const std::vector<std::pair<std::string, std::string>>& scalar_columns() {
  static const std::vector<std::pair<std::string, std::string>> cols = {
      {"index", "index"},
      {"run_id", "run_id"},
      {"problem", "problem"},
      {"solver", "solver"},
      {"repetition", "repetition"},
      {"seed", "seed"},
      {"run_seed", "run_seed"},
      {"status", "status"},
      {"stop_reason", "stop_reason"},
      {"f_best", "f"},
      {"constraint_violation", "constraint_violation"},
      {"feasible", "feasible"},
      {"evaluations", "evaluations"},
      {"evaluation_equivalents", "evaluation_equivalents"},
      {"gradient_evaluations", "gradient_evaluations"},
      {"constraint_evaluations", "constraint_evaluations"},
      {"failed_evaluations", "failed_evaluations"},
      {"diverged_evaluations", "diverged_evaluations"},
      {"unresolved_evaluations", "unresolved_evaluations"},
      {"iterations", "iterations"},
      {"wall_seconds", "wall_seconds"},
  };
  return cols;
}

std::vector<std::string> metric_names(const Suite& suite) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& p : suite.problems) {
    for (const auto* list : {&p.model.info().metric_names, &p.model.info().final_metric_names}) {
      for (const auto& m : *list) {
        if (seen.insert(m).second) names.push_back(m);
      }
    }
  }
  return names;
}

/// A problem's variable names (core/variable_names.hpp: its own, else x0, x1, ...).
std::vector<std::string> variables_of(const ProblemInfo& info) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < info.dim(); ++i) names.push_back(variable_name(info, i));
  return names;
}

/// The variable names of every problem of the suite, each once, in order of first appearance.
std::vector<std::string> variable_names(const Suite& suite) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& p : suite.problems) {
    for (const auto& v : variables_of(p.model.info())) {
      if (seen.insert(v).second) names.push_back(v);
    }
  }
  return names;
}

void write_manifest_to(const fs::path& path, const nlohmann::json& manifest) {
  write_text_file(path, manifest.dump(2) + "\n");
}

void write_manifest(const fs::path& dir, const nlohmann::json& manifest) { write_manifest_to(dir / "manifest.json", manifest); }

}  // namespace

fs::path run_file_path(const fs::path& dir, const SuiteRun& run) { return dir / "runs" / (run.id + ".json"); }

nlohmann::json run_json(const Suite& suite, const SuiteRun& run, const Result& result, int runs_in_flight) {
  nlohmann::json j = result_to_json(result, suite.seed);
  j["run_id"] = run.id;
  j["index"] = run.index;
  j["repetition"] = run.repetition;
  j["suite_hash"] = suite.hash;
  j["budget"] = suite.canonical["problems"][run.problem]["budget"];
  // The program that computed this run: a campaign resumed over several sittings may mix builds, and
  // the manifest names only the first.
  j["build_revision"] = build_info()["git_revision"];
  // Runs computed at the same time in this process (1 per thread without lane sharing): wall_seconds and
  // the trace's elapsed times include the waits for the others' lanes.
  j["runs_in_flight"] = runs_in_flight;
  return j;
}

bool run_complete(const fs::path& dir, const Suite& suite, const SuiteRun& run, std::string* problem) {
  const fs::path path = run_file_path(dir, run);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || !fs::exists(st)) return false;
  if (!fs::is_regular_file(st)) {
    if (problem) {
      *problem = quote_input(path.string(), 300) + " is " +
                 (fs::is_symlink(st) ? "a symbolic link" : "not a regular file") +
                 ", not a run file of this store: the run is redone and the entry replaced";
    }
    return false;
  }
  try {
    const nlohmann::json j = load_json(path.string());
    const bool match = j.is_object() && j.value("run_id", "") == run.id && j.value("suite_hash", "") == suite.hash &&
                       j.value("problem", "") == suite.problems[run.problem].spec &&
                       j.value("solver", "") == suite.solvers[run.solver].spec && j.contains("repetition") &&
                       j["repetition"] == run.repetition && j.contains("status");
    if (!match && problem)
      *problem = quote_input(path.string(), 300) + " is not the file of run " + run.id + " of this suite";
    return match;
  } catch (const InputError& e) {
    if (problem) *problem = e.what();
    return false;
  }
}

fs::path prepare_run_file(const fs::path& dir, const SuiteRun& run) {
  const fs::path path = run_file_path(dir, run);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    if (fs::is_directory(st)) {
      throw InputError("run: " + quote_input(path.string(), 300) + " is a folder, not a run file; remove it");
    }
    fs::remove(path, ec);  // a symbolic link: the link goes, its target is left alone
    if (ec) throw InputError("run: cannot remove " + quote_input(path.string(), 300) + ": " + ec.message());
  }
  return path;
}

namespace {

bool process_gone(long pid) { return pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH); }

std::string this_host() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

fs::path claim_path(const fs::path& dir, const SuiteRun& run) { return dir / "runs" / ("." + run.id + ".claim"); }

// A claim whose process ran on this host and no longer runs. An unreadable or malformed claim counts as
// stale too (a process killed between creating and writing it leaves it empty).
bool claim_is_stale(const fs::path& path) {
  std::ifstream in(path);
  long pid = 0;
  std::string host;
  if (!(in >> pid >> host)) return true;
  return host == this_host() && process_gone(pid);
}

}  // namespace

bool claim_run(const fs::path& dir, const SuiteRun& run) {
  const fs::path path = claim_path(dir, run);
  const std::string text = std::to_string(::getpid()) + " " + this_host() + "\n";
  // The claim appears with its content or not at all: written under a name of this process and thread
  // (".tmp-PID-N", removed by remove_stale_temporaries if the process dies here), then linked to the
  // claim's name, which fails when another process holds it. (Created empty and written after, a claim
  // could be read empty, taken for a dead process's, and replaced.)
  // All of it with the output registry locked (create_held_file): an interrupt waits for the claim to be
  // held or not taken, and the staged name to be gone, and then removes the claim with the other outputs.
  static std::atomic<unsigned> counter{0};
  const fs::path staged = path.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
  bool claimed = false;
  create_held_file([&]() -> fs::path {
    {
      const int fd = ::open(staged.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      if (fd < 0) {
        throw InputError("run: cannot create the claim " + quote_input(staged.string(), 1000) + ": " + std::strerror(errno));
      }
      const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
      const int write_errno = errno;
      ::close(fd);
      if (!written) {
        ::unlink(staged.c_str());
        throw InputError("run: cannot write the claim " + quote_input(staged.string(), 1000) + ": " + std::strerror(write_errno));
      }
    }
    for (int attempt = 0; attempt < 2 && !claimed; ++attempt) {
      if (::link(staged.c_str(), path.c_str()) == 0) {
        claimed = true;  // held from here on: an interrupt removes it (core/output_file.hpp)
      } else if (errno != EEXIST) {
        const int link_errno = errno;
        ::unlink(staged.c_str());
        throw InputError("run: cannot create the claim " + quote_input(path.string(), 1000) + ": " + std::strerror(link_errno));
      } else if (claim_is_stale(path)) {
        std::error_code ec;
        fs::remove(path, ec);
      } else {
        break;
      }
    }
    ::unlink(staged.c_str());
    return claimed ? path : fs::path();
  });
  return claimed;
}

void release_run(const fs::path& dir, const SuiteRun& run) noexcept {
  const fs::path path = claim_path(dir, run);
  held_file_removed(path);
  std::error_code ec;
  fs::remove(path, ec);
}

std::size_t remove_stale_temporaries(const fs::path& dir) {
  std::size_t removed = 0;
  for (const fs::path& folder : {dir, dir / "runs", dir / "sittings"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] != '.') continue;
      if (name.ends_with(".claim")) {  // a run's claim (claim_run): removed when its process is gone
        std::error_code rec;
        if (claim_is_stale(e.path()) && fs::remove(e.path(), rec)) ++removed;
        continue;
      }
      std::size_t at = std::string::npos;
      for (const char* mark : {".tmp-", ".new-"}) {
        const auto p = name.rfind(mark);
        if (p != std::string::npos) at = p + 5;
      }
      if (at == std::string::npos) continue;
      const std::string digits = name.substr(at, name.find('-', at) - at);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const long pid = std::strtol(digits.c_str(), nullptr, 10);
      if (process_gone(pid)) {
        std::error_code rec;
        if (fs::remove(e.path(), rec)) ++removed;
      }
    }
  }
  return removed;
}

nlohmann::json make_manifest(const Suite& suite, const std::string& suite_text, const std::string& command) {
  nlohmann::json m;
  m["format"] = "tunebench-run-store-1";
  m["suite"] = suite.canonical;
  m["suite_hash"] = suite.hash;
  m["suite_file"] = suite.source;
  m["suite_file_fnv1a64"] = hex16(fnv1a64(suite_text));
  m["command"] = command;
  m["build"] = build_info();
  m["machine"] = machine_info();
  m["started_at"] = utc_now();
  return m;
}

namespace {

// The manifest at `path` checked against this suite (the store exists).
void check_existing_manifest(const fs::path& dir, const fs::path& manifest_path, const Suite& suite,
                             bool continue_existing) {
  const nlohmann::json old = load_json(manifest_path.string());
  if (!old.is_object() || !old.contains("suite")) {
    throw InputError("run: '" + manifest_path.string() + "' is not a run-store manifest (no key 'suite')");
  }
  if (old["suite"] != suite.canonical) {
    std::string what;
    for (const auto& c : suite_changes(old["suite"], suite.canonical)) what += "\n  " + c;
    throw InputError("run: '" + dir.string() + "' holds a campaign of another suite (hash " +
                     old.value("suite_hash", "?") + ", this suite " + suite.hash + "); " +
                     (continue_existing ? "it cannot be resumed with this suite" : "refusing to mix them") +
                     ". What changed:" + what + "\nRun the changed suite with another --out, or restore the suite.");
  }
  if (!continue_existing) {
    throw InputError("run: '" + dir.string() +
                     "' already holds this campaign; add --resume to complete it, or give another --out");
  }
}

// True when the folder holds nothing but hidden entries (the temporary files of core/output_file,
// e.g. another shard's manifest being written).
bool holds_only_hidden(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind('.', 0) != 0) return false;
  }
  return true;
}

}  // namespace

void open_store(const fs::path& dir, const Suite& suite, const nlohmann::json& manifest, bool continue_existing) {
  std::error_code ec;
  const fs::path manifest_path = dir / "manifest.json";
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError("run: --out '" + dir.string() + "' exists and is not a folder");
  }
  if (fs::exists(manifest_path, ec)) {
    check_existing_manifest(dir, manifest_path, suite, continue_existing);
    create_output_folder(dir / "runs");
    return;
  }
  if (fs::exists(dir, ec) && !holds_only_hidden(dir)) {
    throw InputError("run: --out '" + dir.string() +
                     "' is a folder that holds no run store (no manifest.json) and is not empty; refusing to write "
                     "into it: give another --out");
  }
  // A new store. The manifest comes first and is created exclusively (written under a name of this
  // process, then linked to manifest.json, which fails when it exists): of shards started together,
  // exactly one creates the store and the others find its manifest and check it as an existing one.
  create_output_folder(dir);
  const fs::path mine = dir / (".manifest.json.new-" + std::to_string(::getpid()));
  write_manifest_to(mine, manifest);
  const int linked = ::link(mine.c_str(), manifest_path.c_str());
  const int link_errno = errno;
  fs::remove(mine, ec);
  if (linked != 0) {
    if (link_errno != EEXIST) {
      throw InputError("run: cannot create " + quote_input(manifest_path.string()) + ": " + std::strerror(link_errno));
    }
    check_existing_manifest(dir, manifest_path, suite, continue_existing);
  }
  create_output_folder(dir / "runs");
}

std::vector<std::string> runs_csv_columns(const Suite& suite) {
  std::vector<std::string> cols;
  for (const auto& [name, key] : scalar_columns()) cols.push_back(name);
  for (const auto& v : variable_names(suite)) cols.push_back("x." + v);
  for (const auto& m : metric_names(suite)) cols.push_back("metric." + m);
  return cols;
}

void assemble_tables(const fs::path& dir, const Suite& suite) {
  const std::vector<std::string> metrics = metric_names(suite);
  const std::vector<std::string> variables = variable_names(suite);
  std::string csv, jsonl;
  const auto columns = runs_csv_columns(suite);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) csv += ',';
    csv += columns[i];
  }
  csv += "\n";
  for (const auto& run : suite.runs) {
    const nlohmann::json j = load_json(run_file_path(dir, run).string());
    nlohmann::json row = nlohmann::json::object();
    std::string line;
    for (const auto& [name, key] : scalar_columns()) {
      const nlohmann::json v = j.value(key, nlohmann::json());
      row[name] = v;
      if (!line.empty()) line += ',';
      line += csv_value(v);
    }
    // The answer by variable name: its problem's names; the other problems' columns stay empty.
    const std::vector<std::string> own = variables_of(suite.problems[run.problem].model.info());
    const nlohmann::json x = j.value("x", nlohmann::json::array());
    nlohmann::json named = nlohmann::json::object();
    for (std::size_t i = 0; i < own.size() && i < x.size(); ++i) named[own[i]] = x[i];
    row["x"] = named;
    for (const auto& v : variables) {
      line += ',';
      line += csv_value(named.value(v, nlohmann::json()));
    }
    const nlohmann::json m = j.value("metrics", nlohmann::json::object());
    row["metrics"] = m;
    for (const auto& name : metrics) {
      line += ',';
      line += csv_value(m.value(name, nlohmann::json()));
    }
    csv += line + "\n";
    jsonl += row.dump() + "\n";
  }
  write_text_file(dir / "runs.csv", csv);
  write_text_file(dir / "runs.jsonl", jsonl);
  nlohmann::json manifest = load_json((dir / "manifest.json").string());
  manifest["completed_at"] = utc_now();
  write_manifest(dir, manifest);
}

}  // namespace tb
