#!/usr/bin/env python3
"""The accuracy table of docs/servo-model.md, section 4 ("Measured accuracy"): the default error
control against classical RK4 at a fixed 1e-6 s step, over samples of the paper box, the wide box, the
stability edge, the sensor instance, held-out plant variations and the points three solvers visited.

    python3 scripts/error_control_accuracy.py build/bench/tunebench [--only GROUP] > table.md

Every simulation goes through `tunebench simulate --gains-file` (SIMD batches), once with the default
settings (sim.rtol 1e-4 in the paper box, 1e-3 elsewhere, as stage 2 picks them) and once with
`sim.scheme=rk4, sim.tol=0, sim.max_step=1e-6`. The samples are drawn here with Python's random module
from fixed seeds; the visited points are scripts/data/wide_box_visited_gains.txt. About 15 minutes on
2 cores.
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = ["sim.scheme=rk4", "sim.tol=0", "sim.max_step=1e-6"]
METRICS = ("max_error_m", "rms_error_m", "rms_u_V", "max_abs_u_V", "max_flow_chamber1_m3s", "max_flow_chamber2_m3s")
SENSOR = ["sensor.quantum=1e-6", "sensor.noise_y=1e-6", "sensor.noise_p=2e4"]
WIDE = ((1, 2000), (100, 50000), (1, 3000))
POLY7_OPT, TCH_OPT, EMPIRICAL = (44.70, 5670.5, 617.1), (196.97, 7213.2, 771.15), (200.0, 5000.0, 150.0)


def log_uniform(rng):
    return tuple(math.exp(rng.uniform(math.log(a), math.log(b))) for a, b in WIDE)


def paper_point(rng):
    return (rng.uniform(15, 250), rng.uniform(500, 4100), rng.uniform(30, 350))


def held_out_plants(exe):
    """The 31 held-out plants as plant.* settings, from `tunebench robustness --json`."""
    j = json.loads(subprocess.run([exe, "robustness", "--gains", "200,5000,150", "--json"], capture_output=True,
                                  text=True, check=True).stdout)
    nominal = {"M": 10.0, "beta": 1e9, "Fc": 143.0, "ps": 5e6, "Kv": 1.886e-8}
    plants = []
    for p in j["plants"]:
        f = p["factors"]
        s = [f"plant.{k}={nominal[k] * f[k]!r}" for k in ("M", "beta", "Fc", "ps")]
        kv = nominal["Kv"] * f["Kv"]
        plants.append((p["label"], s + [f"plant.Kv1={kv!r}", f"plant.Kv2={kv!r}"]))
    return plants


def batches(exe):
    """(group, trajectory, settings, rtol, gain sets): one `simulate --gains-file` call each."""
    out = []
    rng = random.Random(3)
    out.append(("paper box (poly7 30 + TCH 15)", "poly7", [], 1e-4, [paper_point(rng) for _ in range(30)]))
    out.append(("paper box (poly7 30 + TCH 15)", "tch", [], 1e-4, [paper_point(rng) for _ in range(15)]))
    rng = random.Random(7)
    out.append(("wide box, log-uniform (poly7 120 + TCH 50)", "poly7", [], 1e-3, [log_uniform(rng) for _ in range(120)]))
    out.append(("wide box, log-uniform (poly7 120 + TCH 50)", "tch", [], 1e-3, [log_uniform(rng) for _ in range(50)]))
    rng = random.Random(8)
    out.append(("wide box, uniform (poly7 40)", "poly7", [], 1e-3,
                [tuple(rng.uniform(a, b) for a, b in WIDE) for _ in range(40)]))
    edge = "stability edge (17)"
    out.append((edge, "poly7", [], 1e-3, [tuple(k * g for g in POLY7_OPT) for k in (1.2, 1.3, 1.35, 1.38, 1.39, 1.4)]
                + [(POLY7_OPT[0] * k, POLY7_OPT[1], POLY7_OPT[2]) for k in (10.0, 10.9, 11.0)]
                + [(POLY7_OPT[0], POLY7_OPT[1] * k, POLY7_OPT[2]) for k in (1.9, 1.96, 2.0)]))
    out.append((edge, "tch", [], 1e-3, [tuple(k * g for g in TCH_OPT) for k in (1.005, 1.01, 1.011, 1.02, 1.05)]))
    rng = random.Random(11)
    near = [tuple(x * rng.uniform(0.9, 1.1) for x in POLY7_OPT) for _ in range(12)]
    out.append(("sensor instance (21)", "poly7", SENSOR, 1e-3, [POLY7_OPT] + near + [log_uniform(rng) for _ in range(8)]))
    for k, (label, plant) in enumerate(held_out_plants(exe)):
        out.append(("held-out plant variations (53)", "poly7", plant, 1e-3,
                    [POLY7_OPT] + ([EMPIRICAL] if k % 3 == 0 else [])))
        if k % 3 == 0:
            out.append(("held-out plant variations (53)", "tch", plant, 1e-3, [TCH_OPT]))
    visited = []
    for line in open(os.path.join(HERE, "data", "wide_box_visited_gains.txt")):
        if line.strip() and not line.startswith("#"):
            visited.append(tuple(float(v) for v in line.split()))
    out.append(("points visited by DE, CMA-ES, COBYLA (709)", "poly7", [], 1e-3, visited))
    return out


def simulate(exe, traj, settings, gains):
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        for g in gains:
            f.write(" ".join(repr(v) for v in g) + "\n")
        name = f.name
    cmd = [exe, "simulate", "--trajectory", traj, "--gains-file", name]
    for s in settings:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    os.unlink(name)
    lines = [json.loads(line) for line in r.stdout.splitlines() if line.startswith("{")]
    runs = [j for j in lines if "integration" in j]
    if len(runs) != len(gains):
        raise SystemExit(f"simulate gave {len(runs)} results for {len(gains)} gain sets: {r.stderr[-500:]}")
    return runs


def main():
    exe = sys.argv[1]
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    stats = {}
    for group, traj, settings, rtol, gains in batches(exe):
        if only and not group.startswith(only):
            continue
        ref = simulate(exe, traj, settings + REFERENCE, gains)
        run = simulate(exe, traj, settings + [f"sim.rtol={rtol}"], gains)
        s = stats.setdefault(group, {"n": 0, "done": 0, "worst": 0.0, "failed": 0, "worst_t": 0.0, "verdict": 0,
                                     "unresolved": 0, "substeps": 0.0, "seconds": 0.0})
        for a, b in zip(run, ref):
            s["n"] += 1
            s["substeps"] += a["integration"]["substeps_total"] / max(a["samples_planned"] - 1, 1)
            s["seconds"] += a["sim_seconds"]
            if a["integration"]["unresolved"]:
                s["unresolved"] += 1
            elif a["failed"] != b["failed"]:
                s["verdict"] += 1
            elif a["failed"]:
                s["failed"] += 1
                s["worst_t"] = max(s["worst_t"], abs(a["failure_time_s"] - b["failure_time_s"]))
            else:
                s["done"] += 1
                s["worst"] = max(s["worst"], max(abs(a[k] - b[k]) / abs(b[k]) for k in METRICS))
        print(f"{group}: {s['n']} done", file=sys.stderr)
    print("| sample | gain sets | settled, completed | worst deviation | settled, diverged | worst failure-time error [ms] "
          "| wrong verdicts | unresolved | mean substeps per period (all runs) | mean CPU [ms] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for g, s in stats.items():
        t = f"{1e3 * s['worst_t']:.2f}" if s["failed"] else ""
        print(f"| {g} | {s['n']} | {s['done']} | {s['worst']:.1e} | {s['failed']} | {t} | {s['verdict']} | "
              f"{s['unresolved']} | {s['substeps'] / s['n']:.1f} | {1e3 * s['seconds'] / s['n']:.1f} |")


if __name__ == "__main__":
    main()
