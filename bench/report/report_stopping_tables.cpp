// The stopping study's tables (docs/report.md, "Stopping study"): OUT/stopping.{md,csv,tex}.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

#include <nlohmann/json.hpp>

#include "bench/report/report_sections.hpp"
#include "bench/report/report_stopping.hpp"
#include "bench/common/table.hpp"
#include "core/output_file.hpp"

namespace fs = std::filesystem;

namespace tb::report {
namespace {

struct CriterionKey {
  std::string criterion;
  double threshold;
  int window;
  bool operator==(const CriterionKey& o) const {
    return criterion == o.criterion && threshold == o.threshold && window == o.window;
  }
};

/// The runs of a pair seen from one criterion at one threshold (runs without that record left out).
std::vector<StopRun> stop_runs(const std::vector<const RunRow*>& runs, const CriterionKey& key, double target) {
  std::vector<StopRun> out;
  for (const auto* r : runs) {
    for (const auto& rec : r->shadow) {
      if (!(CriterionKey{rec.criterion, rec.threshold, rec.window} == key)) continue;
      StopRun s;
      s.end_evaluations = r->evaluations;
      s.end_f = r->f;
      s.end_feasible = r->feasible;
      s.end_violation = r->violation;
      if (rec.fired) s.stop = StopRun::Stop{rec.fired->evaluations, rec.fired->best_f, rec.fired->best_violation};
      if (r->feasible && *r->f <= target) {
        s.hit_evaluation = first_hit(r->trace, target, r->violation);
        if (!s.hit_evaluation) s.hit_evaluation = r->evaluations;
      }
      out.push_back(s);
      break;
    }
  }
  return out;
}

/// The thresholds of the stopping verdict's CV criterion.
constexpr double kVerdictThresholds[] = {1e-2, 1e-3, 1e-4};

}  // namespace

std::vector<const RunRow*> runs_of(const Store& store, const std::string& problem, const std::string& solver) {
  std::vector<const RunRow*> out;
  for (const auto& r : store.runs) {
    if (r.problem == problem && r.solver == solver) out.push_back(&r);
  }
  return out;
}

std::string write_stopping_study(const Store& store, const PairOrder& pairs,
                                 const std::map<std::string, std::vector<double>>& targets, double delta,
                                 const std::string& command_line, const std::string& out_dir) {
  const std::string command = "Command: `" + command_line + "`\n\n";
  std::string md = "# Stopping study\n\n" + command;
  md +=
      "The population criteria replayed in shadow mode on every run that logged its generations "
      "(core/shadow_stopping.hpp): per criterion and threshold, what stopping the run there would have "
      "saved and cost. E_budget = the evaluations the run used, E_stop = those when the criterion fired "
      "(E_budget when it never did; stopping.csv's e_stop_median: its median over the runs). Saved = 1 - "
      "E_stop/E_budget (mean, median over the runs). Penalty = "
      "f(stop) - f(budget) over the runs whose end and stop point are feasible (median, max); relative = "
      "penalty / |f(budget)| (median). Premature: fired, and the run later improved by more than delta |f(stop)| "
      "(delta = " +
      full(delta) +
      ", `--premature-delta`), or the stop point was infeasible while the end is "
      "feasible. Success without / with the stop at the problem's hardest target t (f <= t, feasible). "
      "Effort (Zielinski & Laur 2008): (E_stop - E_hit)/E_hit, mean over the runs successful with the stop, "
      "E_hit = first evaluation with feasible f <= t.\n\n";
  std::string tex = "% tunebench report (stopping study): " + command_line + "\n% needs \\usepackage{booktabs}\n";
  Table csv;
  csv.header = {"problem",
                "solver",
                "criterion",
                "threshold",
                "window",
                "runs",
                "fired",
                "saved_mean",
                "saved_median",
                "penalty_runs",
                "penalty_median",
                "penalty_mean",
                "penalty_max",
                "penalty_relative_median",
                "premature",
                "premature_delta",
                "target",
                "success_without",
                "wilson95_without_lower",
                "wilson95_without_upper",
                "success_with",
                "wilson95_with_lower",
                "wilson95_with_upper",
                "effort_runs",
                "additional_effort_mean",
                "e_stop_median"};
  // The verdict (docs/report.md, "Stopping verdict"): the CV criterion at 1e-2, 1e-3 and 1e-4, pooled
  // over every pair that logged it, success at each problem's hardest target.
  std::string verdict_md;
  Table verdict_csv;
  verdict_csv.header = {"criterion",       "threshold",          "pairs",          "pairs_fired",
                        "runs",            "fired",              "saved_mean_fired", "saved_share",
                        "premature",       "success_without",    "success_with",   "penalty_relative_median",
                        "penalty_relative_max", "pairs_losing",  "successes_lost", "sentence"};
  for (const double threshold : kVerdictThresholds) {
    std::vector<PairStops> pooled;
    for (const auto& [problem, solvers] : pairs) {
      const auto tit = targets.find(problem);
      if (tit == targets.end() || tit->second.empty()) continue;
      for (const auto& solver : solvers) {
        auto sr = stop_runs(runs_of(store, problem, solver), CriterionKey{"cv", threshold, 1}, tit->second.back());
        if (!sr.empty()) pooled.push_back({problem, solver, std::move(sr), tit->second.back()});
      }
    }
    if (pooled.empty()) continue;
    const StopVerdict v = pool_stops(pooled, delta);
    const std::string sentence = verdict_sentence("CV", threshold, v);
    verdict_csv.rows.push_back({"cv", full(threshold), std::to_string(v.pairs), std::to_string(v.pairs_fired),
                                std::to_string(v.runs), std::to_string(v.fired), full(v.saved_mean_fired),
                                full(v.saved_share), std::to_string(v.premature), std::to_string(v.success_without),
                                std::to_string(v.success_with), full(v.penalty_relative_median),
                                full(v.penalty_relative_max), std::to_string(v.losses.size()), std::to_string(v.successes_lost),
                                sentence});
    verdict_md += "- " + sentence + "\n";
  }
  if (!verdict_md.empty()) {
    md += "## Verdict\n\nThe coefficient-of-variation stop (the paper's criterion) at three thresholds, pooled over every "
          "solver x problem pair whose runs logged it; success at each problem's hardest target; a pair loses "
          "accuracy when fewer of its runs succeed with the stop than without it (stopping_verdict.csv).\n\n" +
          verdict_md + "\n";
    write_text_file(fs::path(out_dir) / "stopping_verdict.csv", verdict_csv.csv());
  }
  std::size_t n_tables = 0, problem_index = 0;
  for (const auto& [problem, solvers] : pairs) {
    ++problem_index;
    const auto tit = targets.find(problem);
    const std::vector<double> problem_targets = tit == targets.end() ? std::vector<double>{} : tit->second;
    Table t;
    t.header = {
        "solver",         "criterion",   "threshold",           "fired",     "saved mean",       "saved median",
        "penalty median", "penalty max", "rel. penalty median", "premature", "success w/o stop", "success with stop",
        "effort"};
    for (const auto& solver : solvers) {
      const auto runs = runs_of(store, problem, solver);
      std::vector<CriterionKey> keys;
      for (const auto* r : runs) {
        for (const auto& rec : r->shadow) {
          CriterionKey k{rec.criterion, rec.threshold, rec.window};
          if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
        }
      }
      for (const auto& key : keys) {
        // Target-independent measures come out the same for every target; the CSV repeats them.
        const std::vector<double> ts = problem_targets.empty() ? std::vector<double>{std::nan("")} : problem_targets;
        for (std::size_t ti = 0; ti < ts.size(); ++ti) {
          const auto sr = stop_runs(runs, key, ts[ti]);
          if (sr.empty()) continue;
          const StopSummary s = summarize_stops(sr, ts[ti], delta);
          const std::string effort = s.additional_effort_mean ? full(*s.additional_effort_mean) : "";
          csv.rows.push_back({problem,
                              solver,
                              key.criterion,
                              full(key.threshold),
                              std::to_string(key.window),
                              std::to_string(s.runs),
                              std::to_string(s.fired),
                              full(s.saved_mean),
                              full(s.saved_median),
                              std::to_string(s.penalty_runs),
                              full(s.penalty_median),
                              full(s.penalty_mean),
                              full(s.penalty_max),
                              full(s.penalty_relative_median),
                              std::to_string(s.premature),
                              full(delta),
                              full(ts[ti]),
                              std::to_string(s.success_without),
                              full(s.wilson_without.lower),
                              full(s.wilson_without.upper),
                              std::to_string(s.success_with),
                              full(s.wilson_with.lower),
                              full(s.wilson_with.upper),
                              std::to_string(s.effort_runs),
                              effort,
                              full(s.e_stop_median)});
          if (ti + 1 != ts.size()) continue;  // the Markdown and LaTeX tables: the hardest target
          const bool has_target = std::isfinite(ts[ti]);
          t.rows.push_back(
              {solver, key.criterion + (key.criterion == "move" ? " (" + std::to_string(key.window) + " gen.)" : ""),
               num(key.threshold), ratio(s.fired, s.runs), fixed(s.saved_mean, 3), fixed(s.saved_median, 3),
               num(s.penalty_median), num(s.penalty_max), num(s.penalty_relative_median), ratio(s.premature, s.fired),
               has_target ? ratio(s.success_without, s.runs) : "n/a",
               has_target ? ratio(s.success_with, s.runs) : "n/a",
               s.additional_effort_mean ? fixed(*s.additional_effort_mean, 3) : "n/a"});
        }
      }
    }
    if (t.rows.empty()) continue;
    ++n_tables;
    const std::string target_text =
        problem_targets.empty() ? "no target (no feasible run)" : "t = " + num(problem_targets.back());
    t.caption = "Stopping study on " + problem + ", success at " + target_text;
    Table t_md = t;
    for (auto& r : t_md.rows) r[0] = "`" + r[0] + "`";
    md += "## Problem `" + problem + "`\n\nSuccess at " + target_text + ".\n\n" + command + t_md.markdown() + "\n";
    tex += "\n% " + command_line + "\n" + t.latex("tab:stopping-p" + std::to_string(problem_index));
  }
  if (n_tables == 0) md += "No run of this store logged generations (no population solver): nothing to study.\n";
  write_text_file(fs::path(out_dir) / "stopping.md", md);
  write_text_file(fs::path(out_dir) / "stopping.csv", csv.csv());
  write_text_file(fs::path(out_dir) / "stopping.tex", tex);
  if (n_tables == 0) return "Stopping study: no run logged generations (stopping.md says so).\n\n";
  return "Stopping study (shadow criteria, " + std::to_string(csv.rows.size()) +
         " rows): stopping.md, stopping.csv, stopping.tex" +
         (verdict_md.empty() ? std::string(".\n\n") : ", stopping_verdict.csv. Verdict:\n\n" + verdict_md + "\n");
}

}  // namespace tb::report
