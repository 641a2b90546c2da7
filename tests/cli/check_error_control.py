#!/usr/bin/env python3
"""The error control's verdicts and failure times at the stability edge, against classical RK4 at a
fixed 1e-6 s step (docs/servo-model.md, section 4).

    check_error_control.py TUNEBENCH

Each case is a gain set where an earlier error control was wrong (a diverging run reported stable, or a
failure time accepted because two coarse runs agreed relative to the cycle). For each, the default
simulation (the stage-2 problem's accuracy target: sim.rtol = 1e-3 off the paper box) must give

- the reference's verdict (completed or diverged),
- a failure time within sim.ttol = 1 ms of the reference's, and metrics within 1e-3 relative,
- or, where it cannot settle them, say so (`unresolved`), and then the stage-2 evaluation of the point
  is infeasible (an unresolved point is never counted feasible).

The reference is the same model under RK4 at 1e-6 s (`--set sim.scheme=rk4 --set sim.tol=0 --set
sim.max_step=1e-6`), independent of the error control; tests/reference checks the model itself against
an independent implementation.
"""
import json
import subprocess
import sys

TTOL_S = 1e-3
RTOL = 1e-3
REFERENCE = ["--set", "sim.scheme=rk4", "--set", "sim.tol=0", "--set", "sim.max_step=1e-6"]
METRICS = ("max_error_m", "rms_error_m", "rms_u_V", "max_abs_u_V", "max_flow_chamber1_m3s", "max_flow_chamber2_m3s")

# lhs 6 of the held-out set (problems/stage2/plant_variations.hpp): factors from `tunebench robustness --json`.
LHS6 = {"M": 1.1223728259518604, "beta": 1.2353547624944632, "Fc": 0.7406183755455577, "ps": 1.1550045706287415,
        "Kv": 1.1594126242714209}
NOMINAL = {"M": 10.0, "beta": 1e9, "Fc": 143.0, "ps": 5e6, "Kv": 1.886e-8}


def lhs6_settings():
    s = []
    for key in ("M", "beta", "Fc", "ps"):
        s += ["--set", f"plant.{key}={NOMINAL[key] * LHS6[key]!r}"]
    kv = NOMINAL["Kv"] * LHS6["Kv"]
    return s + ["--set", f"plant.Kv1={kv!r}", "--set", f"plant.Kv2={kv!r}"]


# name, trajectory, gains, extra settings, what the reference is known to do (a check of the reference
# too), and whether the default must settle the case (else it may also say unresolved). The first two
# are saturated, chattering runs whose failure needs 512 or more substeps per period to appear or to
# settle; a diverging run's refinement stops at 512 (it is never feasible either way).
CASES = [
    ("diverging run once reported stable", "poly7", (999.0486000219549, 9806.566886584546, 4.989809277245126), [],
     "diverges", False),
    ("chattering failure time", "poly7", (3.0462, 37615, 99.655), [], "diverges", False),
    ("TCH wide-box failure time", "tch", (20.36595052588999, 43061.01225713141, 153.8439102705463), [], "diverges",
     True),
    ("held-out plant lhs 6", "poly7", (377.39, 5788.67, 626.16), lhs6_settings(), "diverges", True),
    ("TCH wide-box answer once unconverged", "tch", (1018.36, 5754.49, 225.03), [], "completes", True),
    # Three coarse runs agree on a failure time, but their margin to p = 0 at an earlier oscillation
    # trough is not settled: the finer runs fail there (5 ms, 4 ms and 55 ms earlier).
    ("earlier trough, early failure", "poly7", (1927.196045, 46806.11472, 2807.44239), [], "diverges", True),
    ("earlier trough", "poly7", (1423.00105, 10565.91741, 1215.410634), [], "diverges", True),
    ("earlier trough, TCH", "tch", (598.4862037092934, 22364.308127737564, 214.5657274440826), [], "diverges", True),
]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
    return cond


def simulate(exe, traj, gains, settings):
    r = subprocess.run([exe, "simulate", "--trajectory", traj, "--gains", ",".join(repr(g) for g in gains), "--json"]
                       + settings, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise SystemExit(f"tunebench simulate exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def stage2_feasible(exe, traj, gains, settings):
    keys = [s for s in settings if s != "--set"]
    spec = f"servo.stage2:trajectory={traj},bounds=wide" + "".join("," + k for k in keys)
    r = subprocess.run([exe, "evaluate", "--problem", spec, "--x", ",".join(repr(g) for g in gains), "--json"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"tunebench evaluate exit {r.returncode}: {r.stderr}")
    j = json.loads(r.stdout)
    return j["feasible"], j


def main():
    exe = sys.argv[1]
    print(f"{'case':40s} {'reference':>22s} {'default':>22s} {'|dt| [s]':>9s} {'metric':>8s}  status")
    for name, traj, gains, settings, expected, must_settle in CASES:
        ref = simulate(exe, traj, gains, settings + REFERENCE)
        run = simulate(exe, traj, gains, settings + ["--set", f"sim.rtol={RTOL}"])
        check(ref["failed"] == (expected == "diverges"), f"{name}: the reference no longer {expected}")
        unresolved = run["integration"]["unresolved"]
        same_verdict = run["failed"] == ref["failed"]
        dt = abs(run["failure_time_s"] - ref["failure_time_s"]) if run["failed"] and ref["failed"] else 0.0
        dm = 0.0
        if not run["failed"] and not ref["failed"]:
            dm = max(abs(run[k] - ref[k]) / abs(ref[k]) for k in METRICS)
        settled = same_verdict and dt <= TTOL_S and dm <= RTOL
        status = "ok" if settled and not unresolved else ("unresolved" if unresolved else "WRONG")
        check(not (must_settle and unresolved), f"{name}: unresolved, the error control settled it before")
        if not unresolved:
            check(same_verdict, f"{name}: verdict {'diverged' if run['failed'] else 'completed'}, the reference "
                                f"{'diverged' if ref['failed'] else 'completed'}")
            check(dt <= TTOL_S, f"{name}: failure time {run['failure_time_s']} s, the reference {ref['failure_time_s']} s")
            check(dm <= RTOL, f"{name}: metrics {dm:.3g} relative from the reference")
        else:
            feasible, ev = stage2_feasible(exe, traj, gains, settings)
            check(ev.get("unresolved") is True, f"{name}: simulate says unresolved, the stage-2 evaluation does not")
            check(not feasible, f"{name}: unresolved, yet the stage-2 evaluation is feasible")
        def verdict(j):
            return f"diverged {j['failure_time_s']:.6f} s" if j["failed"] else "completed"
        print(f"{name:40s} {verdict(ref):>22s} {verdict(run):>22s} {dt:9.2e} {dm:8.1e}  {status}")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print("ok")


if __name__ == "__main__":
    main()
