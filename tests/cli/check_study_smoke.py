#!/usr/bin/python3
"""The smoke variant of the headline study (bench/suites/study.toml): the same problems and solvers,
one repetition, a tiny budget. Checks, against the suite file (read here with tomllib) and against
independent simulations, never against numbers the runner printed:

    check_study_smoke.py TUNEBENCH STUDY_TOML WORKDIR [--all-solvers]

- the variant is study.toml with repetitions = 1, every evaluation-equivalent budget divided by 25
  (at least 20) and, unless --all-solvers is given, only the study's solvers in SMOKE_SOLVERS (one or
  two of each family: what the checks below need, a population and a gradient solver on every problem;
  ctest's cli.study_smoke; the variant with all 14 is cli.study_smoke_all_solvers, labelled slow);
  runs.csv has one row per problem x solver pair the variant lists;
- every run with a best point carries the held-out score (heldout_* metrics, finite, nominal <= worst,
  mean <= worst);
- every feasible wide-box answer with f < 1 mm (poly7, TCH and the noisy instance) re-simulated with RK4
  at a fixed 1e-5 s step has an RMS error within 1e-3 (relative) of the f the run reported: no solver
  may exploit integration error (check_study_answers.py, the same check of the committed study, run on
  this store; at least 10 answers);
- a robust run's held-out score equals `tunebench robustness` at its answer;
- `scripts/headline_table.py --findings` on the store's report: its counts (problems where the best
  population method's success rate at 1.01 f* is above, equal to or below the best gradient solver's;
  Firefly's successes summed over the problems; the highest rate) equal those recomputed here from
  runs.csv (f* = the best feasible f_best of the problem, success = feasible and f_best <= 1.01 f*);
- --findings' third sentence (robust against nominal tuning on the held-out plants): its counts of solvers
  with a lower and a higher held-out mean RMS error, recomputed from runs.csv;
- the headline table's held-out column: per problem, the solvers' medians of heldout_mean_rms_error_m over
  their feasible runs, recomputed from runs.csv.
Exits 1 with every problem found.
"""
import csv
import json
import math
import re
import os
import shutil
import statistics
import subprocess
import sys
import tomllib

problems = []

# The study's solvers kept by the smoke variant: Firefly's defaults and the paper's preset, a pagmo
# population method, a derivative-free global NLopt method, and two gradient solvers with restarts.
SMOKE_SOLVERS = ["firefly", "firefly:preset=paper", "pagmo:algorithm=de", "nlopt:algorithm=GN_ISRES",
                 "restarts:solver=nlopt:algorithm=LD_SLSQP;scale=box", "restarts:solver=ipopt"]


def check(cond, what):
    if not cond:
        problems.append(what)


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise ValueError(v)


def smoke_budget(b):
    out = dict(b)
    if "evaluation_equivalents" in out:
        out["evaluation_equivalents"] = max(20, out["evaluation_equivalents"] // 25)
    return out


def main():
    tunebench, study_path, work = sys.argv[1:4]
    all_solvers = "--all-solvers" in sys.argv[4:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(study_path, "rb") as f:
        study = tomllib.load(f)
    keep = lambda solvers: solvers if all_solvers else [s for s in solvers if s in SMOKE_SOLVERS]
    if not all_solvers:
        missing = [s for s in SMOKE_SOLVERS if s not in study["solvers"]]
        check(not missing, f"SMOKE_SOLVERS not in {study_path}: {missing}")
        study["solvers"] = keep(study["solvers"])
        for p in study["problems"]:
            if "solvers" in p:
                p["solvers"] = keep(p["solvers"])
    lines = [f'name = "study_smoke"', f"seed = {study['seed']}", "repetitions = 1",
             f"solvers = {toml_value(study['solvers'])}", "", "[budget]"]
    for k, v in smoke_budget(study["budget"]).items():
        lines.append(f"{k} = {toml_value(v)}")
    for p in study["problems"]:
        lines += ["", "[[problems]]"]
        for k, v in p.items():
            lines.append(f"{k} = {toml_value(smoke_budget(v) if k == 'budget' else v)}")
    suite = os.path.join(work, "study_smoke.toml")
    with open(suite, "w") as f:
        f.write("\n".join(lines) + "\n")
    store = os.path.join(work, "store")
    r = subprocess.run([tunebench, "run", suite, "--out", store, "--threads", "2"], capture_output=True, text=True)
    check(r.returncode == 0, f"tunebench run exit {r.returncode}: {r.stderr[-2000:]}")
    if r.returncode != 0:
        return

    with open(os.path.join(store, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    expected = 0
    for p in study["problems"]:
        expected += len(p.get("solvers", study["solvers"]))
    check(len(rows) == expected, f"runs.csv has {len(rows)} rows, the suite lists {expected} pairs")

    for row in rows:
        run = json.load(open(os.path.join(store, "runs", row["run_id"] + ".json")))
        spec, solver = run["problem"], run["solver"]
        m = run["metrics"]
        if run["x"]:
            h = [m.get(k) for k in ("heldout_nominal_rms_error_m", "heldout_mean_rms_error_m",
                                    "heldout_worst_rms_error_m", "heldout_diverged")]
            ok = all(isinstance(v, (int, float)) and math.isfinite(v) for v in h)
            check(ok, f"{spec} / {solver}: held-out score missing or not finite: {h}")
            if ok:
                check(h[0] <= h[2] and h[1] <= h[2], f"{spec} / {solver}: held-out nominal/mean above worst: {h}")
        gains = ",".join(repr(v) for v in run["x"])
        if "objective=mean" in spec and run["x"]:
            # The problem's accuracy target: 1e-3 relative for the wide box (sim.rtol=0, docs/stage2.md).
            rtol = "0.001" if "bounds=wide" in spec else "0.0001"
            s = subprocess.run([tunebench, "robustness", "--trajectory", "poly7", "--gains", gains, "--json",
                                "--set", "sim.rtol=" + rtol], capture_output=True, text=True)
            check(s.returncode == 0, f"robustness exit {s.returncode}: {s.stderr[-500:]}")
            if s.returncode == 0:
                j = json.loads(s.stdout)
                for key, name in (("nominal_m", "heldout_nominal_rms_error_m"), ("mean_m", "heldout_mean_rms_error_m"),
                                  ("worst_m", "heldout_worst_rms_error_m"), ("diverged", "heldout_diverged")):
                    check(j[key] == m[name], f"{spec} / {solver}: {name} {m[name]!r} != robustness {key} {j[key]!r}")
    # The re-simulation check of the committed study, on this store: with one repetition it re-simulates
    # every solver's answer on every wide-box instance.
    answers = subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                               "check_study_answers.py"),
                              tunebench, store, os.path.join(work, "answers")], capture_output=True, text=True)
    check(answers.returncode == 0, f"check_study_answers.py exit {answers.returncode}:\n{answers.stdout[-3000:]}"
                                   f"{answers.stderr[-1000:]}")
    m = re.search(r"^ok: (\d+) answers re-simulated$", answers.stdout, re.M)
    wide_checked = int(m.group(1)) if m else 0
    check(wide_checked >= 10, f"only {wide_checked} wide-box answers were re-simulated")
    check_findings(tunebench, study_path, store, os.path.join(work, "report"), rows)
    print(f"study smoke: {len(rows)} runs, {wide_checked} wide-box answers re-simulated with RK4 at 1e-5 s")



def check_findings(tunebench, study_path, store, report, rows):
    r = subprocess.run([tunebench, "report", store, "--out", report, "--baseline", "firefly"], capture_output=True,
                       text=True)
    check(r.returncode == 0, f"tunebench report exit {r.returncode}: {r.stderr[-2000:]}")
    script = os.path.join(os.path.dirname(os.path.abspath(study_path)), "..", "..", "scripts", "headline_table.py")
    r = subprocess.run(["/usr/bin/python3", script, store, report, "--findings"], capture_output=True, text=True)
    check(r.returncode == 0, f"headline_table.py --findings exit {r.returncode}: {r.stderr[-2000:]}")
    if r.returncode != 0:
        return
    text = r.stdout
    # Families from the canonical specs of runs.csv (the script reads the suite file's spellings).
    population = lambda s: s.startswith(("firefly", "pagmo:", "nlopt:algorithm=GN_ISRES", "nlopt:algorithm=GN_ESCH",
                                         "nlopt:algorithm=GN_CRS2_LM"))
    gradient = lambda s: s.startswith(("restarts:solver=ipopt", "restarts:solver=ceres",
                                       "restarts:solver=nlopt:algorithm=LD_"))
    by_problem = {}
    for row in rows:
        by_problem.setdefault(row["problem"], []).append(row)
    above = same = below = 0
    totals = {}
    for problem, rs in by_problem.items():
        feasible = [float(x["f_best"]) for x in rs if x["feasible"] == "true"]
        check(feasible, f"{problem}: no feasible run in the smoke study")
        if not feasible:
            continue
        fstar = min(feasible)
        success = {}
        for x in rs:
            k = 1 if x["feasible"] == "true" and float(x["f_best"]) <= fstar * (1 + 1e-2) else 0
            success.setdefault(x["solver"], [0, 0])
            success[x["solver"]][0] += k
            success[x["solver"]][1] += 1
        for solver, (k, n) in success.items():
            totals.setdefault(solver, [0, 0])
            totals[solver][0] += k
            totals[solver][1] += n
        pop = [k / n for s, (k, n) in success.items() if population(s)]
        grad = [k / n for s, (k, n) in success.items() if gradient(s)]
        if pop and grad:
            above += max(pop) > max(grad)
            same += max(pop) == max(grad)
            below += max(pop) < max(grad)
    check(text.startswith("At 1.01 f* "), f"--findings: the target is not named 1.01 f*:\n{text}")
    want = (f"at a higher rate than the most successful gradient solver on {above} of the {above + same + below} "
            f"problems where both ran, at the same rate on {same} and at a lower rate on {below}")
    check(want in text, f"--findings: expected '{want}' in:\n{text}")
    firefly = sorted(tuple(v) for s, v in totals.items() if s.startswith("firefly"))
    said = sorted((int(k), int(n)) for k, n in re.findall(r"`firefly[^`]*` reached it in (\d+) of (\d+) runs", text))
    check(said == firefly, f"--findings: Firefly's successes {said}, recomputed {firefly}:\n{text}")
    top = max(k / n for k, n in totals.values())
    m = re.search(r"with the highest rate, `[^`]*`, in (\d+) of (\d+)", text)
    check(m is not None and int(m.group(1)) / int(m.group(2)) == top,
          f"--findings: highest rate recomputed {top}:\n{text}")
    check_heldout_column(script, study_path, store, report, by_problem)
    check_heldout_sentence(text, study_path, store, by_problem)


def canonical_specs(study_path, store):
    """The suite file's spelling of each problem -> its canonical spec in the store (by their order)."""
    with open(study_path, "rb") as f:
        written = [p["spec"] for p in tomllib.load(f)["problems"]]
    resolved = [p["spec"] for p in json.load(open(os.path.join(store, "manifest.json")))["suite"]["problems"]]
    return dict(zip(written, resolved))


def check_heldout_sentence(text, study_path, store, by_problem):
    """--findings' third sentence: robust (objective=mean) against nominal wide-box poly7 tuning, per solver
    that has a feasible run on both, by held-out mean RMS error (one repetition: the median is the run's)."""
    canonical = canonical_specs(study_path, store)
    robust = canonical["servo.stage2:trajectory=poly7,bounds=wide,objective=mean,tuning_samples=4"]
    nominal = canonical["servo.stage2:trajectory=poly7,bounds=wide,heldout=true"]
    value = lambda rs: {x["solver"]: float(x["metric.heldout_mean_rms_error_m"]) for x in rs
                        if x["feasible"] == "true" and x.get("metric.heldout_mean_rms_error_m", "") != ""}
    vr, vn = value(by_problem[robust]), value(by_problem[nominal])
    both = [s for s in vr if s in vn]
    lower = sum(vr[s] < vn[s] for s in both)
    higher = sum(vr[s] > vn[s] for s in both)
    want = f"for {lower} of the {len(both)} solvers that ran both and a higher one for {higher}"
    check(want in text, f"--findings: expected '{want}' in:\n{text}")


def check_heldout_column(script, study_path, store, report, by_problem):
    """The table's last column: per problem, the solvers' medians of heldout_mean_rms_error_m over their
    feasible runs (one run each here), as a multiset recomputed from runs.csv."""
    r = subprocess.run(["/usr/bin/python3", script, store, report], capture_output=True, text=True)
    check(r.returncode == 0, f"headline_table.py exit {r.returncode}: {r.stderr[-2000:]}")
    if r.returncode != 0:
        return
    canonical = canonical_specs(study_path, store)
    sections, current = {}, None
    for line in r.stdout.splitlines():
        m = re.match(r"^`([^`]+)` \(\d+ options", line)
        if m:
            current = canonical.get(m.group(1))
            check(current is not None, f"headline table: unknown problem {m.group(1)}")
            check(current in by_problem, f"headline table: {m.group(1)} has no runs")
            sections[current] = []
        elif current and line.startswith("| `"):
            sections[current].append(line.rstrip(" |").rsplit("| ", 1)[1].strip())
    check(set(sections) == set(by_problem), f"headline table sections {sorted(sections)} != runs.csv problems")
    g = lambda v: f"{v:.4g}"
    for problem, rs in by_problem.items():
        per_solver = {}
        for x in rs:
            if x["feasible"] == "true" and x.get("metric.heldout_mean_rms_error_m", "") != "":
                per_solver.setdefault(x["solver"], []).append(float(x["metric.heldout_mean_rms_error_m"]))
        want = sorted(g(statistics.median(v)) for v in per_solver.values())
        got = sorted(v for v in sections.get(problem, []) if v != "n/a")
        check(got == want, f"headline table, {problem}: held-out column {got}, runs.csv gives {want}")


main()
if problems:
    print("FAILED:\n  " + "\n  ".join(problems))
    sys.exit(1)
print("ok")
