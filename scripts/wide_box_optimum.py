#!/usr/bin/python3
"""Where the wide box's optimum lies (servo.stage2:bounds=wide), whether it is interior, and how close
it is to the loop's stability boundary. Every number comes from the tunebench program:

    scripts/wide_box_optimum.py TUNEBENCH OUT_DIR [--seeds N] [--budget B]
    scripts/wide_box_optimum.py TUNEBENCH OUT_DIR --from-store RUN_STORE

1. For poly7 and TCH: `tunebench solve` with pagmo CMA-ES and with Firefly (defaults), seeds 1..N,
   budget B evaluations each; the best feasible answer of all is the optimum found. With --from-store,
   no solving: the candidates are the runs of a run store (e.g. results/study/runs) on the suite's
   nominal wide-box instance of that trajectory (options bounds=wide and the trajectory's, heldout=true
   allowed, nothing else: no sensor noise, no robust objective), read from the store's run files; the
   table lists the best ten runs.
2. Interior: the distance of each gain from its bounds, relative to the box width (log scale).
3. Local check: f at the optimum with each gain alone scaled by 1 -+ 1 % (f must not be lower there).
4. Stability margin: for each gain alone, and for all three scaled together, the smallest factor s > 1
   (and the largest s < 1) at which the closed loop diverges within the cycle, by bisection on log s
   to 0.1 % (`tunebench simulate`; a run that fails is unstable), or "stable to the bound" if the box
   bound is reached first.
Writes OUT_DIR/optimum.json and OUT_DIR/optimum.md (with the command line). The TCH simulations read
the stage-1 result that `tunebench solve --problem servo.stage1 --solver firefly --seed 1` saves (the
problem's stage1=firefly,stage1_seed=1); the re-simulated f of the optimum shows that they agree.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib

LOWER = [1.0, 100.0, 1.0]
UPPER = [2000.0, 50000.0, 3000.0]
NAMES = ["Kp [1/s]", "Kd [N s/m]", "lambda [1/s]"]


def solve(exe, problem, solver, seed, budget):
    r = subprocess.run([exe, "solve", "--problem", problem, "--solver", solver, "--seed", str(seed), "--budget",
                        str(budget), "--json"], capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise SystemExit(f"solve failed: {r.stderr}")
    return json.loads(r.stdout)


def simulate(exe, trajectory, gains):
    r = subprocess.run([exe, "simulate", "--trajectory", trajectory, "--gains", ",".join(repr(g) for g in gains),
                        "--json"], capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise SystemExit(f"simulate failed: {r.stderr}")
    return json.loads(r.stdout)


def stable(exe, trajectory, gains):
    return not simulate(exe, trajectory, gains)["failed"]


def margin(exe, trajectory, x, axes, direction):
    """Smallest factor s (direction +1: s > 1; -1: s < 1) at which scaling the gains in `axes` by s makes
    the loop diverge; None when the box bound comes first."""
    limit = min((UPPER[i] if direction > 0 else LOWER[i]) / x[i] for i in axes)

    def at(s):
        return [x[i] * s if i in axes else x[i] for i in range(3)]

    if stable(exe, trajectory, at(limit)):
        return None
    lo, hi = 0.0, math.log(limit)  # stable at lo (the optimum), unstable at hi
    while abs(hi - lo) > math.log(1.001):
        mid = 0.5 * (lo + hi)
        if stable(exe, trajectory, at(math.exp(mid))):
            lo = mid
        else:
            hi = mid
    return math.exp(hi)


def store_runs(store, trajectory):
    """The feasible-or-not answers of a run store's runs on its nominal wide-box instance of `trajectory`."""
    manifest = json.load(open(os.path.join(store, "manifest.json")))
    with open(manifest["suite_file"], "rb") as f:
        written = [p["spec"] for p in tomllib.load(f)["problems"]]
    want = {"poly7": {"trajectory=poly7", "bounds=wide"}, "tch": {"stage1=firefly", "stage1_seed=1", "bounds=wide"}}[trajectory]
    matches = [(w, resolved["spec"]) for w, resolved in zip(written, manifest["suite"]["problems"])
               if ":" in w and set(w.split(":", 1)[1].split(",")) - {"heldout=true", "trajectory=tch"} == want]
    if len(matches) != 1:
        raise SystemExit(f"{store}: {len(matches)} nominal wide-box {trajectory} instances in its suite (need one)")
    label, spec = matches[0]
    runs = []
    folder = os.path.join(store, "runs")
    for name in sorted(os.listdir(folder)):
        if name.endswith(".json"):
            j = json.load(open(os.path.join(folder, name)))
            if j["problem"] == spec and j.get("x"):
                runs.append({"solver": j["solver"].split(",")[0], "seed": j["repetition"], "f": j["f"], "x": j["x"],
                             "feasible": j["feasible"], "run_id": j["run_id"]})
    if not runs:
        raise SystemExit(f"{store}: no run with an answer on {spec.split(',plant.')[0]}")
    return label, runs


def main():
    exe, out = sys.argv[1], sys.argv[2]
    store = sys.argv[sys.argv.index("--from-store") + 1] if "--from-store" in sys.argv else None
    seeds = int(sys.argv[sys.argv.index("--seeds") + 1]) if "--seeds" in sys.argv else 3
    budget = int(sys.argv[sys.argv.index("--budget") + 1]) if "--budget" in sys.argv else 1000
    os.makedirs(out, exist_ok=True)
    command = " ".join(["scripts/wide_box_optimum.py"] +
                       [os.path.basename(exe) if a == exe and os.path.isabs(a) else a for a in sys.argv[1:]])
    scratch = tempfile.mkdtemp(prefix="wide_box_optimum.")  # the stage-1 result the TCH simulations read
    if store:
        report = {"command": command, "store": store, "trajectories": {}}
        source = (f"best feasible answer of the runs in the run store `{store}` (every solver and repetition of its "
                  "suite on the instance)")
    else:
        report = {"command": command, "budget": budget, "seeds": seeds, "trajectories": {}}
        source = f"best feasible answer of pagmo CMA-ES and Firefly (defaults), seeds 1..{seeds}, {budget} evaluations each"
    md = ["# Where the wide box's optimum lies", "", f"Command: `{command}`", "",
          f"servo.stage2:bounds=wide (Kp in [1, 2000], Kd in [100, 50000], lambda in [1, 3000]); {source}.", ""]
    for trajectory in ("poly7", "tch"):
        problem = f"servo.stage2:trajectory={trajectory},bounds=wide" + (",stage1=firefly,stage1_seed=1" if trajectory == "tch" else "")
        runs = []
        if store:
            problem, runs = store_runs(store, trajectory)
        else:
            for solver in ("pagmo:algorithm=cmaes", "firefly"):
                for seed in range(1, seeds + 1):
                    j = solve(exe, problem, solver, seed, budget)
                    runs.append({"solver": solver, "seed": seed, "f": j["f"], "x": j["x"], "feasible": j["feasible"]})
                    print(f"{trajectory} {solver} seed {seed}: f {j['f']:.6e} at {j['x']}", flush=True)
        best = min((r for r in runs if r["feasible"]), key=lambda r: r["f"])
        x = best["x"]
        ref = "poly7"
        if trajectory == "tch":
            # The problem's TCH (stage 1, Firefly, seed 1), saved once instead of recomputed by every simulate.
            ref = os.path.join(scratch, "stage1_firefly_seed1.json")
            subprocess.run([exe, "solve", "--problem", "servo.stage1", "--solver", "firefly", "--seed", "1", "--save", ref],
                           check=True, capture_output=True)
        f0 = simulate(exe, ref, x)["rms_error_m"]
        position = [(math.log(x[i]) - math.log(LOWER[i])) / (math.log(UPPER[i]) - math.log(LOWER[i])) for i in range(3)]
        local = []
        for i in range(3):
            for s in (0.99, 1.01):
                xs = list(x)
                xs[i] *= s
                r = simulate(exe, ref, xs)
                local.append({"gain": i, "factor": s, "f": None if r["failed"] else r["rms_error_m"]})
        margins = {}
        for label, axes in (("Kp", [0]), ("Kd", [1]), ("lambda", [2]), ("all three", [0, 1, 2])):
            margins[label] = {"up": margin(exe, ref, x, axes, +1), "down": margin(exe, ref, x, axes, -1)}
        # From a store, the ten best runs (the store holds the others); from solving, every run.
        shown = sorted(runs, key=lambda r: (not r["feasible"], r["f"]))[:10] if store else runs
        feasible = sum(r["feasible"] for r in runs)
        report["trajectories"][trajectory] = {"problem": problem, "runs_with_answer": len(runs), "feasible": feasible,
                                              "runs": shown, "best": best, "f_resimulated": f0,
                                              "log_position_in_box": position, "local": local, "margins": margins}
        md += [f"## {trajectory}", "", f"Problem `{problem}`.", ""]
        if store:
            md += [f"{len(runs)} runs with an answer, {feasible} of them feasible; the ten best:", ""]
        md += [f"| solver | {'repetition' if store else 'seed'} | f [m] | Kp | Kd | lambda |", "|---|---|---|---|---|---|"]
        for r in shown:
            md.append(f"| `{r['solver']}` | {r['seed']} | {r['f']:.5e}{'' if r['feasible'] else ' (infeasible)'} | "
                      f"{r['x'][0]:.4g} | {r['x'][1]:.5g} | {r['x'][2]:.4g} |")
        md += ["", f"Best: f = {best['f']:.5e} m at Kp = {x[0]:.5g} 1/s, Kd = {x[1]:.6g} N s/m, lambda = {x[2]:.5g} 1/s "
               f"({best['solver']}, {'repetition' if store else 'seed'} {best['seed']}); re-simulated: {f0:.5e} m.", "",
               "Position in the box on a log scale (0 = lower bound, 1 = upper bound): " +
               ", ".join(f"{NAMES[i]} {position[i]:.3f}" for i in range(3)) + ".", "",
               "f with one gain scaled (local check):", "", "| gain | x0.99 | x1.01 |", "|---|---|---|"]
        for i in range(3):
            vals = [l["f"] for l in local if l["gain"] == i]
            md.append(f"| {NAMES[i]} | " + " | ".join("diverged" if v is None else f"{v:.5e}" for v in vals) + " |")
        md += ["", "Stability margin: the factor on the gain(s) at which the loop diverges (bisection to 0.1 %):", "",
               "| scaled | up | down |", "|---|---|---|"]
        for label, m in margins.items():
            md.append(f"| {label} | " + " | ".join("stable to the bound" if v is None else f"x{v:.4g}" for v in (m["up"], m["down"])) + " |")
        md.append("")
    with open(os.path.join(out, "optimum.json"), "w") as f:
        json.dump(report, f, indent=1)
    with open(os.path.join(out, "optimum.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    shutil.rmtree(scratch)


main()
