#!/usr/bin/python3
"""ctest reference.simulate_matches_independent_model: the project's `tunebench simulate` against the
independent model of servo_reference.py (its results stored in values.json).

    check_against_reference.py TUNEBENCH [--cases cases.json] [--values values.json] [--set NAME=VALUE ...]

For every case of cases.json it runs

    TUNEBENCH simulate --trajectory poly7 --gains Kp,Kd,lambda [--set rig.X=V] [--set plant.X=V]
              [--set controller.X=V] [--set sensor.quantum=V] [--set <project_set>] --json

and requires, against values.json: the same verdict (failed or not), the failure time within
failure_time_tolerance_s (1 ms), and every metric within the relative tolerance of the case's class
(cases.json "tolerances": 1e-4 paper box and plant variations, 1e-3 wide box and sensor; diverging runs
are checked on verdict and failure time, their metrics, taken over the samples before a chaotic
failure, only loosely). Extra --set options go to the project only, after the case's own: a scratch run
with e.g. --set plant.Fc=150 must make this check fail (the test of the test).

Prints a table of the worst deviation per case; exit status 0 when every case passes, 1 otherwise.
"""

import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

METRICS = ("max_error_m", "rms_error_m", "rms_u_V", "max_abs_u_V", "max_flow_chamber1_m3s",
           "max_flow_chamber2_m3s", "p1_min_Pa", "p1_max_Pa", "p2_min_Pa", "p2_max_Pa")
PHYSICS_KEYS = ("gains", "rig", "plant", "controller", "sensor")


def num(x):
    return repr(float(x))


def project_command(exe, case, extra_sets):
    """The project's command for a case; an extra NAME=VALUE replaces the case's own setting of NAME
    (the program refuses a key given twice)."""
    sets = []
    for group in ("rig", "plant", "controller", "sensor"):
        for sym, val in case.get(group, {}).items():
            sets.append(f"{group}.{sym}={num(val)}")
    sets += case.get("project_set", [])
    extra_keys = {s.split("=", 1)[0] for s in extra_sets}
    sets = [s for s in sets if s.split("=", 1)[0] not in extra_keys] + list(extra_sets)
    cmd = [exe, "simulate", "--trajectory", "poly7", "--gains", ",".join(num(g) for g in case["gains"])]
    for s in sets:
        cmd += ["--set", s]
    return cmd + ["--json"]


def rel(a, b):
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(b), 1e-300)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tunebench")
    ap.add_argument("--cases", default=os.path.join(HERE, "cases.json"))
    ap.add_argument("--values", default=os.path.join(HERE, "values.json"))
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="extra option for the project only (scratch runs of a deliberate error)")
    ap.add_argument("--only", action="append", default=[], help="run only these case names")
    a = ap.parse_args(argv)

    with open(a.cases) as f:
        spec = json.load(f)
    with open(a.values) as f:
        values = json.load(f)
    tolerances = spec["tolerances"]
    t_tol = float(spec["failure_time_tolerance_s"])
    problems = []
    rows = []
    for case in spec["cases"]:
        name = case["name"]
        if a.only and name not in a.only:
            continue
        ref = values["cases"].get(name)
        definition = {k: case[k] for k in PHYSICS_KEYS if k in case}
        if ref is None or ref.get("definition") != definition:
            problems.append(f"{name}: values.json is stale (no entry, or a different definition); "
                            f"regenerate it: {values['header']['command']}")
            rows.append((name, case["class"], "-", "STALE", float("nan"), "", "", "FAIL"))
            continue
        cmd = project_command(a.tunebench, case, a.set)
        run = subprocess.run(cmd, capture_output=True, text=True)
        # Exit status 0 for a completed run, 3 for a failed simulation whose data are still printed
        # (README.md, "Exit status"); anything else is an error of the program or of the command.
        got = None
        if run.returncode in (0, 3):
            try:
                got = json.loads(run.stdout)
            except json.JSONDecodeError:
                pass
        if got is None or run.returncode != (3 if got.get("failed") else 0):
            problems.append(f"{name}: exit status {run.returncode}: {' '.join(cmd)}\n{run.stderr.strip()}")
            rows.append((name, case["class"], "-", "ERROR", float("nan"), "", "", "FAIL"))
            continue
        tol = float(tolerances[case["class"]])
        ok = True
        worst_key, worst = "", 0.0
        for k in METRICS:
            d = rel(float(got[k]), float(ref[k]))
            if d > worst or not worst_key:
                worst_key, worst = k, d
            if not d <= tol:
                ok = False
                problems.append(f"{name}: {k} = {got[k]!r} (project) vs {ref[k]!r} (reference): "
                                f"relative deviation {d:.3g} > {tol:g}")
        verdict = f"{'failed' if got['failed'] else 'ok'}/{'failed' if ref['failed'] else 'ok'}"
        if bool(got["failed"]) != bool(ref["failed"]):
            ok = False
            problems.append(f"{name}: failed = {got['failed']} (project, {got.get('failure_reason', '')!r}) "
                            f"vs {ref['failed']} (reference, {ref.get('failure_reason', '')!r})")
        dt = ""
        if got["failed"] and ref["failed"]:
            d_t = abs(float(got["failure_time_s"]) - float(ref["failure_time_s"]))
            dt = f"{d_t:.2e}"
            if not d_t <= t_tol:
                ok = False
                problems.append(f"{name}: failure time {got['failure_time_s']!r} s (project) vs "
                                f"{ref['failure_time_s']!r} s (reference): {d_t:.3g} s > {t_tol:g} s")
        samples = f"{got['samples_done']}/{ref['samples_done']}"
        rows.append((name, case["class"], f"{tol:g}", worst_key, worst, dt, f"{verdict} {samples}",
                     "ok" if ok else "FAIL"))

    print(f"{'case':28s} {'class':16s} {'tol':>6s} {'worst metric':22s} {'rel. dev.':>9s} "
          f"{'|dt_fail| s':>11s}  {'verdict, samples (project/reference)':36s} result")
    for name, cls, tol, key, dev, dt, verdict, res in rows:
        print(f"{name:28s} {cls:16s} {tol:>6s} {key:22s} {dev:9.2e} {dt:>11s}  {verdict:36s} {res}")
    if a.set:
        print("extra project options: " + " ".join(a.set))
    if problems:
        print(f"\n{len(problems)} disagreement(s) with the independent model:")
        for p in problems:
            print("  " + p)
        return 1
    print(f"\nall {len(rows)} cases agree with the independent model "
          f"(values.json of {values['header']['date']}, SciPy {values['header']['scipy']})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
