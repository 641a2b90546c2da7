#!/usr/bin/python3
"""A compact Markdown table of a `tunebench report` folder, for a README: per problem and solver, the
runs with a feasible end, median final f [IQR], the success rate and ERT at one target of the report's
ladder, median evaluation equivalents, the median evaluations to the CV stop (the stopping study's
e_stop_median of the criterion cv at one threshold, with how many runs it fired in; population solvers
only) and the rank-sum test against the baseline. Numbers are copied from the report's CSV files
(nothing is computed here but formatting); solver labels are the suite file's spellings, matched to
the canonical specs by their order in the manifest.

    scripts/headline_table.py RUN_STORE REPORT_DIR [--target-index I] [--cv-threshold T]

--target-index: which target of each problem's ladder (0 = the easiest; default 2, i.e. 1.01 f* for the
default ladder f* (1 + 10^k), k = 0..-4). "no test": the baseline did not run on the problem, or one side
has no feasible run.
--cv-threshold: the CV stop's threshold (default 1e-4, the paper preset's cv_tol, docs/firefly.md).
"n/a" in that column: the solver logs no generations (not a population method).
"""
import csv
import json
import os
import sys
import tomllib


def main():
    store, report = sys.argv[1], sys.argv[2]
    ti = int(sys.argv[sys.argv.index("--target-index") + 1]) if "--target-index" in sys.argv else 2
    cv = float(sys.argv[sys.argv.index("--cv-threshold") + 1]) if "--cv-threshold" in sys.argv else 1e-4
    manifest = json.load(open(os.path.join(store, "manifest.json")))
    with open(manifest["suite_file"], "rb") as f:
        suite = tomllib.load(f)
    labels = {}
    problem_labels = {}  # canonical spec -> the suite file's spelling
    for written, resolved in zip(suite["problems"], manifest["suite"]["problems"]):
        problem_labels[resolved["spec"]] = written["spec"]
        for w, c in zip(written.get("solvers", suite.get("solvers", [])), resolved["solvers"]):
            labels[c] = w
    rows = list(csv.DictReader(open(os.path.join(report, "summary.csv"))))
    targets = {}
    for t in csv.DictReader(open(os.path.join(report, "summary_targets.csv"))):
        targets.setdefault((t["problem"], t["solver"]), []).append(t)
    cv_stop = {}
    for t in csv.DictReader(open(os.path.join(report, "stopping.csv"))):
        if t["criterion"] == "cv" and abs(float(t["threshold"]) - cv) <= 1e-12 * cv:
            cv_stop.setdefault((t["problem"], t["solver"]), t)  # target-independent: the first row
    base = {(b["problem"], b["solver"]): b for b in csv.DictReader(open(os.path.join(report, "summary_baseline.csv")))}
    baseline = next(iter(base.values()))["baseline"] if base else None
    g = lambda v: f"{float(v):.4g}" if v not in ("", None) else "n/a"
    out = []
    problem = None
    for r in rows:
        if r["problem"] != problem:
            problem = r["problem"]
            out += ["", f"`{problem_labels.get(problem, problem.split(':')[0])}` ({problem.count(',') + 1} options, see the report)", "",
                    "| solver | feasible / runs | median f [IQR] | success at target | ERT [evals] | median eval. equiv. "
                    f"| evals to CV stop ({cv:g}), fired | vs baseline: p Holm, A |",
                    "|---|---|---|---|---|---|---|---|"]
        ts = sorted(targets.get((r["problem"], r["solver"]), []), key=lambda t: -float(t["target"]))
        t = ts[ti] if len(ts) > ti else None
        med = g(r["f_median"])
        if r["f_median_marked_best"] == "true":
            med = f"**{med}**"
        b = base.get((r["problem"], r["solver"]))
        c = cv_stop.get((r["problem"], r["solver"]))
        cv_text = f"{g(c['e_stop_median'])}, {c['fired']}/{c['runs']}" if c else "n/a"
        out.append(f"| `{labels.get(r['solver'], r['solver'])}` | {r['feasible']} / {r['runs']} | {med} [{g(r['f_iqr'])}] | " +
                   (f"{t['successes']}/{t['runs']} at {g(t['target'])} [{float(t['wilson95_lower']):.2f}, {float(t['wilson95_upper']):.2f}]"
                    if t else "n/a") + f" | {g(t['ert_evaluations']) if t and t['ert_evaluations'] != 'inf' else 'inf'} | "
                   f"{g(r['evaluation_equivalents_median'])} | {cv_text} | " +
                   (f"{float(b['p_holm']):.2g}, {float(b['a_vargha_delaney']):.2f}" if b
                    else "baseline" if r["solver"] == baseline else "no test") + " |")
    print("\n".join(out))


main()
