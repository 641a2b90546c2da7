#!/usr/bin/python3
"""The committed headline study (results/study/runs) exploits no integration error: on every wide-box
instance of the store (bounds=wide, robust objective excepted), each solver's best feasible answer with
f < 1 mm, re-simulated with RK4 at a fixed 1e-5 s step (`tunebench simulate`, the instance's sensor
settings passed on), has an RMS error within 1e-3 (relative) of the f its run reported. Answers with
errors of centimetres are left out as in cli.study_smoke (saturated, chattering loops where no
integration meets 1e-3: docs/servo-model.md, "Measured accuracy").

    check_study_answers.py TUNEBENCH RUN_STORE WORKDIR

Reads the run files present, so it also checks a store that is still being computed. Exits 1 with every
answer that disagrees, or when no answer was checked.
"""
import json
import os
import shutil
import subprocess
import sys


def main():
    tunebench, store, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    best = {}  # (problem, solver) -> run
    folder = os.path.join(store, "runs")
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".json"):
            continue
        run = json.load(open(os.path.join(folder, name)))
        options = run["problem"].split(":", 1)[1].split(",")
        if "bounds=wide" not in options or "objective=mean" in options or not run["feasible"] or not run["x"] \
                or run["f"] >= 1e-3:
            continue
        key = (run["problem"], run["solver"])
        if key not in best or run["f"] < best[key]["f"]:
            best[key] = run
    stage1 = os.path.join(work, "stage1_firefly_seed1.json")
    failures, checked = [], 0
    for (problem, solver), run in sorted(best.items()):
        options = problem.split(":", 1)[1].split(",")
        if "trajectory=poly7" in options:
            trajectory = "poly7"
        elif "trajectory=tch" in options and "stage1=firefly" in options and "stage1_seed=1" in options:
            if not os.path.exists(stage1):
                subprocess.run([tunebench, "solve", "--problem", "servo.stage1", "--solver", "firefly", "--seed", "1",
                                "--save", stage1], check=True, capture_output=True)
            trajectory = stage1
        else:
            failures.append(f"{problem.split(',plant.')[0]}: a trajectory this check cannot rebuild")
            continue
        cmd = [tunebench, "simulate", "--trajectory", trajectory, "--gains", ",".join(repr(v) for v in run["x"]),
               "--json", "--set", "sim.scheme=rk4", "--set", "sim.max_step=1e-5"]
        for item in options:
            if item.startswith("sensor."):
                cmd += ["--set", item]
        s = subprocess.run(cmd, capture_output=True, text=True)
        label = (",".join([problem.split(",plant.")[0]] + [o for o in options if o.startswith("sensor.")]) +
                 f" / {','.join(solver.split(',')[:2])} (run {run['run_id']})")
        if s.returncode != 0:
            failures.append(f"{label}: simulate exit {s.returncode}: {s.stderr[-300:]}")
            continue
        fine = json.loads(s.stdout)["rms_error_m"]
        rel = abs(fine - run["f"]) / fine
        checked += 1
        print(f"{label}: reported {run['f']:.7g} m, RK4 at 1e-5 s {fine:.7g} m ({rel:.1e})")
        if not rel <= 1e-3:
            failures.append(f"{label}: reported f {run['f']!r}, RK4 at 1e-5 s gives {fine!r} ({rel:.2e} relative)")
    if checked == 0:
        failures.append(f"{store}: no wide-box answer to check")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print(f"ok: {checked} answers re-simulated")


main()
